#include "sweep/boundary_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace clogmap::sweep {
namespace {

// The search works in t: the axis mapped linearly (log axis: ln x) onto [0, 1] over the range.
// The critical value's prior is uniform on [-kMargin, 1 + kMargin], so the posterior can say
// "beyond the range" instead of piling up at an end.
constexpr double kMargin = 0.25;
// Width of the transition (in t): log-uniform prior from a near-step to the whole range.
constexpr double kWidthMin = 0.002, kWidthMax = 1.0;
constexpr int kWidths = 12;
constexpr int kCoarse = 121, kFine = 201;
// Coarse-grid tail mass left out of the fine grid (on each side).
constexpr double kTail = 1e-7;
constexpr double kLevel = 0.95;
constexpr int kSignificantDigits = 6;

struct Mapping {
  double u_lo, span;
  bool log;
  double t_of(double x) const { return ((log ? std::log(x) : x) - u_lo) / span; }
  double x_of(double t) const {
    const double u = u_lo + t * span;
    return log ? std::exp(u) : u;
  }
};

Mapping mapping_of(const SearchSettings& s) {
  const bool log = s.scale == AxisScale::log;
  const double lo = log ? std::log(s.range_lo) : s.range_lo, hi = log ? std::log(s.range_hi) : s.range_hi;
  return {lo, hi - lo, log};
}

// ln sigma(z), without overflow at either end.
double log_sigmoid(double z) { return z >= 0 ? -std::log1p(std::exp(-z)) : z - std::log1p(std::exp(z)); }

struct Group {
  double t;
  bool clogged;
  double count;
};

// Identical runs (same value, same outcome) collapse into one weighted term.
std::vector<Group> group(const Mapping& map, const std::vector<Observation>& observations) {
  std::map<std::pair<double, bool>, double> counts;
  for (const Observation& o : observations) counts[{map.t_of(o.value), o.clogged}] += 1.0;
  std::vector<Group> groups;
  for (const auto& [key, n] : counts) groups.push_back({key.first, key.second, n});
  return groups;
}

// Unnormalised posterior mass of the critical value at each theta, summed over the width
// grid and both signs (uniform priors on each grid), scaled by the largest term.
std::vector<double> theta_mass(const std::vector<Group>& groups, const std::vector<double>& theta, double logit_p,
                               std::vector<double>* width_mass = nullptr) {
  std::vector<double> widths(kWidths);
  for (int k = 0; k < kWidths; ++k)
    widths[k] = kWidthMin * std::pow(kWidthMax / kWidthMin, static_cast<double>(k) / (kWidths - 1));
  std::vector<double> ll(theta.size() * kWidths * 2);
  std::size_t cell = 0;
  double best = -INFINITY;
  for (const int sign : {1, -1})
    for (const double w : widths)
      for (const double th : theta) {
        double sum = 0.0;
        for (const Group& g : groups) {
          const double z = sign * (g.t - th) / w + logit_p;
          sum += g.count * log_sigmoid(g.clogged ? z : -z);
        }
        ll[cell++] = sum;
        best = std::max(best, sum);
      }
  std::vector<double> mass(theta.size(), 0.0);
  if (width_mass != nullptr) width_mass->assign(kWidths, 0.0);
  cell = 0;
  for (int c = 0; c < 2 * kWidths; ++c)
    for (std::size_t i = 0; i < theta.size(); ++i) {
      const double m = std::exp(ll[cell++] - best);
      mass[i] += m;
      if (width_mass != nullptr) (*width_mass)[c % kWidths] += m;
    }
  return mass;
}

std::vector<double> uniform_grid(double a, double b, int n) {
  std::vector<double> grid(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) grid[i] = a + (b - a) * static_cast<double>(i) / (n - 1);
  return grid;
}

// Each grid point stands for a cell of one step centred on it; the CDF is piecewise linear.
struct Posterior {
  std::vector<double> theta, cdf;  // cdf[i] = mass up to the upper edge of cell i
  double step;
  double width = 0.0;  // posterior median of the transition width (t units)

  double cdf_at(double x) const {
    const double first_edge = theta.front() - step / 2;
    const double k = (x - first_edge) / step;
    if (k <= 0) return 0.0;
    const std::size_t i = static_cast<std::size_t>(k);
    if (i >= theta.size()) return 1.0;
    const double below = i == 0 ? 0.0 : cdf[i - 1];
    return below + (cdf[i] - below) * (k - static_cast<double>(i));
  }
  double quantile(double q) const {
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(cdf.begin(), cdf.end(), q) - cdf.begin());
    if (i >= theta.size()) return theta.back() + step / 2;
    const double below = i == 0 ? 0.0 : cdf[i - 1];
    const double f = cdf[i] > below ? (q - below) / (cdf[i] - below) : 0.5;
    return theta[i] - step / 2 + f * step;
  }
};

Posterior posterior_on(const std::vector<double>& theta, const std::vector<double>& mass) {
  Posterior p{theta, std::vector<double>(theta.size()), theta[1] - theta[0]};
  double total = 0.0;
  for (double m : mass) total += m;
  double running = 0.0;
  for (std::size_t i = 0; i < mass.size(); ++i) {
    running += mass[i];
    p.cdf[i] = running / total;
  }
  p.cdf.back() = 1.0;
  return p;
}

