// The task farm: an OpenMP dynamic loop over pending tasks, longest expected first; each task
// is one single-threaded engine run whose record is journalled before it counts as done.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "sweep/checkpoint.hpp"
#include "sweep/journal.hpp"
#include "sweep/task_status.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

// OMP_NUM_THREADS, else SLURM_CPUS_PER_TASK (SLURM may not confine the CPUs), else all cores.
int default_threads();

struct SchedulerOptions {
  int threads = 1;
  // Set by a signal handler (or by the farm itself on an I/O error): no new task starts and
  // in-flight engine runs abort; their tasks stay pending.
  std::atomic<bool>* cancel = nullptr;
  bool show_progress = true;    // the progress line on stderr
  std::size_t total_tasks = 0;  // of the whole sweep, for done/total (a search: its run budget)
  std::size_t done_before = 0;  // already in the journal
  std::size_t failed_before = 0;
  // A search: "round 3, points: 2 searching, 1 converged" before the counts, the expected
  // core-seconds of its budget beyond this call's runs (in the ETA, which then covers the whole
  // search: at most, since a search may stop sooner).
  std::string context;
  double cost_after_s = 0.0;
  // The run config of a task, when it is not its grid point's (the boundary search's runs);
  // called from the worker threads, so it must only read.
  std::function<json(const Task&)> run_config;
  // Checkpoints of the runs in flight (checkpoint.hpp), every checkpoint_interval_s of wall
  // time and when cancelled; none when unset.
  std::optional<CheckpointStore> checkpoints;
  double checkpoint_interval_s = 600.0;
};

struct SchedulerReport {
  std::size_t finished = 0;  // journalled in this call
  std::size_t failed = 0;    // of them, unstable runs and exceptions
  bool cancelled = false;
  double elapsed_s = 0.0;
  double journal_s = 0.0;  // time spent in Journal::append (summed over threads)
  double busy_s = 0.0;     // wall time inside engine runs (summed over threads)
  std::uint64_t particle_steps = 0;
};

// The journal record of one task: identity, status ("failed" for exceptions), reason, and
// config::result_to_json of the run when there is one.
json task_record(const Task& task, const json& result, TaskStatus status, const std::string& error);

// Runs one task and returns its record; on_steps (optional) sees the run's particle steps so
// far. With `checkpoints`, goes on from the task's checkpoint when there is a usable one (else
// says why on stderr and starts over) and saves one every checkpoint_interval_s and when
// cancelled. Never throws except engine::RunCancelled.
// `steps_this_call` (optional) receives the particle steps run in this call (a resumed run's
// total less what it had done before its checkpoint).
json run_task(const Task& task, const json& run_config, const std::atomic<bool>* cancel,
              const std::function<void(std::uint64_t)>& on_steps, const CheckpointStore* checkpoints = nullptr,
              double checkpoint_interval_s = 600.0, std::uint64_t* steps_this_call = nullptr);

// Runs pending tasks (any order given; scheduled longest expected first, ties by index).
// Throws std::runtime_error if the journal cannot be written (after stopping the farm).
SchedulerReport run_tasks(const TaskSet& tasks, std::vector<const Task*> pending, Journal& journal,
                          const SchedulerOptions& options);

}  // namespace clogmap::sweep
