// The adaptive boundary search as a pure function of the spec and the journal: for every
// point of the outer grid, the rounds of runs along the boundary axis, replayed from the
// journal's records round by round (round k's values follow from the outcomes of rounds
// before it, see sweep/boundary_stats.hpp), up to the first round with a run not yet
// recorded, or to the stop. Thread count, order of completion, resume history and shards
// therefore cannot change which runs exist or what they give.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sweep/boundary_stats.hpp"
#include "sweep/joint_search.hpp"
#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

struct BoundaryRun {
  // point: the outer grid point; repetition: the run's number within the point's search (its
  // identity beside the config: two runs at one value differ by it); index: run * outer points
  // + point, unique in the sweep and free of the budget, so that a search extended to a larger
  // budget journals the records one run with that budget from the start does.
  Task task;
  double value = 0.0;  // the axis value, axis units
  json resolved;       // the complete run config, seed not yet set
  json record;         // the journal record, null while pending
  std::size_t round = 0;
};

struct PointSearch {
  std::vector<BoundaryRun> runs;  // every run planned so far, in run order
  std::size_t rounds = 0;         // rounds planned (the last one may be pending)
  // Recorded runs. wall_stuck runs are observations that the point did not clog, as drained
  // ones; other = timeout, unstable, failed: spent, never counted as flowing or clogged.
  std::size_t clogged = 0, drained = 0, wall_stuck = 0, other = 0;
  std::size_t timeout = 0, unstable = 0, failed = 0;
  // After the last complete round; its stop is `searching` while a round is pending.
  Assessment assessment;
  bool done() const { return assessment.stop != StopReason::searching; }
  std::size_t recorded() const { return clogged + drained + wall_stuck + other; }
};

struct BoundaryPlan {
  std::vector<PointSearch> points;  // by outer grid point
  std::size_t foreign = 0;          // journal records of no planned run (another model version, ...)
  // The joint strategy only: its model after the last complete round (the one the current
  // round's values came from) and what each point reports from it or from its own posterior
  // (the points' assessments stay their own posteriors).
  std::optional<JointSummary> joint;
  std::vector<ReportedInterval> reported;
  std::vector<const BoundaryRun*> pending() const;
  bool complete() const;
  std::size_t recorded() const;
};

// The resolved run config of outer point `point` with the axis at `value` (seed not set).
// Throws config::InputError naming boundary.range when the value is invalid there.
json boundary_run_config(const SweepSpec& spec, const TaskSet& outer, std::size_t point, double value);

// Resolves both range ends at every outer point, so a bad range is refused before anything
// runs. Throws config::InputError ("boundary.range[1]: ... (at grid point gravity_G=0.16)").
void check_boundary_range(const SweepSpec& spec, const TaskSet& outer);

// Pure: the search state of every outer point given the journal's task records (any order,
// duplicates allowed: the first record of an id counts). The joint strategy replays global
// rounds: round k at every point follows from rounds 0 .. k-1 at all points.
BoundaryPlan plan_boundary(const SweepSpec& spec, const TaskSet& outer, const std::vector<json>& journal_records);

// log10(critical) = intercept + slope log10(g / G) through the outer points' critical values,
// one fit per combination of the outer axes other than gravity_G; weighted by the intervals.
struct LawFit {
  std::string label;                 // "material.friction=0.5", "" when gravity is the only outer axis
  std::vector<std::size_t> points;   // outer points used (a critical value and both interval ends)
  std::optional<double> intercept, slope, slope_stderr;
  std::optional<double> reduced_chi2;  // scatter about the line over the intervals' spread (needs >= 3)
};
std::vector<LawFit> fit_boundary_law(const SweepSpec& spec, const TaskSet& outer, const BoundaryPlan& plan);

// `clogmap status` of a boundary search: runs, rounds, state and estimate per outer point.
// `in_this_shard` (by outer point; empty: all) marks a shard's own points: the others, with no
// run in this journal, are listed as other_shard.
std::string boundary_status_text(const SweepSpec& spec, const TaskSet& outer, const BoundaryPlan& plan,
                                 std::size_t discarded, const std::vector<bool>& in_this_shard = {});

}  // namespace clogmap::sweep
