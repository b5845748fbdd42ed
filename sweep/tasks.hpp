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
  double expected_cost = 0.0;  // relative, for longest-first ordering only
};

struct TaskSet {
  std::vector<GridPoint> points;
  std::vector<Task> tasks;  // tasks[i].index == i

  // The task's run config: its point's resolved config with "seed" set (built on demand, so
  // a 100000-task sweep does not hold 100000 copies).
  json run_config(const Task& task) const;
};

// Resolves every grid point (errors name grid.<axis>[i] or base.<key>) and builds the tasks.
// Throws config::InputError.
TaskSet expand_tasks(const SweepSpec& spec);

// id = FNV-1a 64 of "<canonical config without seed>\nrepetition=<r>\nmodel=<kModelVersion>".
std::uint64_t task_id(const json& resolved_config, int repetition);

// Seed in [0, 2^53): SplitMix64 of the id mixed with SplitMix64 of the sweep's base seed.
std::uint64_t task_seed(std::uint64_t base_seed, std::uint64_t id);

// Cost model for scheduling: N g^-1/2 / d_min (fill and drain times scale as g^-1/2, the
// step count as 1/dt ~ 1/d_min). Only the ranking matters.
double expected_cost(const json& resolved_config);

}  // namespace clogmap::sweep
