#include "sweep/boundary.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "config/run_config_json.hpp"
#include "sweep/aggregate.hpp"
#include "sweep/cost.hpp"
#include "sweep/hash.hpp"
#include "sweep/task_status.hpp"

namespace clogmap::sweep {
namespace {

using config::InputError;

json::json_pointer pointer_of(const std::string& dotted) {
  std::string text = "/" + dotted;
  for (char& ch : text) ch = ch == '.' ? '/' : ch;
  return json::json_pointer(text);
}

std::unordered_map<std::uint64_t, const json*> records_by_id(const std::vector<json>& journal_records) {
  std::unordered_map<std::uint64_t, const json*> by_id;
  for (const json& record : journal_records) {
    std::uint64_t id = 0;
    if (record.contains("id") && record["id"].is_string() && parse_hex64(record["id"].get<std::string>(), id))
      by_id.emplace(id, &record);  // the first record of an id wins
  }
  return by_id;
}

void count(PointSearch& search, TaskStatus status) {
  switch (status) {
    case TaskStatus::clogged: ++search.clogged; return;
    case TaskStatus::drained: ++search.drained; return;
    case TaskStatus::wall_stuck: ++search.wall_stuck; return;
    case TaskStatus::timeout: ++search.timeout; break;
    case TaskStatus::unstable: ++search.unstable; break;
    case TaskStatus::failed: ++search.failed; break;
  }
  ++search.other;
}

// Run `number` of outer point `point` at `value`, with its journal record when there is one.
BoundaryRun planned_run(const SweepSpec& spec, const TaskSet& outer, std::size_t point, double value,
                        std::size_t number, std::size_t round,
                        const std::unordered_map<std::uint64_t, const json*>& by_id,
                        std::unordered_set<std::uint64_t>& used_ids) {
  BoundaryRun run;
  run.value = value;
  run.round = round;
  run.resolved = boundary_run_config(spec, outer, point, value);
  run.task.point = point;
  run.task.repetition = static_cast<int>(number);
  // Run-major, so that the index of a run does not depend on the budget: an extended search
  // gives its runs the indices they would have had with the larger budget from the start.
  run.task.index = number * outer.points.size() + point;
  run.task.id = task_id(run.resolved, static_cast<int>(number));
  run.task.seed = task_seed(spec.seed, run.task.id);
  const CostEstimate cost = estimate_cost(config::to_run_config(run.resolved));
  run.task.expected_cost_s = cost.expected_s;
  run.task.worst_cost_s = cost.worst_s;
  const auto it = by_id.find(run.task.id);
  if (it != by_id.end()) {
    run.record = *it->second;
    used_ids.insert(run.task.id);
  }
  return run;
}

// Counts the runs from `first` on and returns the observations among them.
std::vector<Observation> take_round(PointSearch& search, std::size_t first) {
  std::vector<Observation> seen;
  for (std::size_t i = first; i < search.runs.size(); ++i) {
    if (search.runs[i].record.is_null()) continue;
    const TaskStatus status = record_status(search.runs[i].record);
    count(search, status);
    if (is_observation(status)) seen.push_back({search.runs[i].value, status == TaskStatus::clogged});
  }
  return seen;
}

bool recorded_from(const PointSearch& search, std::size_t first) {
  for (std::size_t i = first; i < search.runs.size(); ++i)
    if (search.runs[i].record.is_null()) return false;
  return true;
}

PointSearch search_point(const SweepSpec& spec, const TaskSet& outer, std::size_t point,
                         const std::unordered_map<std::uint64_t, const json*>& by_id,
                         std::unordered_set<std::uint64_t>& used_ids) {
  const SearchSettings& settings = spec.boundary->settings;
  PointSearch search;
  std::vector<Observation> observations;
  while (true) {
    search.assessment = assess(settings, observations, search.runs.size());
    if (search.done()) return search;
    const std::size_t first = search.runs.size();
    for (const double value : search.assessment.next_values)
      search.runs.push_back(planned_run(spec, outer, point, value, search.runs.size(), search.rounds, by_id, used_ids));
    ++search.rounds;
    const bool round_complete = recorded_from(search, first);
    // A pending round's recorded runs are counted, but the next round waits for all of them.
    const std::vector<Observation> seen = take_round(search, first);
    if (!round_complete) {
      search.assessment.stop = StopReason::searching;
      search.assessment.next_values.clear();
      return search;
    }
    observations.insert(observations.end(), seen.begin(), seen.end());
  }
}

// The joint strategy: global rounds over every outer point (sweep/joint_search.hpp), each
// planned from all the runs of the rounds before it, up to the first round with a run not yet
// recorded, or to the stop.
void search_jointly(const SweepSpec& spec, const TaskSet& outer,
                    const std::unordered_map<std::uint64_t, const json*>& by_id,
                    std::unordered_set<std::uint64_t>& used_ids, BoundaryPlan& plan) {
  const SearchSettings& settings = spec.boundary->settings;
  const std::size_t n = outer.points.size();
  plan.points.assign(n, {});
  std::vector<JointPointInput> inputs(n);
  // A run's expected cost at the range's middle (log or linear): the placement's price of a
  // run at each point (the axis value changes it far less than the outer point does).
  const double middle = settings.scale == AxisScale::log ? std::sqrt(settings.range_lo * settings.range_hi)
                                                         : (settings.range_lo + settings.range_hi) / 2;
  for (std::size_t p = 0; p < n; ++p) {
    inputs[p].outer = spec.grid[0].values[outer.points[p].axis_index[0]].get<double>();
    inputs[p].seconds_per_run =
        estimate_cost(config::to_run_config(boundary_run_config(spec, outer, p, middle))).expected_s;
  }
  for (std::size_t round = 0;; ++round) {
    JointRound next = plan_joint_round(settings, inputs);
    for (std::size_t p = 0; p < n; ++p) {
      plan.points[p].assessment = next.per_point[p];
      plan.points[p].assessment.stop = next.stop[p];
      plan.points[p].assessment.next_values = next.next_values[p];
    }
    plan.joint = next.joint;
    plan.reported = next.reported;
    if (next.stopped) return;
    std::vector<std::size_t> first(n);
    bool round_complete = true;
    for (std::size_t p = 0; p < n; ++p) {
      PointSearch& search = plan.points[p];
      first[p] = search.runs.size();
      for (const double value : next.next_values[p])
        search.runs.push_back(planned_run(spec, outer, p, value, search.runs.size(), round, by_id, used_ids));
      if (!next.next_values[p].empty()) ++search.rounds;
      round_complete = round_complete && recorded_from(search, first[p]);
    }
    for (std::size_t p = 0; p < n; ++p) {
      const std::vector<Observation> seen = take_round(plan.points[p], first[p]);
      inputs[p].observations.insert(inputs[p].observations.end(), seen.begin(), seen.end());
      inputs[p].runs_used = plan.points[p].runs.size();
    }
    if (!round_complete) {
      for (PointSearch& search : plan.points) search.assessment.next_values.clear();
      return;
    }
  }
}

}  // namespace

std::vector<const BoundaryRun*> BoundaryPlan::pending() const {
  std::vector<const BoundaryRun*> out;
  for (const PointSearch& p : points)
    for (const BoundaryRun& r : p.runs)
      if (r.record.is_null()) out.push_back(&r);
  return out;
}

bool BoundaryPlan::complete() const {
  for (const PointSearch& p : points)
    if (!p.done()) return false;
  return true;
}

std::size_t BoundaryPlan::recorded() const {
  std::size_t n = 0;
  for (const PointSearch& p : points) n += p.recorded();
  return n;
}

json boundary_run_config(const SweepSpec& spec, const TaskSet& outer, std::size_t point, double value) {
  json user = spec.base;
  const GridPoint& p = outer.points[point];
  for (std::size_t a = 0; a < spec.grid.size(); ++a)
    user[pointer_of(spec.grid[a].path)] = spec.grid[a].values[p.axis_index[a]];
  user[pointer_of(spec.boundary->axis)] = value;
  return config::resolve_run_json(user);
}

void check_boundary_range(const SweepSpec& spec, const TaskSet& outer) {
  const SearchSettings& s = spec.boundary->settings;
  for (std::size_t p = 0; p < outer.points.size(); ++p)
    for (const int end : {0, 1}) {
      try {
        (void)boundary_run_config(spec, outer, p, end == 0 ? s.range_lo : s.range_hi);
      } catch (const InputError& e) {
        const std::string where = outer.points.size() > 1 || !spec.grid.empty()
                                      ? " (at grid point " + describe_point(spec, outer.points[p].axis_index) + ")"
                                      : "";
        // A base key the range end makes wrong (one the axis value leaves without effect, say) is named.
        const std::string key = e.path().empty() || e.path() == spec.boundary->axis ? "" : e.path() + " ";
        throw InputError("boundary.range[" + std::to_string(end) + "]", key + error_reason(e) + where);
      }
    }
}

BoundaryPlan plan_boundary(const SweepSpec& spec, const TaskSet& outer, const std::vector<json>& journal_records) {
  const auto by_id = records_by_id(journal_records);
  std::unordered_set<std::uint64_t> used;
  BoundaryPlan plan;
  if (spec.boundary->strategy == BoundaryStrategy::joint)
    search_jointly(spec, outer, by_id, used, plan);
  else
    for (std::size_t p = 0; p < outer.points.size(); ++p) plan.points.push_back(search_point(spec, outer, p, by_id, used));
  plan.foreign = by_id.size() - used.size();
  return plan;
}

std::vector<LawFit> fit_boundary_law(const SweepSpec& spec, const TaskSet& outer, const BoundaryPlan& plan) {
  std::optional<std::size_t> gravity;
  for (std::size_t a = 0; a < spec.grid.size(); ++a)
    if (spec.grid[a].path == kGravityAxis) gravity = a;
  if (!gravity) return {};
  std::map<std::vector<std::size_t>, std::size_t> slice_of;
  std::vector<LawFit> fits;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t p = 0; p < outer.points.size(); ++p) {
    std::vector<std::size_t> key;
    std::string label;
    for (std::size_t a = 0; a < spec.grid.size(); ++a) {
      if (a == *gravity) continue;
      key.push_back(outer.points[p].axis_index[a]);
      label += (label.empty() ? "" : ", ") + spec.grid[a].path + "=" +
               value_text(spec.grid[a].values[outer.points[p].axis_index[a]]);
    }
    const auto [it, fresh] = slice_of.emplace(key, fits.size());
    if (fresh) {
      fits.push_back({label, {}, {}, {}, {}, {}});
      members.emplace_back();
    }
    members[it->second].push_back(p);
  }
  constexpr double kZ = 1.959963984540054;
  for (std::size_t s = 0; s < fits.size(); ++s) {
    LawFit& fit = fits[s];
    std::vector<double> x, y, w;
    for (std::size_t p : members[s]) {
      const Assessment& a = plan.points[p].assessment;
      if (!plan.points[p].done() || !a.critical || !a.critical_lo || !a.critical_hi) continue;
      if (!(*a.critical_lo > 0)) continue;  // a power law needs positive values
      const double g = spec.grid[*gravity].values[outer.points[p].axis_index[*gravity]].get<double>();
      const double sigma = (std::log10(*a.critical_hi) - std::log10(*a.critical_lo)) / (2 * kZ);
      if (!(sigma > 0)) continue;
      fit.points.push_back(p);
      x.push_back(std::log10(g));
      y.push_back(std::log10(*a.critical));
      w.push_back(1.0 / (sigma * sigma));
    }
    const std::size_t n = x.size();
    if (n < 2) continue;
    double sw = 0, mx = 0, my = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sw += w[i];
      mx += w[i] * x[i];
      my += w[i] * y[i];
    }
    mx /= sw;
    my /= sw;
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sxx += w[i] * (x[i] - mx) * (x[i] - mx);
      sxy += w[i] * (x[i] - mx) * (y[i] - my);
    }
    if (!(sxx > 0)) continue;  // every point at one gravity
    fit.slope = sxy / sxx;
    fit.intercept = my - *fit.slope * mx;
    double variance = 1.0 / sxx;  // from the intervals alone
    if (n >= 3) {
      double chi2 = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double r = y[i] - (*fit.intercept + *fit.slope * x[i]);
        chi2 += w[i] * r * r;
      }
      fit.reduced_chi2 = chi2 / static_cast<double>(n - 2);
      // Scatter beyond the intervals (the law is not exact, or the model's intervals are too
      // narrow) widens the error; less scatter never narrows it below the intervals' own.
      variance *= std::max(1.0, *fit.reduced_chi2);
    }
    fit.slope_stderr = std::sqrt(variance);
  }
  return fits;
}

