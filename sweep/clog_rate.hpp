// The clog rate of a grid point from its recirculating runs (docs/model.md §4 "Recirculation",
// schemas/results.md /clog_rate): the mean number of grains passing between clogs <s>, which
// does not depend on the load N the way P(clog) does, from the exponential likelihood with
// right censoring; p0, the chance that an arch forms as the plug opens; and a test of whether
// the avalanche sizes are exponential at all. Pure functions of the avalanche records.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace clogmap::sweep {

// The chi-square(1) quantile at 0.95: the likelihood-ratio interval's threshold.
inline constexpr double kChiSquare1At95 = 3.841458820694124;

// Exponential sizes x_i, k of them ended by a clog, the rest censored (the run ended while they
// still flowed: x_i is a lower bound). log L(mu) = -k ln mu - T / mu, T = sum x_i over all.
struct MeanSizeEstimate {
  std::size_t clogs = 0, censored = 0;
  double exposure = 0;                 // T [grains]
  std::optional<double> mean;          // T / k, the maximum-likelihood <s>; none without a clog
  std::optional<double> lo, hi;        // 2 (log L(mean) - log L(mu)) <= chi2: the 95 % interval;
                                       // without a clog only lo = 2 T / chi2 (hi unbounded)
};
MeanSizeEstimate estimate_mean_size(const std::vector<double>& sizes, const std::vector<bool>& clogged,
                                    double chi2 = kChiSquare1At95);

// Kolmogorov-Smirnov distance of the uncensored sizes from the exponential of their own mean,
// in Stephens' form for an estimated mean, D* = (D - 0.2/n)(sqrt n + 0.26 + 0.5/sqrt n), whose
// 5 % critical value 1.094 does not depend on n. The censored sizes (one per run at most) are
// left out. Also the coefficient of variation, 1 for an exponential. Needs n >= 5.
inline constexpr double kStephensExponential5Percent = 1.094;
struct ExponentialCheck {
  std::size_t n = 0;
  std::optional<double> d, d_star, cv;
  std::optional<bool> passes;  // d_star < kStephensExponential5Percent
};
ExponentialCheck exponential_check(std::vector<double> sizes);

// One run's avalanches in order (the first from plug removal), with their sizes in grains.
struct RunAvalanches {
  std::vector<std::int64_t> size;
  std::vector<bool> clogged;
};

struct PointClogRate {
  std::size_t runs = 0, avalanches = 0;
  // <s> from every avalanche that reached `arch_grains`, its size beyond it (memoryless: the
  // same mean), censored when it did not end in a clog.
  MeanSizeEstimate mean_size;
  ExponentialCheck check;
  // p0: runs whose first avalanche clogged before arch_grains, of the runs where that is
  // decided (it clogged, or reached the count); p0_lo, p0_hi the 95 % Wilson interval.
  std::size_t arches = 0, decided = 0;
  std::optional<double> p0, p0_lo, p0_hi;
  // p0 less the exponential's own early clogs q = 1 - exp(-arch_grains / <s>):
  // (p0 - q) / (1 - q), not below 0.
  std::optional<double> p0_excess;
};
PointClogRate clog_rate(const std::vector<RunAvalanches>& runs, std::int64_t arch_grains);

}  // namespace clogmap::sweep
