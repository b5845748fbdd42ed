#include "sweep/clog_rate.hpp"

#include <algorithm>
#include <cmath>

#include "sweep/aggregate.hpp"

namespace clogmap::sweep {
namespace {

// The root r of 2 k (ln r + 1/r - 1) = chi2 on the side of 1 given by [lo, hi] (the function
// is 0 at r = 1 and grows away from it on either side), by bisection in ln r.
double likelihood_ratio_root(double k, double chi2, double lo, double hi) {
  const auto excess = [&](double r) { return 2.0 * k * (std::log(r) + 1.0 / r - 1.0) - chi2; };
  const bool low_side = hi <= 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = std::sqrt(lo * hi);
    // On the low side the excess falls toward r = 1, on the high side it rises from it.
    ((excess(mid) > 0) == low_side ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace

MeanSizeEstimate estimate_mean_size(const std::vector<double>& sizes, const std::vector<bool>& clogged, double chi2) {
  MeanSizeEstimate e;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    e.exposure += sizes[i];
    (clogged[i] ? e.clogs : e.censored) += 1;
  }
  if (e.clogs == 0) {
    // log L = -T / mu rises to 0 as mu grows: only a lower bound, where 2 T / mu = chi2.
    if (e.exposure > 0) e.lo = 2.0 * e.exposure / chi2;
    return e;
  }
  const double k = static_cast<double>(e.clogs);
  const double mean = e.exposure / k;
  e.mean = mean;
  if (mean > 0) {
    // With mu = r T / k the log-likelihood ratio is k (ln r + 1/r - 1), whatever T.
    e.lo = mean * likelihood_ratio_root(k, chi2, 1e-12, 1.0);
    e.hi = mean * likelihood_ratio_root(k, chi2, 1.0, 1e12);
  }
  return e;
}

ExponentialCheck exponential_check(std::vector<double> sizes) {
  ExponentialCheck c;
  c.n = sizes.size();
  if (c.n < 5) return c;
  std::sort(sizes.begin(), sizes.end());
  const double n = static_cast<double>(c.n);
  double sum = 0, sum_sq = 0;
  for (const double x : sizes) {
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  if (!(mean > 0)) return c;
  c.cv = std::sqrt(std::max(0.0, (sum_sq - n * mean * mean) / (n - 1.0))) / mean;
  double d = 0;
  for (std::size_t i = 0; i < c.n; ++i) {
    const double f = 1.0 - std::exp(-sizes[i] / mean);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  c.d = d;
  const double root = std::sqrt(n);
  c.d_star = (d - 0.2 / n) * (root + 0.26 + 0.5 / root);
  c.passes = *c.d_star < kStephensExponential5Percent;
  return c;
}

PointClogRate clog_rate(const std::vector<RunAvalanches>& runs, std::int64_t arch_grains) {
  PointClogRate out;
  std::vector<double> beyond, uncensored;
  std::vector<bool> clogged;
  for (const RunAvalanches& run : runs) {
    if (run.size.empty()) continue;
    ++out.runs;
    out.avalanches += run.size.size();
    for (std::size_t a = 0; a < run.size.size(); ++a) {
      if (run.size[a] < arch_grains) continue;
      const double x = static_cast<double>(run.size[a] - arch_grains);
      beyond.push_back(x);
      clogged.push_back(run.clogged[a]);
      if (run.clogged[a]) uncensored.push_back(x);
    }
    const bool reached = run.size.front() >= arch_grains;
    if (reached || run.clogged.front()) {
      ++out.decided;
      if (!reached) ++out.arches;
    }
  }
  out.mean_size = estimate_mean_size(beyond, clogged);
  out.check = exponential_check(std::move(uncensored));
  if (out.decided > 0) {
    out.p0 = static_cast<double>(out.arches) / static_cast<double>(out.decided);
    const Interval w = wilson_interval(out.arches, out.decided);
    out.p0_lo = w.lo;
    out.p0_hi = w.hi;
    if (out.mean_size.mean && *out.mean_size.mean > 0) {
      const double q = 1.0 - std::exp(-static_cast<double>(arch_grains) / *out.mean_size.mean);
      out.p0_excess = std::max(0.0, (*out.p0 - q) / (1.0 - q));
    }
  }
  return out;
}

}  // namespace clogmap::sweep