// The joint strategy's model beside the points' own posteriors (the table above), so that
// neither hides the other: its lack-of-fit test, and per point its centre and which interval
// the point reports.
std::string joint_status_text(const SweepSpec& spec, const TaskSet& outer, const BoundaryPlan& plan) {
  const JointSummary& j = *plan.joint;
  const std::string& along = spec.grid[0].path;
  std::string out = "joint model (centre quadratic, ln width linear in ln " + along + "): ";
  if (!j.fitted) return out + "not fitted yet (needs runs at >= 3 points)\n";
  char test[200];
  std::snprintf(test, sizeof test, "lack of fit 2 ln(L_points / L_joint) = %.2f on %.0f dof, p = %.3g: %s\n",
                j.lack_of_fit_statistic, j.lack_of_fit_dof, j.lack_of_fit_p,
                j.accepted ? "accepted" : "rejected");
  out += test;
  char pooling[200];
  std::snprintf(pooling, sizeof pooling,
                "partial pooling: curve of degree %d in ln %s through the points' centres, scatter tau = %.3g +- %.3g\n",
                j.pooled_degree, along.c_str(), j.tau, j.tau_sd);
  out += pooling;
  const auto text = [](const std::optional<double>& v) { return v ? readable_number(*v) : std::string("-"); };
  const auto at = [](const std::vector<std::optional<double>>& v, std::size_t p) {
    return p < v.size() ? v[p] : std::optional<double>();
  };
  out += along + "\tjoint_critical\tjoint_lo\tjoint_hi\tjoint_width\tpooled_critical\tpooled_lo\tpooled_hi\treports\n";
  for (std::size_t p = 0; p < plan.points.size(); ++p)
    out += value_text(spec.grid[0].values[outer.points[p].axis_index[0]]) + "\t" + text(j.critical[p]) + "\t" +
           text(j.critical_lo[p]) + "\t" + text(j.critical_hi[p]) + "\t" + readable_number(j.width[p]) + "\t" +
           text(at(j.pooled_critical, p)) + "\t" + text(at(j.pooled_lo, p)) + "\t" + text(at(j.pooled_hi, p)) + "\t" +
           (plan.reported[p].from_joint ? "pooled" : "own") + "\n";
  return out;
}

