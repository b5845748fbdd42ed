// Grid expansion: the Cartesian product of the spec's axes x repetitions, each task with a
// stable id (hash of its resolved config + repetition + model version) and a derived seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sweep/spec.hpp"

namespace clogmap::sweep {

struct GridPoint {
  std::vector<std::size_t> axis_index;  // index into each spec.grid[a].values
  json resolved;                        // complete run config, seed not yet set
};

struct Task {
  std::size_t index = 0;  // canonical order: point-major, repetition minor
  std::size_t point = 0;
  int repetition = 0;
  std::uint64_t id = 0;
  std::uint64_t seed = 0;
  double expected_cost_s = 0.0;  // expected wall time on one core (sweep/cost.hpp) [s]
  double worst_cost_s = 0.0;     // the same if the run ends at its time cap [s]
};

struct TaskSet {
  std::vector<GridPoint> points;
  std::vector<Task> tasks;  // tasks[i].index == i

  // The task's run config: its point's resolved config with "seed" set (built on demand, so
  // a 100000-task sweep does not hold 100000 copies).
  json run_config(const Task& task) const;
};

// The grid point as text, "path=value, path=value" over the grid axes ("" without a grid).
std::string describe_point(const SweepSpec& spec, const std::vector<std::size_t>& axis_index);

// Resolves every grid point (errors name grid.<axis>[i] or base.<key>) and builds the tasks.
// Throws config::InputError.
TaskSet expand_tasks(const SweepSpec& spec);

// id = FNV-1a 64 of "<canonical config without seed>\nrepetition=<r>\nmodel=<kModelVersion>",
// the canonical text being config::canonical_dump (our own definition: fixed key order,
// shortest round-trip doubles).
std::uint64_t task_id(const json& resolved_config, int repetition);

// Keys added after journals existed whose default leaves every result as it was: at that
// default they are no part of a task's identity, so the journals written before them keep their
// ids. A new such key goes here (and its test and docs/sweep.md follow from this table).
struct NeutralKey {
  const char* path;  // dotted path in the resolved config
  json default_value;
};
const std::vector<NeutralKey>& neutral_keys();

// Seed in [0, 2^53): SplitMix64 of the id mixed with SplitMix64 of the sweep's base seed.
std::uint64_t task_seed(std::uint64_t base_seed, std::uint64_t id);

// Shard k in [0, shards) of every task: expected costs split longest first, each to the
// lightest shard (sweep/shards.hpp). The same for the same spec and shard count everywhere.
std::vector<std::size_t> task_shards(const TaskSet& tasks, std::size_t shards);

// Journal records placed by task index (null where none); records of ids not in the sweep
// are ignored. Duplicates (a task run twice) keep the first: results are pure functions.
// `foreign` (optional) counts records of other tasks: the same spec resolved under other
// defaults or another engine::kModelVersion, whose results no longer apply.
std::vector<json> records_by_task(const TaskSet& tasks, const std::vector<json>& journal_records,
                                  std::size_t* foreign = nullptr);

}  // namespace clogmap::sweep
