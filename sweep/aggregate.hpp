// Repetition statistics per grid point, computed only from journal records in task order (so
// thread count and resume history cannot change a bit), and the fitted flow/clog boundary.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/result_keys.hpp"
#include "engine/result.hpp"
#include "sweep/clog_rate.hpp"
#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

inline constexpr double kWilsonZ95 = 1.959963984540054;  // two-sided 95% normal quantile

struct Interval {
  double lo = 0.0, hi = 0.0;
};
// Wilson score interval for k successes in n > 0 trials.
Interval wilson_interval(std::size_t k, std::size_t n, double z = kWilsonZ95);

struct Stat {
  std::size_t n = 0;  // runs with a value
  std::optional<double> mean;
  std::optional<double> std;  // sample standard deviation (n - 1), needs n >= 2
};
Stat summarize(const std::vector<double>& values);
// Mean of values weighted by weights (> 0; a zero weight is no value), and their spread about it
// with reliability weights, sum w (v - m)^2 / (V1 - V2 / V1): for equal weights the plain mean and
// sample standard deviation. n counts the values of positive weight.
Stat summarize_weighted(const std::vector<double>& values, const std::vector<double>& weights);

// Whether a run's throat profile (result.throat_profile) describes flow through the throat: the
// crossings its window holds are at least kMinCrossingsPerExit of the exits in that window. When
// an arch forms above the throat at once, the column of disks below it still falls out; those
// disks crossed mid-throat before the exit-time window opened, so the window holds a few stray
// crossings, 0-22 % of its exits in 1500-disk hoppers, where flow through the throat gives
// 80-104 %. A profile that fails counts for nothing in its point's mean profile.
inline constexpr double kMinCrossingsPerExit = 0.5;
bool throat_profile_is_flow(const json& result);

// Per-run scalars averaged over repetitions (key and unit from the result-key registry).
inline constexpr auto kObservables = config::scalars_of_use<config::SweepUse::per_point>();
// Per-run scalars that are columns of results.h5 /tasks: the observables, then the rest.
inline constexpr auto kTaskOnlyColumns = config::scalars_of_use<config::SweepUse::per_task>();

struct PooledHistogram {
  std::array<std::uint64_t, engine::BondHistogram::kBins> counts{};
  std::uint64_t zero = 0, below = 0, above = 0, samples = 0;
};

// The cost ledger: particle-steps summed over runs, split as in the result JSON.
struct CostLedger {
  double fill = 0, discharge = 0, tail = 0;
  double total() const { return fill + discharge + tail; }
  void add(const CostLedger& other);
};
inline constexpr std::array<const char*, 3> kLedgerKeys{
    {"fill_particle_steps", "discharge_particle_steps", "tail_particle_steps"}};
// The ledger of one run's result object (keys it lacks count 0).
CostLedger ledger_of(const json& result);
// A journal record's own run wall time [s] (result.wall_time_s), absent when it has none.
std::optional<double> wall_time_of(const json& record);


struct PointSummary {
  std::size_t recorded = 0;  // repetitions in the journal
  std::size_t drained = 0, clogged = 0, timeout = 0, unstable = 0, failed = 0, wall_stuck = 0;
  // The runs that say whether the point clogs: unstable and failed ones say nothing about it.
  std::size_t counted() const { return drained + clogged + timeout + wall_stuck; }
  // clogged / counted().
  std::optional<double> clog_probability, clog_probability_lo, clog_probability_hi;
  std::array<Stat, kObservables.size()> observables;        // over the counted runs
  // Per-bin mean -v_y [m/s] over the point's runs whose profile is flow (throat_profile_is_flow),
  // weighted by each run's crossings in the bin (the mean of every crossing the bin holds), so
  // that a run that clogged after a few crossings counts for those few and no more.
  std::array<Stat, engine::ThroatProfile::kBins> throat_v;
  std::size_t throat_column_runs = 0;  // runs with crossings whose profile is not flow
  PooledHistogram bond_at_plug_removal, bond_during_flow;
  CostLedger particle_steps;                    // over every run with a result, unstable included
  std::optional<double> max_overlap_ratio_seen;  // largest of its runs
  // Recirculating runs only (their results hold avalanches): <s>, p0 and the exponential check
  // over the counted runs.
  std::optional<PointClogRate> clog_rate;
};

// A recirculating run's avalanches from its result ({"avalanches": {"size": [...], "clogged":
// [...]}}); empty when the result has none.
RunAvalanches avalanches_of(const json& result);

// log10 phi_c = intercept + slope log10 g, through the P_clog = 0.5 crossings.
struct BoundaryFit {
  std::vector<double> g;                                 // gravity of each crossing [G]
  std::vector<double> phi_c;                             // interpolated critical cohesion [N/m]
  std::optional<double> intercept, slope, slope_stderr;  // stderr needs >= 3 crossings
};

// p[gi][fi]: clog probability at gravity g_values[gi] and cohesion phi_values[fi] (ascending
// phi). For each g the first rise through 0.5 with increasing phi is interpolated linearly in
// log10 phi; phi <= 0 cannot sit on a log axis and is skipped. Fewer than 2 crossings: no fit.
BoundaryFit fit_boundary(const std::vector<double>& g_values, const std::vector<double>& phi_values,
                         const std::vector<std::vector<std::optional<double>>>& p);

struct Slice {                      // one boundary per combination of the other axes
  std::vector<std::size_t> points;  // grid points in the slice
  std::string label;                // "material.friction=0.5" or "" when there are no others
  BoundaryFit fit;
};

struct Aggregate {
  std::vector<PointSummary> points;
  std::array<double, engine::ThroatProfile::kBins> throat_x_m{};  // bin centres, first run's
  std::optional<std::size_t> gravity_axis, cohesion_axis;         // index into spec.grid
  std::vector<Slice> slices;                                      // empty unless both axes exist
  CostLedger particle_steps;                                      // the whole sweep
};

inline constexpr const char* kGravityAxis = "gravity_G";
inline constexpr const char* kCohesionAxis = "material.cohesion_N_per_m";

// records[i] is task i's journal record, or null if it has none yet.
Aggregate aggregate(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records);

}  // namespace clogmap::sweep
