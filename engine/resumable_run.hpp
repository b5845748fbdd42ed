// One run as a process that advances a check interval at a time and whose whole state can be
// saved between two advances (checkpoints). Its parts (the fill, the discharge, the observers)
// are the engine's own: they stay behind the Impl, so that this header names none of them.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "engine/config.hpp"
#include "engine/result.hpp"

namespace clogmap::engine {

class Simulation;

// A ResumableRun made from save_state's bytes, with the same config and the same build,
// continues bit for bit, so a checkpointed run gives the result it would have given
// uninterrupted. run() (run.hpp) drives one from start (or from a checkpoint) to its end.
class ResumableRun {
 public:
  // Throws std::invalid_argument for parameters the engine cannot run (see run()).
  explicit ResumableRun(const RunConfig& config);
  // From save_state's bytes; throws std::runtime_error when they are not a state of this
  // config (seed, N, dt) written by this build and model version, or are cut short.
  ResumableRun(const RunConfig& config, std::string_view state);
  ResumableRun(const ResumableRun&) = delete;
  ResumableRun& operator=(const ResumableRun&) = delete;
  ~ResumableRun();

  // One check interval of the fill or the discharge; false once the run has ended.
  bool advance();
  const char* phase() const;  // "fill" | "discharge" | "done"
  double phase_time_s() const;
  double phase_time_limit_s() const;  // the discharge's time cap; 0 in the fill
  int discharged() const;
  const Simulation& simulation() const;

  // Between advances, before the end.
  std::string save_state() const;
  // Once advance() has returned false: the run's result (wall time summed over every
  // stretch it ran, checkpoints included).
  RunResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clogmap::engine
