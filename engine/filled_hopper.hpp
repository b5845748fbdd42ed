// The hopper filled and settled, plug still in: the state at plug removal, for export-lammps,
// the benchmarks and the tests. Same fill as run() for the same config and seed.
#pragma once

#include <memory>

#include "engine/config.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/simulation.hpp"

namespace clogmap::engine {

struct FilledHopper {
  Hopper hopper;
  std::unique_ptr<Simulation> simulation;
  FillOutcome fill;
};
// With `record`: the fill's batches and rules too (export-lammps --fill lammps).
FilledHopper fill_only(const RunConfig& config, engine::FillRecord* record = nullptr);

}  // namespace clogmap::engine
