// `clogmap merge`: the shards' journals joined into one folder, and whether a folder's journal
// completes its sweep.
#pragma once

#include <filesystem>
#include <vector>

#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

// Copies the records of every input folder's journal (same spec required) into out's journal,
// then writes the outputs if the union is complete. Returns the number of tasks recorded in
// out; inputs with another spec throw config::InputError.
std::size_t merge_sweeps(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs);

// Whether DIR's journal completes the sweep (a boundary search: every outer point stopped),
// and how many of its tasks it records; for `clogmap merge`.
struct Completion {
  std::size_t recorded = 0, total = 0;  // a boundary search: total = runs planned so far
  bool complete = false;
};
Completion sweep_completion(const SweepSpec& spec, const TaskSet& tasks, const std::filesystem::path& dir);

}  // namespace clogmap::sweep
