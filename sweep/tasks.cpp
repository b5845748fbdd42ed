#include "sweep/tasks.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "config/json_path.hpp"
#include "config/run_config_json.hpp"
#include "engine/config.hpp"
#include "sweep/cost.hpp"
#include "sweep/hash.hpp"
#include "sweep/shards.hpp"

namespace clogmap::sweep {
namespace {

using config::InputError;

bool path_within(const std::string& path, const std::string& axis) {
  return path == axis || (path.size() > axis.size() && path.compare(0, axis.size(), axis) == 0 &&
                          (path[axis.size()] == '.' || path[axis.size()] == '['));
}

// Resolves base + the given axis values; an error is reported under the spec path that
// caused it: the axis value when the failing key is the axis, otherwise the base key.
json resolve_point(const SweepSpec& spec, const std::vector<std::size_t>& index, const std::vector<bool>& use) {
  json user = spec.base;
  for (std::size_t a = 0; a < spec.grid.size(); ++a)
    if (use[a]) config::set_path(user, spec.grid[a].path, spec.grid[a].values[index[a]]);
  // What the searched axis's value makes inert is judged at its runs (boundary_run_config,
  // check_boundary_range), which set it.
  std::vector<std::string> set_per_run;
  if (spec.boundary) set_per_run.push_back(spec.boundary->axis);
  try {
    return config::resolve_run_json(user, {}, config::InertKeys::refuse, set_per_run);
  } catch (const InputError& e) {
    std::size_t culprit = spec.grid.size();
    std::size_t used = 0;
    for (std::size_t a = 0; a < spec.grid.size(); ++a) {
      if (!use[a]) continue;
      ++used;
      if (path_within(e.path(), spec.grid[a].path)) culprit = a;
    }
    if (culprit < spec.grid.size()) {
      const std::string where = "grid." + spec.grid[culprit].path + "[" + std::to_string(index[culprit]) + "]";
      if (used == 1) throw InputError(where, error_reason(e));
      throw InputError(where, error_reason(e) + " (at grid point " + describe_point(spec, index) + ")");
    }
    const std::string key = e.path().empty() ? "base" : "base." + e.path();
    if (used == 0) throw InputError(key, error_reason(e));
    throw InputError("grid", "point " + describe_point(spec, index) + " is invalid: " + e.what());
  }
}

}  // namespace

std::string describe_point(const SweepSpec& spec, const std::vector<std::size_t>& index) {
  std::string out;
  for (std::size_t a = 0; a < spec.grid.size(); ++a)
    out += (a ? ", " : "") + spec.grid[a].path + "=" + value_text(spec.grid[a].values[index[a]]);
  return out;
}

const std::vector<NeutralKey>& neutral_keys() {
  static const std::vector<NeutralKey> keys = {{"unclog_taps", 0}};
  return keys;
}

std::uint64_t task_id(const json& resolved_config, int repetition) {
  json identity = resolved_config;
  identity.erase("seed");  // the seed is derived from the id, never part of it
  for (const NeutralKey& key : neutral_keys()) {
    const std::string path = key.path;
    const std::size_t dot = path.rfind('.');
    json* parent = dot == std::string::npos ? &identity : config::find_path(identity, path.substr(0, dot));
    const std::string leaf = dot == std::string::npos ? path : path.substr(dot + 1);
    if (parent != nullptr && parent->is_object() && parent->contains(leaf) && (*parent)[leaf] == key.default_value)
      parent->erase(leaf);
  }
  // Likewise the keys that say how a size table is read: without a table they have no effect
  // (and are at their defaults; resolve_run_json leaves them out then, this holds for any
  // resolved config), so they are no part of such a task's identity.
  if (json* sizes = config::find_path(identity, "particles.diameter");
      sizes != nullptr && sizes->is_object() && sizes->value("distribution", "") != "table") {
    sizes->erase("table_basis");
    sizes->erase("table_cumulative");
  }
  return fnv1a64(config::canonical_dump(identity) + "\nrepetition=" + std::to_string(repetition) +
                 "\nmodel=" + engine::kModelVersion);
}

std::uint64_t task_seed(std::uint64_t base_seed, std::uint64_t id) {
  return splitmix64(id ^ splitmix64(base_seed)) & kMaxSeed;
}

std::vector<std::size_t> task_shards(const TaskSet& tasks, std::size_t shards) {
  std::vector<double> costs;
  costs.reserve(tasks.tasks.size());
  for (const Task& t : tasks.tasks) costs.push_back(t.expected_cost_s);
  return assign_shards(costs, shards);
}

json TaskSet::run_config(const Task& task) const {
  json config = points[task.point].resolved;
  config["seed"] = task.seed;
  return config;
}

TaskSet expand_tasks(const SweepSpec& spec) {
  const std::size_t axes = spec.grid.size();
  // Each axis value alone over the base first, so a bad value is blamed on exactly itself.
  std::vector<std::size_t> index(axes, 0);
  for (std::size_t a = 0; a < axes; ++a) {
    std::vector<bool> use(axes, false);
    use[a] = true;
    for (std::size_t i = 0; i < spec.grid[a].values.size(); ++i) {
      std::vector<std::size_t> probe(axes, 0);
      probe[a] = i;
      (void)resolve_point(spec, probe, use);
    }
  }

  TaskSet set;
  const std::vector<bool> all(axes, true);
  std::size_t count = 1;
  for (const Axis& axis : spec.grid) count *= axis.values.size();
  set.points.reserve(count);
  for (std::size_t p = 0; p < count; ++p) {
    // Row-major: the last axis varies fastest.
    std::size_t rest = p;
    for (std::size_t a = axes; a-- > 0;) {
      index[a] = rest % spec.grid[a].values.size();
      rest /= spec.grid[a].values.size();
    }
    set.points.push_back({index, resolve_point(spec, index, all)});
  }

  std::unordered_set<std::uint64_t> seen;
  set.tasks.reserve(count * static_cast<std::size_t>(spec.repetitions));
  for (std::size_t p = 0; p < count; ++p) {
    const CostEstimate cost = estimate_cost(config::to_run_config(set.points[p].resolved));
    for (int r = 0; r < spec.repetitions; ++r) {
      Task t;
      t.index = set.tasks.size();
      t.point = p;
      t.repetition = r;
      t.id = task_id(set.points[p].resolved, r);
      if (!seen.insert(t.id).second)
        throw InputError("grid", "grid points " + describe_point(spec, set.points[p].axis_index) +
                                     " and another resolve to the same run config");
      t.seed = task_seed(spec.seed, t.id);
      t.expected_cost_s = cost.expected_s;
      t.worst_cost_s = cost.worst_s;
      set.tasks.push_back(std::move(t));
    }
  }
  return set;
}

std::vector<json> records_by_task(const TaskSet& tasks, const std::vector<json>& journal_records,
                                  std::size_t* foreign) {
  std::unordered_map<std::uint64_t, std::size_t> index_of;
  for (const Task& t : tasks.tasks) index_of.emplace(t.id, t.index);
  std::vector<json> by_task(tasks.tasks.size());
  for (const json& record : journal_records) {
    std::uint64_t id = 0;
    if (!record.contains("id") || !record["id"].is_string() || !parse_hex64(record["id"].get<std::string>(), id))
      continue;
    const auto it = index_of.find(id);
    if (it == index_of.end()) {
      if (foreign != nullptr) ++*foreign;
    } else if (by_task[it->second].is_null()) {
      by_task[it->second] = record;
    }
  }
  return by_task;
}

}  // namespace clogmap::sweep
