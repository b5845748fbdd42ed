// The fill (engine/fill): a batch's matched fall speed, its landing test, the settle damping,
// and a whole fill ending at physics.md's settle criterion with every disk in.
#include <doctest/doctest.h>

#include <cmath>

#include "config/run_config_json.hpp"
#include "engine/fill.hpp"
#include "engine/run.hpp"

using namespace clogmap;
using namespace clogmap::engine;

namespace {

SimulationSetup free_flight_setup(double g) {
  RunConfig c;
  return {derive_material(c), 1e-6, g, {}, 1e-5, 1e-3, 4};
}

}  // namespace

TEST_CASE("a disk with the matched fall speed meets the band's bottom as fast as a fall from h / kCompression") {
  const double g = 9.8, h = 2e-3;
  const double v0 = matched_fall_speed(h, g);
  CHECK(v0 * v0 == doctest::Approx(2 * g * h * (1 / kCompression - 1)));
  // Free flight in the engine: the speed when the disk has fallen h.
  Simulation sim(free_flight_setup(g));
  sim.add_particle(0.0, h, 1e-4, 0.0, -v0);
  while (sim.particles().y[0] > 0) sim.step();
  const double speed = -sim.particles().vy[0];
  const double expected = std::sqrt(2 * g * h / kCompression);
  CHECK(speed == doctest::Approx(expected).epsilon(0.01));  // within one step of 1 us
  // And sooner than from rest at h / kCompression.
  const double flight = sim.time(), from_rest = std::sqrt(2 * h / kCompression / g);
  CHECK(flight < 0.5 * from_rest);
  CHECK(matched_fall_speed(0.0, g) == 0.0);
  CHECK(matched_fall_speed(-1e-3, g) == 0.0);
}

TEST_CASE("a batch has landed when it is below its band, or slow once it had the time to fall") {
  Simulation sim(free_flight_setup(9.8));
  sim.add_particle(0.0, 0.0, 1e-4);        // the pile
  sim.add_particle(0.0, 1e-3, 1e-4, 0.0, -0.1);  // the batch: two disks
  sim.add_particle(5e-4, 1.2e-3, 1e-4, 0.0, -0.1);
  const Particles& p = sim.particles();
  const double landed_speed = 0.02;
  // Inside the band (bottom at 0.5 mm), fast: not landed.
  CHECK_FALSE(batch_landed(p, 1, 5e-4, 1.0, 0.0, landed_speed));
  // Below the band: landed whatever the speed.
  CHECK(batch_landed(p, 1, 2e-3, 0.0, 1.0, landed_speed));
  // Slow inside the band: landed only once the flight time is over (a batch at rest in its band
  // is starting to fall, not landed).
  Particles& q = sim.particles_mutable();
  q.vy[1] = q.vy[2] = -0.01;
  CHECK_FALSE(batch_landed(p, 1, 5e-4, 0.01, 0.02, landed_speed));
  CHECK(batch_landed(p, 1, 5e-4, 0.03, 0.02, landed_speed));
  // Mean speed, not the slowest disk: one fast disk of two keeps the batch in the air.
  q.vy[2] = -0.2;
  CHECK_FALSE(batch_landed(p, 1, 5e-4, 0.03, 0.02, landed_speed));
  // No batch yet: nothing has landed.
  CHECK_FALSE(batch_landed(p, 3, 5e-4, 1.0, 0.0, landed_speed));
}

TEST_CASE("the settle damping decays velocities with time constant kSettleDampingTimes sqrt(<d>/g)") {
  const double g = 9.8, d = 2e-4, tau = kSettleDampingTimes * std::sqrt(d / g);
  CHECK(settle_damping_factor(tau, g, d) == doctest::Approx(std::exp(-1.0)));
  // Same decay per unit of sqrt(d/g) at any gravity: the protocol is the same at 0.01 G.
  CHECK(settle_damping_factor(1e-3, g, d) == doctest::Approx(settle_damping_factor(1e-2, g / 100, d)));
}

TEST_CASE("a fill puts every disk in and stops at the settle criterion, plug closed") {
  const config::json user = {{"particles", {{"count", 120}}},
                             {"hopper", {{"throat_length_m", 2e-3}}},
                             {"material", {{"cohesion_N_per_m", 0.01}}}};
  const RunConfig cfg = config::to_run_config(config::resolve_run_json(user));
  const FilledHopper filled = fill_only(cfg);
  CHECK(filled.fill.settled);
  const Particles& p = filled.simulation->particles();
  REQUIRE(p.size() == 120);
  double d_sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    d_sum += 2 * p.radius[i];
    CHECK(p.y[i] > filled.hopper.y_exit_m);  // held by the plug
  }
  const double g = cfg.gravity_G * kStandardGravity;
  CHECK(mean_speed(p) < cfg.fill.settle_speed_factor * std::sqrt(g * d_sum / 120));
  CHECK(filled.fill.packing_fraction > 0.7);
  CHECK(filled.fill.packing_fraction < 0.92);
  CHECK(static_cast<double>(filled.fill.steps) == doctest::Approx(filled.fill.time_s / filled.simulation->dt()).epsilon(1e-6));
}
