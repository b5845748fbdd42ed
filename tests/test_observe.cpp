// The discharge observers (engine/observe): the throat profile keeps the crossings of the
// middle 50% of the flow in 10 equal bins across D; speed statistics and v_y percentiles.
#include <doctest/doctest.h>

#include <cmath>

#include "engine/hopper.hpp"
#include "engine/observe.hpp"
#include "engine/simulation.hpp"

using namespace clogmap::engine;

namespace {

// The default law with work of adhesion phi and cohesion model `model`.
ContactLaw law_with(double phi, CohesionModel model = CohesionModel::dmt) {
  RunConfig c;
  c.material.cohesion_N_per_m = phi;
  c.material.cohesion_model = model;
  return derive_material(c).law;
}

// No walls, no gravity: the observers see only where the test puts the disks.
Simulation bare_simulation(const RunConfig& config = {}) {
  SimulationSetup setup = default_simulation_setup(config);
  setup.dt_s = 1e-9;
  setup.gravity_m_per_s2 = 0.0;
  setup.skin_m = 1e-5;
  setup.cell_size_m = 1e-3;
  setup.capacity = 256;
  return Simulation(setup);
}

std::size_t index_of(const Simulation& sim, std::uint32_t id) {
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  FAIL("no particle " << id);
  return 0;
}

}  // namespace

TEST_CASE("throat profile: crossings in [t_first + T/4, t_first + 3T/4] only, binned across D") {
  const Hopper hopper = make_hopper(HopperParams{});
  Simulation sim = bare_simulation();
  const double d = hopper.orifice_m, above = hopper.y_mid_throat_m + 1e-4;
  // Tiny disks, so that none touches another wherever the events put them.
  for (int k = 0; k < 10; ++k) sim.add_particle(1e-4 * k, above, 1e-6);
  DischargeObserver obs(hopper, 10, 9.8, law_with(0.0), 400.0);
  obs.start(sim);
  // Event: particle `id` moved to (x, y) with downward speed v at time t, then one tiny step.
  auto event = [&](std::uint32_t id, double t, double x, double y, double v) {
    Particles& p = sim.particles_mutable();
    const std::size_t i = index_of(sim, id);
    p.x[i] = x;
    p.y[i] = y;
    p.vy[i] = -v;
    obs.check(sim, t);
    p.vy[i] = 0;
    sim.step();
  };
  const double mid_below = hopper.y_mid_throat_m - 1e-4;
  event(0, 0.0, 0.0, hopper.y_removal_m - 1e-4, 1.0);  // first exit: t_first = 0
  event(1, 0.1, 0.01 * d, mid_below, 9.0);             // before the window: ignored
  event(2, 0.3, 0.01 * d, mid_below, 2.0);             // bin 5
  event(3, 0.4, -0.01 * d, mid_below, 2.0);            // bin 4
  event(4, 0.5, -0.45 * d, mid_below, 1.0);            // bin 0
  event(5, 0.55, -0.35 * d, mid_below, 1.0);           // bin 1
  event(6, 0.6, 0.35 * d, mid_below, 1.0);             // bin 8
  event(7, 0.7, 0.45 * d, mid_below, 3.0);             // bin 9
  event(8, 0.9, 0.45 * d, mid_below, 9.0);             // after the window: ignored
  event(9, 1.0, 0.0, hopper.y_removal_m - 1e-4, 1.0);  // last exit: T = 1
  RunResult r;
  obs.finish(r);
  const ThroatProfile& tp = r.throat_profile;
  for (int b = 0; b < ThroatProfile::kBins; ++b)
    CHECK(tp.x_m[b] == doctest::Approx(-0.5 * d + (b + 0.5) * d / 10));
  CHECK(tp.v_m_per_s[5].value_or(-1) == doctest::Approx(2.0));
  CHECK(tp.v_m_per_s[4].value_or(-1) == doctest::Approx(2.0));
  CHECK(tp.v_m_per_s[0].value_or(-1) == doctest::Approx(1.0));
  CHECK(tp.v_m_per_s[9].value_or(-1) == doctest::Approx(3.0));
  CHECK_FALSE(tp.v_m_per_s[2].has_value());
  CHECK(tp.count[5] == 1);
  CHECK(tp.count[9] == 1);  // the late crossing in bin 9 is not counted
  CHECK(tp.peak_m_per_s.value_or(-1) == doctest::Approx(3.0));
  // flatness = mean of bins 0, 1, 8, 9 over mean of bins 4, 5 = 1.5 / 2.
  CHECK(tp.flatness.value_or(-1) == doctest::Approx(0.75));
  CHECK(r.discharged == 2);
}

