// Whole-run behaviour: a small hopper drains without cohesion and clogs with strong cohesion;
// the same config and seed give bit-identical results, in one process and across processes.
#include <doctest/doctest.h>

#include <fstream>

#include "config/run_config_json.hpp"
#include "engine/filled_hopper.hpp"
#include "engine/observe.hpp"
#include "engine/run.hpp"
#include "test_helpers.hpp"

using namespace clogmap;

namespace {

engine::RunConfig small_hopper(double phi, int n = 200) {
  const config::json user = {{"particles", {{"count", n}}},
                             {"hopper", {{"throat_length_m", 2e-3}}},
                             {"material", {{"cohesion_N_per_m", phi}}}};
  return config::to_run_config(config::resolve_run_json(user));
}

// The result without its wall-clock fields, as canonical text.
std::string result_bits(const engine::RunResult& r) {
  config::json j = config::result_to_json(r, config::json::object());
  j.erase("wall_time_s");
  j.erase("particle_steps_per_s");
  return config::canonical_dump(j);
}

}  // namespace

TEST_CASE("a small fast-preset hopper drains at phi = 0 at a Beverloo-scale rate") {
  const engine::RunResult r = engine::run(small_hopper(0.0));
  CHECK(engine::to_string(r.status) == std::string("drained"));
  CHECK(r.discharged >= 190);
  CHECK(r.fill_settled);
  REQUIRE(r.flow_rate_per_s.has_value());
  // The Beverloo estimate sets the stop-criteria scale; the measured rate is of its order.
  const double estimate = r.n_particles / r.t_drain_estimate_s;
  CHECK(*r.flow_rate_per_s > 0.3 * estimate);
  CHECK(*r.flow_rate_per_s < 3.0 * estimate);
  CHECK(r.speed.samples > 0);
  CHECK(r.throat_profile.peak_m_per_s.has_value());
  CHECK(r.bond_at_plug_removal.samples > 0);
  CHECK(r.bond_at_plug_removal.zero == r.bond_at_plug_removal.samples);  // phi = 0: Bo = 0
  CHECK(r.packing_fraction > 0.7);
  CHECK(r.packing_fraction < 0.92);
  CHECK(r.particle_steps > static_cast<std::uint64_t>(r.steps));
}

TEST_CASE("a small fast-preset hopper clogs at 1 G with phi = 0.5 N/m") {
  const engine::RunResult r = engine::run(small_hopper(0.5));
  CHECK(engine::to_string(r.status) == std::string("clogged"));
  CHECK(r.discharged_fraction < 0.5);
  REQUIRE(r.clog_time_s.has_value());
  REQUIRE(r.avalanche_size.has_value());
  CHECK(*r.avalanche_size == r.discharged);
  REQUIRE(r.bond_at_plug_removal.mean().has_value());
  CHECK(*r.bond_at_plug_removal.mean() > 1.0);  // cohesion beats weight in the neck
}

TEST_CASE("Bond numbers of a frozen configuration scale exactly as phi / g") {
  engine::FilledHopper filled = engine::fill_only(small_hopper(0.01, 120));
  const int n = 120;
  engine::ContactLaw earth_law, moon_law;  // the Bond number reads only the law's cohesion
  earth_law.work_of_adhesion_N_per_m = 0.01;
  moon_law.work_of_adhesion_N_per_m = 0.04;
  engine::DischargeObserver earth(filled.hopper, n, 9.8, earth_law, 400.0);
  engine::DischargeObserver moon(filled.hopper, n, 9.8 * 0.16, moon_law, 400.0);
  engine::BondHistogram a, b;
  earth.sample_bond(*filled.simulation, a);
  moon.sample_bond(*filled.simulation, b);
  REQUIRE(a.samples > 10);
  CHECK(a.samples == b.samples);
  CHECK(*b.mean() / *a.mean() == doctest::Approx(4.0 / 0.16).epsilon(1e-12));
  CHECK(*b.geometric_mean() / *a.geometric_mean() == doctest::Approx(4.0 / 0.16).epsilon(1e-12));
}

TEST_CASE("the same config and seed give bit-identical results, run after run") {
  engine::RunConfig c = small_hopper(0.01, 120);
  c.max_time_s = 0.01;
  const std::string first = result_bits(engine::run(c));
  CHECK(first == result_bits(engine::run(c)));
  c.seed = 2;
  CHECK(first != result_bits(engine::run(c)));
}

TEST_CASE("the same config and seed give bit-identical result files across processes") {
  const std::string dir = test::scratch_dir("determinism");
  const std::string args = " run --set particles.count=120 --set hopper.throat_length_m=0.002 --set max_time_s=0.01 --seed 5";
  for (const char* name : {"a", "b"}) {
    const auto r = test::run_command(test::binary() + args + " --out " + dir + "/" + name + ".json");
    REQUIRE(r.exit_status == 0);
  }
  auto load = [&](const char* name) {
    std::ifstream in(dir + "/" + name + ".json");
    config::json j = config::json::parse(in);
    j.erase("wall_time_s");
    j.erase("particle_steps_per_s");
    return config::canonical_dump(j);
  };
  CHECK(load("a") == load("b"));
}

TEST_CASE("max_overlap_ratio_seen is the largest overlap / R_eff (wall: / R) of the run") {
  engine::SimulationSetup setup = engine::default_simulation_setup();
  setup.dt_s = 1e-8;
  setup.gravity_m_per_s2 = 0.0;
  setup.skin_m = 1e-5;
  setup.cell_size_m = 1e-3;
  setup.capacity = 4;
  setup.walls.push_back({-1e-2, 0.0, 1e-2, 0.0});  // a floor at y = 0
  engine::Simulation sim(setup);
  // Two equal disks (R_eff = R / 2) overlapping by 2% of R_eff; one disk 1% of R into the floor.
  const double r = 1e-4, pair_overlap = 0.02 * 0.5 * r, wall_overlap = 0.01 * r;
  sim.add_particle(0.0, 5e-3, r);
  sim.add_particle(2 * r - pair_overlap, 5e-3, r);
  sim.add_particle(5e-3, r - wall_overlap, r);
  sim.compute_forces();
  CHECK(sim.max_overlap_ratio_seen() == doctest::Approx(0.02).epsilon(1e-9));
  // Pressed harder into the floor, the wall contact becomes the largest; the maximum keeps it.
  engine::Simulation wall_first(setup);
  wall_first.add_particle(0.0, 5e-3, r);
  wall_first.add_particle(2 * r - pair_overlap, 5e-3, r);
  wall_first.add_particle(5e-3, r - 0.03 * r, r);
  wall_first.compute_forces();
  CHECK(wall_first.max_overlap_ratio_seen() == doctest::Approx(0.03).epsilon(1e-9));
  // Its result key: a whole run reports the running maximum, below the stop limit.
  const engine::RunResult run = engine::run(small_hopper(0.0, 100));
  CHECK(run.max_overlap_ratio_seen > 0);
  CHECK(run.max_overlap_ratio_seen < 0.5);
  CHECK(config::result_to_json(run, config::json::object()).at("max_overlap_ratio_seen").get<double>() ==
        run.max_overlap_ratio_seen);
}