std::string boundary_status_text(const SweepSpec& spec, const TaskSet& outer, const BoundaryPlan& plan,
                                 std::size_t discarded, const std::vector<bool>& in_this_shard) {
  const BoundarySpec& b = *spec.boundary;
  std::string out = "boundary search " + spec.name + " (spec " + spec.hash + ") over " + b.axis + " in [" +
                    value_text(json(b.settings.range_lo)) + ", " + value_text(json(b.settings.range_hi)) + "], " +
                    std::to_string(outer.points.size()) + " outer point(s), up to " +
                    std::to_string(b.settings.max_runs) + " runs each\n";
  for (const Axis& axis : spec.grid) out += axis.path + "\t";
  out += "runs\tpending\trounds\tclogged\tdrained\twall_stuck\tother\tstate\tcritical\tcritical_lo\tcritical_hi\n";
  std::size_t runs = 0, pending = 0, done = 0, elsewhere = 0;
  // What the unfinished searches may still cost: every run their budgets allow, at each point's
  // mean run time so far (a search may stop sooner; a point with no run yet cannot be costed).
  std::size_t runs_left = 0, searching = 0, uncosted = 0;
  double seconds_left = 0;
  // The values the current rounds run at, so that a long search shows where it is looking.
  std::string pending_lines;
  const auto text = [](const std::optional<double>& v) { return v ? readable_number(*v) : std::string("-"); };
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const PointSearch& s = plan.points[p];
    for (std::size_t a = 0; a < spec.grid.size(); ++a)
      out += value_text(spec.grid[a].values[outer.points[p].axis_index[a]]) + "\t";
    if (!in_this_shard.empty() && !in_this_shard[p] && s.recorded() == 0) {
      // Another shard's point: its runs are in that shard's journal, not this one.
      out += "-\t-\t-\t-\t-\t-\t-\tother_shard\t-\t-\t-\n";
      ++elsewhere;
      continue;
    }
    const std::size_t waiting = s.runs.size() - s.recorded();
    out += std::to_string(s.recorded()) + "\t" + std::to_string(waiting) + "\t" + std::to_string(s.rounds) + "\t" +
           std::to_string(s.clogged) + "\t" + std::to_string(s.drained) + "\t" + std::to_string(s.wall_stuck) + "\t" +
           std::to_string(s.other) + "\t" +
           to_string(s.assessment.stop) + "\t";
    // While a round is pending the estimate is the one its values were chosen from; before any
    // run is recorded there is none (the prior's midpoint is no estimate).
    if (s.recorded() == 0)
      out += "-\t-\t-\n";
    else
      out += text(s.assessment.critical) + "\t" + text(s.assessment.critical_lo) + "\t" +
             text(s.assessment.critical_hi) + "\n";
    if (waiting > 0) {
      const std::string label = describe_point(spec, outer.points[p].axis_index);
      pending_lines += "  ";
      pending_lines += label.empty() ? "point " + std::to_string(p) : label;
      pending_lines += ":";
      for (const BoundaryRun& run : s.runs)
        if (run.record.is_null()) pending_lines += ' ' + readable_number(run.value, 6);
      pending_lines += "\n";
    }
    runs += s.recorded();
    pending += waiting;
    done += s.done() ? 1 : 0;
    if (s.done()) continue;
    ++searching;
    const std::size_t budget = static_cast<std::size_t>(b.settings.max_runs);
    const std::size_t left = budget > s.recorded() ? budget - s.recorded() : 0;
    runs_left += left;
    double wall = 0;
    std::size_t timed = 0;
    for (const BoundaryRun& run : s.runs)
      if (const auto w = wall_time_of(run.record)) {
        wall += *w;
        ++timed;
      }
    if (timed == 0)
      ++uncosted;
    else
      seconds_left += static_cast<double>(left) * wall / static_cast<double>(timed);
  }
  out += "total: " + std::to_string(done) + "/" + std::to_string(plan.points.size() - elsewhere) + " points done, " +
         std::to_string(runs) + " runs recorded, " + std::to_string(pending) + " pending in the current rounds";
  if (elsewhere > 0) out += " (" + std::to_string(elsewhere) + " point(s) in other shards)";
  if (plan.foreign > 0)
    out += " (" + std::to_string(plan.foreign) +
           " journal record(s) of runs this search does not plan ignored: another model version or defaults, or a "
           "last round a smaller budget cut short)";
  if (discarded > 0)
    out += " (" + std::to_string(discarded) + " damaged journal line(s) will be discarded on resume)";
  out += "\n";
  if (!pending_lines.empty())
    out += "pending runs (" + b.axis + " of the current round, per point):\n" + pending_lines;
  if (plan.joint) out += joint_status_text(spec, outer, plan);
  if (searching == 0) {
    out += "budget left: none, every point's search has stopped\n";
  } else {
    char cost[200];
    std::snprintf(cost, sizeof cost,
                  "budget left: at most %zu run(s) at %zu searching point(s), about %.0f s (%.2f core-hours)",
                  runs_left, searching, seconds_left, seconds_left / 3600.0);
    out += cost;
    out += " at each point's mean run time so far";
    if (uncosted > 0) out += " (" + std::to_string(uncosted) + " point(s) with no run yet not counted)";
    out += "\n";
  }
  return out;
}

}  // namespace clogmap::sweep