TEST_CASE("speed statistics over disks above the exit: mean, std and v_y percentiles") {
  const Hopper hopper = make_hopper(HopperParams{});
  Simulation sim = bare_simulation();
  // 200 disks above the exit with v_y uniform on (-0.2, 0) m/s; one below the exit, ignored.
  const int n = 200;
  for (int k = 0; k < n; ++k) sim.add_particle(1e-4 * k, 0.01, 1e-6, 0.0, -0.2 * (k + 0.5) / n);
  sim.add_particle(0.0, -1e-3, 1e-6, 0.0, -5.0);
  DischargeObserver obs(hopper, n + 1, 9.8, law_with(0.0), 400.0);
  obs.sample_speeds(sim);
  RunResult r;
  obs.finish(r);
  CHECK(r.speed.samples == static_cast<std::uint64_t>(n));
  CHECK(r.speed.mean_m_per_s == doctest::Approx(0.1));
  CHECK(r.speed.std_m_per_s == doctest::Approx(0.2 / std::sqrt(12.0)).epsilon(0.01));
  // Percentiles from a fine histogram: within two of its bins (span 2 max / 4000).
  const double bin = 2 * r.speed.histogram_max_m_per_s / 4000;
  CHECK(std::fabs(r.speed.vy_p5_m_per_s - -0.19) < 2 * bin);
  CHECK(std::fabs(r.speed.vy_p95_m_per_s - -0.01) < 2 * bin);
}

TEST_CASE("granular Bond number of a touching pair in the neck: 3 phi R_eff / (2 rho R_i^3 g) for each, hand-computed") {
  const Hopper hopper = make_hopper(HopperParams{});
  Simulation sim = bare_simulation();
  const double r1 = 1e-4, r2 = 1.5e-4, y = hopper.y_orifice_m + 0.5e-3;
  sim.add_particle(0.0, y, r1, 0.0, 0.0);
  sim.add_particle(r1 + r2 - 1e-7, y, r2, 0.0, 0.0);  // touching
  sim.add_particle(3e-3, y, r1, 0.0, 0.0);            // in the neck, alone: not counted
  sim.step(1);                                       // builds the list the observer reads
  const double phi = 0.01, rho = 400.0, g = 9.8;
  DischargeObserver obs(hopper, 3, g, law_with(phi), rho);
  BondHistogram h;
  obs.sample_bond(sim, h);
  const double r_eff = r1 * r2 / (r1 + r2);
  const double bo1 = 3.0 * phi * r_eff / (2.0 * rho * r1 * r1 * r1 * g);
  const double bo2 = 3.0 * phi * r_eff / (2.0 * rho * r2 * r2 * r2 * g);
  CHECK(h.samples == 2);
  CHECK(h.sum == doctest::Approx(bo1 + bo2).epsilon(1e-9));
  CHECK(*h.mean() == doctest::Approx(0.5 * (bo1 + bo2)).epsilon(1e-9));
}

TEST_CASE("Bond number under JKR: 9 phi R_eff / (8 rho R_i^3 g), and a held contact counts until its pull-off distance") {
  // The observer weighs the law's own pull-off (JKR 1.5 pi phi R_eff, not DMT's 2 pi phi R_eff)
  // and asks the law whether a pair touches: a JKR pair pulled a little apart still holds.
  const Hopper hopper = make_hopper(HopperParams{});
  const double r1 = 1e-4, r2 = 1.5e-4, y = hopper.y_orifice_m + 0.5e-3, phi = 0.05, rho = 400.0, g = 9.8;
  const double r_eff = r1 * r2 / (r1 + r2);
  const double bo1 = 9.0 * phi * r_eff / (8.0 * rho * r1 * r1 * r1 * g);
  const double bo2 = 9.0 * phi * r_eff / (8.0 * rho * r2 * r2 * r2 * g);
  for (const CohesionModel model : {CohesionModel::jkr, CohesionModel::dmt}) {
    CAPTURE(static_cast<int>(model));
    RunConfig c;
    c.material.cohesion_N_per_m = phi;
    c.material.cohesion_model = model;
    Simulation sim = bare_simulation(c);
    sim.add_particle(0.0, y, r1, 0.0, 0.0);
    sim.add_particle(r1 + r2 - 1e-7, y, r2, 0.0, 0.0);  // touching: the law closes the contact
    sim.step(1);
    DischargeObserver obs(hopper, 2, g, law_with(phi, model), rho);
    BondHistogram touching;
    obs.sample_bond(sim, touching);
    // Apart by half the JKR pull-off distance: a closed JKR contact still holds, DMT's is open.
    const double apart = 0.5 * jkr_pull_off_distance_m(law_with(phi, CohesionModel::jkr), r_eff);
    sim.particles_mutable().x[1] = sim.particles().x[0] + r1 + r2 + apart;
    BondHistogram stretched;
    obs.sample_bond(sim, stretched);
    if (model == CohesionModel::jkr) {
      CHECK(touching.samples == 2);
      CHECK(touching.sum == doctest::Approx(bo1 + bo2).epsilon(1e-9));
      CHECK(stretched.samples == 2);
    } else {
      CHECK(touching.sum == doctest::Approx(4.0 / 3.0 * (bo1 + bo2)).epsilon(1e-9));
      CHECK(stretched.samples == 0);
    }
  }
}
