// Pour-and-settle fill with the plug closed (physics.md §4): batches of random-size disks at
// random non-overlapping positions just above the pile, settled under the run's own g and
// phi until all N are in and the mean speed < factor * sqrt(g <d>). Two things make it cheap
// without changing the pour: a batch starts moving down at the speed it would have had falling
// through a band 1 / kCompression as tall (each disk meets the pile as fast as before, sooner),
// and once the last batch has landed the pile's remaining motion is damped (a velocity factor
// per check, time constant kSettleDampingTimes sqrt(<d>/g)) so that it reaches the settle
// criterion without ringing.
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

// A batch is placed at a packing of 0.3 / kCompression in a band kCompression as tall as one
// at 0.3 would be.
inline constexpr double kCompression = 2.0 / 3.0;
inline constexpr double kSettleDampingTimes = 1.0;

double mean_speed(const Particles& p);

// Downward start speed of a disk whose lowest point is height_m above its band's bottom: the
// speed reached by falling (1 / kCompression - 1) height_m, so that it reaches the band's
// bottom at the speed of a fall from height_m / kCompression.
double matched_fall_speed(double height_m, double gravity_m_per_s2);

// Whether the batch of disks [batch_begin, end) has landed: all of it below its band's bottom,
// or, once it has had the time to fall through the band (min_flight_s), slower on average
// than landed_speed.
bool batch_landed(const Particles& p, std::size_t batch_begin, double band_bottom_m, double since_insert_s,
                  double min_flight_s, double landed_speed_m_per_s);

// Velocity factor applied every interval_s of the final settle.
double settle_damping_factor(double interval_s, double gravity_m_per_s2, double mean_diameter_m);

// The simulation of a hopper run: its walls, derived material, dt, skin and capacity.
SimulationSetup hopper_simulation_setup(const RunConfig& config, const Hopper& hopper);

// `check` is called every few steps with the phase's time; it may throw RunCancelled.
FillOutcome fill_hopper(Simulation& sim, const RunConfig& config, const Hopper& hopper, Rng& rng,
                        const std::function<void(double)>& check);

}  // namespace clogmap::engine
