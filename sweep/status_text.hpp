// `clogmap status`'s texts: a sweep folder's progress per grid point, its checkpointed runs in
// flight, and (--runs) one line per recorded run.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sweep/journal.hpp"
#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

// Done / pending / failed per grid point, then totals. A shard's folder counts the tasks of
// the other shards apart ("other_shards"), not as pending.
std::string status_text(const SweepSpec& spec, const TaskSet& tasks, const JournalScan& journal);

// The runs checkpointed in `dir` (a sweep folder or a shard's) and how far each got, each
// named by what it varies: its grid point, and for a boundary search the axis value of its
// round (from the journal's records). "" when none.
std::string checkpoints_text(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records,
                             const std::filesystem::path& dir);

// One tab-separated line per recorded run (grid coordinates, the boundary axis value and round
// for a boundary search, repetition, status, disks out, wall time and the cost ledger), in
// point then run order: what an unfinished sweep has found so far, before its outputs exist.
std::string runs_text(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records);

}  // namespace clogmap::sweep
