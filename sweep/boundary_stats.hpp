// The statistics of the adaptive boundary search, free of the engine and of the journal: from
// the outcomes seen so far along one axis, the posterior of the critical value (where the clog
// probability equals a target), whether the search may stop, and where the next round runs.
// The model, the priors and the rules are stated in docs/boundary.md.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace clogmap::sweep {

enum class AxisScale { log, linear };

struct SearchSettings {
  AxisScale scale = AxisScale::log;
  double range_lo = 0.0, range_hi = 1.0;  // axis units; range_lo > 0 on a log axis
  double probability = 0.5;               // target clog probability at the critical value
  double relative_precision = 0.25;       // log: stop when hi / lo <= 1 + this; linear: (hi - lo) <= this |critical|
  int batch = 4;                          // runs per round
  int max_runs = 64;                      // budget per outer point, every run counted
};

// One run that ended drained (clogged = false) or clogged; timeouts and failures are not
// observations (they say nothing about which side of the boundary the value lies).
struct Observation {
  double value = 0.0;  // axis units
  bool clogged = false;
};

enum class StopReason { searching, converged, outside_range, budget };
const char* to_string(StopReason reason);

struct Assessment {
  StopReason stop = StopReason::searching;
  // Posterior median and equal-tailed 95 % interval of the critical value, in axis units. An
  // end that lies beyond the searched range is absent: the data cannot place it, so it is
  // never extrapolated.
  std::optional<double> critical, critical_lo, critical_hi;
  double p_below_range = 0.0, p_above_range = 0.0;  // posterior mass of the critical value beyond each end
  // Posterior median of the transition width, in ln(axis) on a log axis, axis units on a
  // linear one: P(clog) runs from sigma(-1) = 27 % to 73 % over critical -+ width (p = 0.5).
  double width = 0.0;
  std::vector<double> next_values;                  // the next round's axis values; empty once stopped
};

// The critical value's posterior behind an assessment, for a search that combines it with
// other points' (sweep/joint_search.hpp): the fine grid in the search coordinate (ln x on a log
// axis, x on a linear one; it covers all but 1e-7 of the mass in each tail) and the normalised
// mass of each cell.
struct CentrePosterior {
  std::vector<double> u, mass;
  double width = 0.0;  // posterior median of the transition width, search units
};
// Pure: the same settings, observations and run count give the same bits. runs_used counts
// every run of the point (timeouts and failures included): they spend the budget. With
// `posterior`, also the posterior behind the assessment (which is the same either way).
Assessment assess(const SearchSettings& settings, const std::vector<Observation>& observations, std::size_t runs_used,
                  CentrePosterior* posterior = nullptr);

// The clog probability of the model at axis value x for a critical value x_c and width w
// (in the search's unit: ln x on a log axis, x on a linear one), rising with x (sign +1) or
// falling (sign -1). Used by the synthetic oracle in the tests and the documentation's numbers.
double model_clog_probability(const SearchSettings& settings, double x, double critical, double width, int sign);

}  // namespace clogmap::sweep