// Coarse grid over the whole prior support, then a fine grid over where its mass lies.
Posterior posterior(const SearchSettings& settings, const std::vector<Observation>& observations) {
  const Mapping map = mapping_of(settings);
  const std::vector<Group> groups = group(map, observations);
  const double logit_p = std::log(settings.probability / (1.0 - settings.probability));
  const std::vector<double> coarse = uniform_grid(-kMargin, 1.0 + kMargin, kCoarse);
  const Posterior rough = posterior_on(coarse, theta_mass(groups, coarse, logit_p));
  std::size_t first = 0, last = coarse.size() - 1;
  while (first + 1 < coarse.size() && rough.cdf[first] < kTail) ++first;
  while (last > 0 && 1.0 - rough.cdf[last - 1] < kTail) --last;
  // Two coarse cells of margin: a likelihood peak narrower than a cell is not missed.
  const double step = rough.step;
  const double a = std::max(-kMargin, coarse[first] - 2 * step), b = std::min(1.0 + kMargin, coarse[last] + 2 * step);
  const std::vector<double> fine = uniform_grid(a, b, kFine);
  std::vector<double> width_mass;
  Posterior p = posterior_on(fine, theta_mass(groups, fine, logit_p, &width_mass));
  double total = 0.0, running = 0.0;
  for (double m : width_mass) total += m;
  for (int k = 0; k < kWidths; ++k) {
    running += width_mass[k];
    if (running >= total / 2) {
      p.width = kWidthMin * std::pow(kWidthMax / kWidthMin, static_cast<double>(k) / (kWidths - 1));
      break;
    }
  }
  return p;
}

double round_significant(double x) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", kSignificantDigits, x);
  return std::strtod(text, nullptr);
}

}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::searching: return "searching";
    case StopReason::converged: return "converged";
    case StopReason::outside_range: return "outside_range";
    case StopReason::budget: return "budget";
  }
  return "?";
}

double model_clog_probability(const SearchSettings& settings, double x, double critical, double width, int sign) {
  const bool log = settings.scale == AxisScale::log;
  const double du = log ? std::log(x) - std::log(critical) : x - critical;
  const double z = sign * du / width + std::log(settings.probability / (1.0 - settings.probability));
  return 1.0 / (1.0 + std::exp(-z));
}

Assessment assess(const SearchSettings& settings, const std::vector<Observation>& observations,
                  std::size_t runs_used, CentrePosterior* centre) {
  const Mapping map = mapping_of(settings);
  const Posterior post = posterior(settings, observations);
  if (centre != nullptr) {
    centre->u.clear();
    centre->mass.clear();
    centre->width = post.width * map.span;
    double below = 0.0;
    for (std::size_t i = 0; i < post.theta.size(); ++i) {
      centre->u.push_back(map.u_lo + post.theta[i] * map.span);
      centre->mass.push_back(post.cdf[i] - below);
      below = post.cdf[i];
    }
  }
  const double tail = (1.0 - kLevel) / 2;
  const double t_lo = post.quantile(tail), t_mid = post.quantile(0.5), t_hi = post.quantile(1.0 - tail);

  Assessment out;
  out.width = post.width * map.span;
  out.p_below_range = post.cdf_at(0.0);
  out.p_above_range = 1.0 - post.cdf_at(1.0);
  const auto in_range = [](double t) { return t >= 0.0 && t <= 1.0; };
  if (in_range(t_mid)) out.critical = map.x_of(t_mid);
  if (in_range(t_lo)) out.critical_lo = map.x_of(t_lo);
  if (in_range(t_hi)) out.critical_hi = map.x_of(t_hi);

  bool precise = false;
  if (out.critical && out.critical_lo && out.critical_hi) {
    precise = map.log ? *out.critical_hi / *out.critical_lo <= 1.0 + settings.relative_precision
                      : *out.critical_hi - *out.critical_lo <= settings.relative_precision * std::fabs(*out.critical);
  }
  const std::size_t budget = static_cast<std::size_t>(settings.max_runs);
  if (precise) {
    out.stop = StopReason::converged;
  } else if (out.p_below_range + out.p_above_range >= kLevel) {
    // A median inside the range would then sit between two tails beyond its ends (the data
    // may not tell on which side the boundary lies): report no value at all.
    out.stop = StopReason::outside_range;
    out.critical = out.critical_lo = out.critical_hi = std::nullopt;
  }
  else if (runs_used >= budget)
    out.stop = StopReason::budget;
  if (out.stop != StopReason::searching) return out;

  // Next round: the posterior's quantiles (k + 1/2) / n of the critical value, spread about
  // the median from the posterior's one-sigma half width to sqrt(that^2 + width^2), clamped to
  // the range. A broad posterior is explored; a narrow one is sampled across the transition
  // (P(clog) from about 0.25 to 0.75), where runs pin down both the critical value and the
  // width (runs at the centre alone cannot tell a wide transition from a sharp one).
  const std::size_t n = std::min(static_cast<std::size_t>(settings.batch), budget - runs_used);
  const double spread = (post.quantile(0.8413) - post.quantile(0.1587)) / 2;
  const double widen = spread > 0 ? std::sqrt(spread * spread + post.width * post.width) / spread : 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = t_mid + (post.quantile((static_cast<double>(k) + 0.5) / static_cast<double>(n)) - t_mid) * widen;
    double x = t <= 0.0 ? settings.range_lo : t >= 1.0 ? settings.range_hi : round_significant(map.x_of(t));
    x = std::clamp(x, settings.range_lo, settings.range_hi);
    out.next_values.push_back(x);
  }
  return out;
}

}  // namespace clogmap::sweep
