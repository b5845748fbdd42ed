// Pour-and-settle fill with the plug closed (physics.md §4): batches of random-size disks at
// random non-overlapping positions just above the pile, settled under the run's own g and
// phi until all N are in and the mean speed < factor * sqrt(g <d>).
#pragma once

#include "engine/config.hpp"
#include "engine/hopper.hpp"
#include "engine/rng.hpp"
#include <functional>

#include "engine/simulation.hpp"

namespace clogmap::engine {

struct FillOutcome {
  double time_s = 0;
  std::int64_t steps = 0;
  bool settled = false;
  double packing_fraction = 0;  // disk area / channel area in the lower half of the pile
};

double mean_speed(const Particles& p);

// The simulation of a hopper run: its walls, derived material, dt, skin and capacity.
SimulationSetup hopper_simulation_setup(const RunConfig& config, const Hopper& hopper);

// `check` is called every few steps with the phase's time; it may throw RunCancelled.
FillOutcome fill_hopper(Simulation& sim, const RunConfig& config, const Hopper& hopper, Rng& rng,
                        const std::function<void(double)>& check);

}  // namespace clogmap::engine
