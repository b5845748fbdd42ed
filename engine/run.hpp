// The engine's entry point: one simulation, a pure function of its config (seed included).
// No threads, no files; the caller may watch progress and ask it to stop through RunHooks.
#pragma once

#include <atomic>
#include <functional>

#include <memory>

#include "engine/config.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/result.hpp"
#include "engine/simulation.hpp"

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
};

struct RunCancelled {};

// The hopper filled and settled, plug still in: the state at plug removal, for
// export-lammps and the benchmarks. Same fill as run() for the same config and seed.
struct FilledHopper {
  Hopper hopper;
  std::unique_ptr<Simulation> simulation;
  FillOutcome fill;
};
FilledHopper fill_only(const RunConfig& config);

// Throws std::invalid_argument (message starts with the offending key's dotted path) for
// parameters the engine cannot run (e.g. dt above the stable bound without force_dt).
RunResult run(const RunConfig& config, const RunHooks& hooks = {});

}  // namespace clogmap::engine
