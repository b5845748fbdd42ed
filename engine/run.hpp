// The engine's entry point: one simulation, a pure function of its config (seed included).
// No threads, no files; the caller may watch progress and ask it to stop through RunHooks.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "engine/config.hpp"
#include "engine/fill.hpp"
#include "engine/discharge.hpp"
#include "engine/hopper.hpp"
#include "engine/observe.hpp"
#include "engine/result.hpp"
#include "engine/rng.hpp"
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
  // Checkpoints: when set, the run hands its whole state (ResumableRun::save_state) to this
  // every checkpoint_interval_s of wall time, and once more when cancelled, just before it
  // throws RunCancelled, so that a stopped run loses nothing. Not with capture_snapshots.
  std::function<void(const std::string& state, const RunProgress& at)> on_checkpoint;
  double checkpoint_interval_s = 600.0;
};

struct RunCancelled {};

// The hopper filled and settled, plug still in: the state at plug removal, for
// export-lammps and the benchmarks. Same fill as run() for the same config and seed.
struct FilledHopper {
  Hopper hopper;
  std::unique_ptr<Simulation> simulation;
  FillOutcome fill;
};
// With `record`: the fill's batches and rules too (export-lammps --fill lammps).
FilledHopper fill_only(const RunConfig& config, engine::FillRecord* record = nullptr);

// One run as a process that advances a check interval at a time and whose whole state can be
// saved between two advances: a ResumableRun made from those bytes, with the same config and
// the same build, continues bit for bit, so a checkpointed run gives the result it would have
// given uninterrupted. run() drives one from start (or from a checkpoint) to its end.
class ResumableRun {
 public:
  // Throws std::invalid_argument for parameters the engine cannot run (see run()).
  explicit ResumableRun(const RunConfig& config);
  // From save_state's bytes; throws std::runtime_error when they are not a state of this
  // config (seed, N, dt) written by this build and model version, or are cut short.
  ResumableRun(const RunConfig& config, std::string_view state);
  ResumableRun(const ResumableRun&) = delete;
  ResumableRun& operator=(const ResumableRun&) = delete;

  // One check interval of the fill or the discharge; false once the run has ended.
  bool advance();
  const char* phase() const;  // "fill" | "discharge" | "done"
  double phase_time_s() const;
  double phase_time_limit_s() const;  // the discharge's time cap; 0 in the fill
  int discharged() const;
  const Simulation& simulation() const { return *sim_; }

  // Between advances, before the end.
  std::string save_state() const;
  // Once advance() has returned false: the run's result (wall time summed over every
  // stretch it ran, checkpoints included).
  RunResult finish();

 private:
  enum class Phase : std::uint8_t { fill, discharge, done };
  void end_fill();
  void make_observer();
  DischargeSetup discharge_setup() const;
  template <typename Self, typename F>
  static void result_fields(Self& self, F&& field);

  RunConfig config_;
  Hopper hopper_;
  std::unique_ptr<Simulation> sim_;
  Rng rng_;
  Phase phase_ = Phase::fill;
  RunResult result_;  // filled as the phases end
  std::unique_ptr<HopperFill> fill_;
  DrainEstimate drain_{};
  std::unique_ptr<DischargeObserver> observer_;
  std::unique_ptr<Discharge> discharge_;
  double wall_s_before_ = 0.0;  // in earlier stretches, before the checkpoint this one began from
  std::int64_t wall_start_ns_;
};

// Throws std::invalid_argument (message starts with the offending key's dotted path) for
// parameters the engine cannot run (e.g. dt above the stable bound without force_dt).
// `resume_state` (a checkpoint's bytes, from RunHooks::on_checkpoint): go on from there.
RunResult run(const RunConfig& config, const RunHooks& hooks = {}, std::string_view resume_state = {});

}  // namespace clogmap::engine
