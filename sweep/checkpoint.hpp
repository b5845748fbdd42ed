// Checkpoints of the runs in flight: DIR/checkpoints/<task id>.state holds one run's whole
// engine state (engine::ResumableRun), written every few minutes and when the sweep is stopped,
// so that a run longer than a session, a SLURM time limit or a machine's uptime loses at most
// the minutes since its last checkpoint. A task whose checkpoint is there goes on from it; the
// file goes once the task's record is in the journal. The journal stays the only record of
// results: a checkpoint is work in progress, and the result it leads to is bit for bit the one
// an uninterrupted run gives.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/run.hpp"
#include "sweep/journal.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

inline constexpr const char* kCheckpointFolder = "checkpoints";

// File layout: one line of JSON (the header below), then the state's bytes.
// Header: {"clogmap_checkpoint": 1, "task": id, "index", "point", "repetition", "config_hash"
// (FNV-1a 64 of the run config's JSON), "phase", "phase_time_s", "phase_time_limit_s",
// "present", "discharged", "particle_steps", "state_bytes", "state_crc32"}.
class CheckpointStore {
 public:
  explicit CheckpointStore(const std::filesystem::path& sweep_dir);

  // The saved state of this task's run when there is one for this run config, intact; else
  // nullopt, with the reason in `why` when a file was there but cannot be used.
  std::optional<std::string> load(const Task& task, const json& run_config, std::string& why) const;
  // Atomically (temporary file, fsync, rename): a crash leaves the old checkpoint or the new.
  void save(const Task& task, const json& run_config, const std::string& state, const engine::RunProgress& at) const;
  void remove(const Task& task) const;

 private:
  std::filesystem::path file_of(const Task& task) const;
  std::filesystem::path dir_;
};

// The headers of DIR's checkpoints (for `clogmap status`), by task index; unreadable files skipped.
std::vector<json> checkpoint_headers(const std::filesystem::path& sweep_dir);

}  // namespace clogmap::sweep
