// One sweep end to end over an output folder: check or claim DIR, replay the journal, farm
// out the pending tasks, then aggregate the journal and write the outputs.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sweep/aggregate.hpp"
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

// What DIR holds, as check_directory found it.
struct HeldSweep {
  std::string hash;       // the spec_hash of DIR/spec.json; empty when DIR holds no spec
  // How the spec extends the boundary search DIR holds ("max_runs_per_point 12 -> 24"); empty
  // when DIR holds this very spec, or none.
  std::string extension;
};

// Refusals (a different spec in DIR, --resume of nothing, DIR not a folder) throw
// config::InputError with path "--out"; nothing is created or changed before that check.
// A spec may continue a boundary search of the same identity (SweepSpec::identity) with a
// larger boundary.max_runs_per_point or a smaller boundary.relative_precision: that search,
// replayed under the new stop rule, is the one the new spec runs from its start. A smaller
// budget or a looser precision is refused naming the key (its stopped points may have spent
// more than it allows). `restart_available`: whether the command has --restart to suggest.
HeldSweep check_directory(const SweepSpec& spec, const std::filesystem::path& dir, bool restart, bool resume,
                          bool restart_available);

// Makes DIR (checked by check_directory) hold `spec`: writes DIR/spec.json when DIR has none,
// and when the spec extends DIR's search, first makes DIR's journal header name the spec's
// identity (a journal from before extensions names the old spec's hash), then rewrites
// spec.json, so that DIR describes the search it holds from then on.
void claim_folder(const SweepSpec& spec, const std::filesystem::path& dir, const HeldSweep& held);

// DIR/spec.json as a path string.
std::string spec_file_of(const std::filesystem::path& dir);

// The folder of `spec_file` when it is a sweep folder's own spec.json (named so, and carrying
// the spec_hash a sweep writes), else empty: `clogmap sweep DIR/spec.json` continues DIR.
std::filesystem::path sweep_folder_of(const std::filesystem::path& spec_file);

// DIR/spec.json: the canonical spec with its hash, as every sweep folder holds it.
void write_spec_file(const SweepSpec& spec, const std::filesystem::path& dir);

// The shard a journal's header says its folder runs ({"index": K, "count": N}, K from 1);
// nullopt for a whole sweep or a merged folder.
struct ShardId {
  std::size_t index = 0, count = 1;  // index from 0
};
std::optional<ShardId> journal_shard(const JournalScan& journal);

SweepOutcome run_sweep(const SweepSpec& spec, const TaskSet& tasks, const SweepOptions& options);

// Journal records placed by task index (null where none); records of ids not in the sweep
// are ignored. Duplicates (a task run twice) keep the first: results are pure functions.
// `foreign` (optional) counts records of other tasks: the same spec resolved under other
// defaults or another engine::kModelVersion, whose results no longer apply.
std::vector<json> records_by_task(const TaskSet& tasks, const std::vector<json>& journal_records,
                                  std::size_t* foreign = nullptr);

// Aggregates the journal of a complete sweep and writes results.h5, CSV and SVG; the sweep's
// cost ledger goes to `particle_steps` when given.
std::vector<std::filesystem::path> write_sweep_outputs(const SweepSpec& spec, const TaskSet& tasks,
                                                       const std::filesystem::path& dir,
                                                       CostLedger* particle_steps = nullptr);

// `clogmap merge`: copies the records of every input folder's journal (same spec required)
// into out's journal, then writes the outputs if the union is complete. Returns the number
// of tasks recorded in out; inputs with another spec throw config::InputError.
std::size_t merge_sweeps(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs);

// Whether DIR's journal completes the sweep (a boundary search: every outer point stopped),
// and how many of its tasks it records; for `clogmap merge`.
struct Completion {
  std::size_t recorded = 0, total = 0;  // a boundary search: total = runs planned so far
  bool complete = false;
};
Completion sweep_completion(const SweepSpec& spec, const TaskSet& tasks, const std::filesystem::path& dir);

// `clogmap status`: done / pending / failed per grid point, then totals. A shard's folder
// counts the tasks of the other shards apart ("other_shards"), not as pending.
std::string status_text(const SweepSpec& spec, const TaskSet& tasks, const JournalScan& journal);

// `clogmap status`'s list of the runs checkpointed in `dir` (a sweep folder or a shard's) and
// how far each got, each named by what it varies: its grid point, and for a boundary search
// the axis value of its round (from the journal's records). "" when none.
std::string checkpoints_text(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records,
                             const std::filesystem::path& dir);

// One tab-separated line per recorded run (grid coordinates, the boundary axis value and round
// for a boundary search, repetition, status, disks out, wall time and the cost ledger), in
// point then run order: what an unfinished sweep has found so far, before its outputs exist.
std::string runs_text(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records);

inline constexpr const char* kJournalFile = "journal.log";
inline constexpr const char* kSpecFile = "spec.json";

}  // namespace clogmap::sweep
