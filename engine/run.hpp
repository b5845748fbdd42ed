// The engine's entry point: one simulation, a pure function of its config (seed included).
// No threads, no files; the caller may watch progress and ask it to stop through RunHooks.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "engine/config.hpp"
#include "engine/result.hpp"

namespace clogmap::engine {

struct RunProgress {
  const char* phase;       // "fill" | "discharge"
  double sim_time_s;       // within the phase
  double phase_time_limit_s;
  int present;             // particles in the system
  int discharged;
  std::uint64_t particle_steps;
};

struct RunHooks {
  // Called every ~progress_interval_s of simulated time; must not throw.
  std::function<void(const RunProgress&)> on_progress;
  double progress_interval_s = 0.01;
  // When set and true, the run stops at the next check and run() throws RunCancelled.
  const std::atomic<bool>* cancel = nullptr;
  bool capture_snapshots = false;  // fill RunResult::snapshots at plug removal and at the end
  // With capture_snapshots: also one every this much simulated discharge time (0: none),
  // labelled "t_<ms>ms" (0.1 ms resolution) by its time since plug removal.
  double snapshot_interval_s = 0.0;
  // Checkpoints: when set, the run hands its whole state (ResumableRun::save_state) to this
  // every checkpoint_interval_s of wall time, and once more when cancelled, just before it
  // throws RunCancelled, so that a stopped run loses nothing. Not with capture_snapshots.
  std::function<void(const std::string& state, const RunProgress& at)> on_checkpoint;
  double checkpoint_interval_s = 600.0;
};

struct RunCancelled {};

// Throws std::invalid_argument (message starts with the offending key's dotted path) for
// parameters the engine cannot run (e.g. dt above the stable bound without force_dt).
// `resume_state` (a checkpoint's bytes, from RunHooks::on_checkpoint): go on from there.
RunResult run(const RunConfig& config, const RunHooks& hooks = {}, std::string_view resume_state = {});

}  // namespace clogmap::engine
