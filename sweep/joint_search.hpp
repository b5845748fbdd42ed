// The joint boundary search (boundary.strategy "joint"), free of the engine and the journal:
// from every outer point's outcomes so far, each point's own posterior (sweep/boundary_stats.hpp
// assess), its pooled posterior (its own times what a smooth curve through the other points'
// centres implies at it, with their scatter about the curve estimated from all of them), a
// rigid smooth model across the outer axis (centre quadratic and ln width linear in ln of the
// outer value, sweep/joint_model.hpp) with its lack-of-fit test, whether the search may stop,
// and the next round's values at every point. Rules: docs/boundary.md.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "sweep/boundary_stats.hpp"
#include "sweep/joint_model.hpp"

namespace clogmap::sweep {

struct JointPointInput {
  double outer = 1.0;            // the outer axis value (> 0; the model works in its logarithm)
  double seconds_per_run = 1.0;  // expected core-seconds of one run here (sweep/cost.hpp)
  std::vector<Observation> observations;
  std::size_t runs_used = 0;  // every run of the point, timeouts and failures included
};

// The interval a point reports: its pooled posterior's once it has a full round of its own
// runs, before that its own posterior's. Axis units; an end beyond the range is absent.
struct ReportedInterval {
  std::optional<double> critical, critical_lo, critical_hi;
  bool from_joint = false;
  bool converged = false;  // within relative_precision
};

struct JointSummary {
  bool fitted = false;  // data at >= 3 outer points (a quadratic centre needs them)
  ModelFit fit;
  double v_mid = 0.0, v_half = 1.0;  // v = (ln outer - v_mid) / v_half, so the points span [-1, 1]
  // Per point: the joint model's centre and 95 % interval (axis units; absent beyond the range)
  // and width (ln axis on a log axis, axis units on a linear one).
  std::vector<std::optional<double>> critical, critical_lo, critical_hi;
  std::vector<double> width;
  // The scatter of the points' own centres about the curve beyond their own errors (search
  // coordinate squared: ln(axis)^2 on a log axis), included in the joint intervals.
  double discrepancy_variance = 0.0;
  // Likelihood ratio of every point fitted alone (centre and width each) against the joint
  // model: 2 (ln L_points - ln L_joint), chi-square with dof = 2 points - parameters.
  double lack_of_fit_statistic = 0.0, lack_of_fit_dof = 0.0, lack_of_fit_p = 1.0;
  bool accepted = false;  // fitted and lack_of_fit_p >= kJointAcceptP
  // Partial pooling, what the points report: each point's centre is the smooth curve through
  // the other points' centres plus a scatter of its own, delta ~ N(0, tau^2), so its posterior
  // is its own runs' posterior times the normal that the others imply at its v, with tau
  // integrated over its posterior (uniform prior on [0, 0.2 span], restricted likelihood of the
  // points' own centres). Per point: the pooled posterior median and 95 % interval (axis units,
  // absent beyond the range or where the point has no pooled posterior yet).
  std::vector<std::optional<double>> pooled_critical, pooled_lo, pooled_hi;
  double tau = 0.0;          // posterior mean of tau (search units: ln of the axis on a log axis)
  double tau_sd = 0.0;       // its posterior standard deviation
  int pooled_degree = 0;     // of the smooth curve in v through the points' centres (0..2)
};

// The rigid model's lack-of-fit test is reported at this level (it no longer gates what a
// point reports: the pooled posterior does not need the curve to fit).
inline constexpr double kJointAcceptP = 0.05;

struct JointRound {
  std::vector<Assessment> per_point;     // each point's own posterior (next_values unused)
  std::vector<ReportedInterval> reported;
  std::vector<StopReason> stop;          // per point: searching until the whole search stops
  JointSummary joint;
  bool stopped = false;
  std::vector<std::vector<double>> next_values;  // per point, empty once stopped
};

// Pure: the same settings and points give the same bits (the observations' order within a
// point does not matter).
JointRound plan_joint_round(const SearchSettings& settings, const std::vector<JointPointInput>& points);

}  // namespace clogmap::sweep
