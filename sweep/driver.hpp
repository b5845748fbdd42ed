// One sweep end to end over an output folder: check or claim DIR (sweep/folder.hpp), replay the
// journal, farm out the pending tasks, then aggregate the journal and write the outputs.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sweep/aggregate.hpp"
#include "sweep/folder.hpp"
#include "sweep/journal.hpp"
#include "sweep/scheduler.hpp"
#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

struct SweepOptions {
  std::filesystem::path dir;
  int threads = 1;
  bool restart = false;  // discard DIR's results, even of a different spec
  bool resume = false;   // DIR must already hold this sweep
  bool show_progress = true;
  std::atomic<bool>* cancel = nullptr;
  // --shard K/N: run only the tasks task_shards() gives shard K (a boundary search: the outer
  // grid points it gives shard K) (stored as shard_index = K - 1); a shard writes no outputs:
  // `clogmap merge` joins the shards' journals.
  std::size_t shard_index = 0, shard_count = 1;
  // Wall time between checkpoints of each run in flight (DIR/checkpoints/, checkpoint.hpp); a
  // run also checkpoints when the sweep is stopped. 0: no checkpoints.
  double checkpoint_interval_s = 600.0;
  // Called once the folder is this sweep's (locked, checked, its journal open), before any run:
  // where a caller says what it is starting, so that a refused folder prints no such line.
  std::function<void()> on_started;
};

struct SweepOutcome {
  std::size_t total = 0;        // tasks in the sweep (in this shard); a boundary search: runs planned so far
  std::size_t done_before = 0;  // found in the journal
  std::size_t discarded = 0;    // damaged journal lines removed on open
  std::size_t foreign = 0;      // records of tasks not in this sweep (see records_by_task)
  SchedulerReport run;
  std::size_t failed_total = 0;  // unstable + failed over the whole journal
  bool complete = false;         // every task (of the shard) recorded; outputs written unless sharded
  double output_s = 0.0;         // aggregation + writing the outputs
  std::size_t rounds = 0;        // boundary search: rounds of runs farmed out in this call
  std::vector<std::filesystem::path> outputs;
  CostLedger particle_steps;     // the cost ledger of every recorded run, when outputs were written
};

SweepOutcome run_sweep(const SweepSpec& spec, const TaskSet& tasks, const SweepOptions& options);

// Aggregates the journal of a complete sweep and writes results.h5, CSV and SVG; the sweep's
// cost ledger goes to `particle_steps` when given.
std::vector<std::filesystem::path> write_sweep_outputs(const SweepSpec& spec, const TaskSet& tasks,
                                                       const std::filesystem::path& dir,
                                                       CostLedger* particle_steps = nullptr);

}  // namespace clogmap::sweep
