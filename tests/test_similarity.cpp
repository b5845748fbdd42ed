// The similarity of docs/model.md §8: under (g, phi, E) -> k (g, phi, E) every trajectory is the
// same with t -> t / sqrt(k), and under (rho, phi, E) -> k (rho, phi, E) at fixed g it is the
// same in time too, provided every rule of the protocol (auto dt, fill insertion and settle,
// stop rules, time caps, check and sampling cadences) is written in the model's own scales.
// For k a power of 4 the scaling is exact in floating point (sqrt(k) a power of 2), so the two
// runs must agree bit for bit: the same step counts, positions and outcome, times divided by
// sqrt(k) exactly. Any absolute time, speed or standard gravity left in a rule breaks that.
// For other k the scaled run agrees to rounding over its first steps and then, the pile being
// chaotic, only in its statistics.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "config/run_config_json.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/material.hpp"
#include "engine/rng.hpp"
#include "engine/run.hpp"
#include "engine/simulation.hpp"

using namespace clogmap;
using namespace clogmap::engine;

namespace {

// A small cohesive hopper that drains in a few seconds of wall time.
RunConfig small_run(std::uint64_t seed, int count = 150) {
  const config::json user = {{"particles", {{"count", count}}},
                             {"hopper", {{"throat_length_m", 2e-3}}},
                             {"material", {{"cohesion_N_per_m", 0.002}}},
                             {"seed", seed}};
  return config::to_run_config(config::resolve_run_json(user));
}

// (g, phi, E) -> k (g, phi, E).
RunConfig with_gravity_scaled(RunConfig c, double k) {
  c.gravity_G *= k;
  c.material.cohesion_N_per_m *= k;
  c.material.wall_cohesion_N_per_m *= k;
  c.material.youngs_modulus_Pa *= k;
  return c;
}

// (rho, phi, E) -> k (rho, phi, E) at fixed g.
RunConfig with_density_scaled(RunConfig c, double k) {
  c.particles.density_kg_m3 *= k;
  c.material.cohesion_N_per_m *= k;
  c.material.wall_cohesion_N_per_m *= k;
  c.material.youngs_modulus_Pa *= k;
  return c;
}

}  // namespace

TEST_CASE("auto dt: the time scales are the physics' formulas, the collision at the free-fall speed from the top") {
  RunConfig c = small_run(1);
  c.gravity_G = 0.38;
  const TimeScales t = time_scales(c);
  const DerivedMaterial m = derive_material(c);
  const double r = 0.5 * smallest_diameter_m(c.particles.diameter), rho = c.particles.density_kg_m3;
  const double nu = c.material.poisson_ratio, g = 0.38 * kStandardGravity;
  const double m_eff = 0.5 * sphere_mass(r, rho), r_eff = 0.5 * r, e_star = 0.75 * m.law.normal_stiffness_Pa;
  const double v_max = std::sqrt(2.0 * g * c.hopper.height_m);
  CHECK(t.rayleigh_s ==
        doctest::Approx(std::numbers::pi * r * std::sqrt(rho / m.shear_modulus_Pa) / (0.1631 * nu + 0.8766)).epsilon(1e-12));
  CHECK(t.collision_s == doctest::Approx(2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v_max), 0.2))
                             .epsilon(1e-12));
  const double f_c = 2.0 * std::numbers::pi * c.material.cohesion_N_per_m * r_eff;
  const double overlap = std::pow(f_c / (m.law.normal_stiffness_Pa * std::sqrt(r_eff)), 2.0 / 3.0);
  const double stiffness = 1.5 * m.law.normal_stiffness_Pa * std::sqrt(r_eff * overlap);
  CHECK(t.cohesive_oscillation_s == doctest::Approx(2.0 * std::numbers::pi * std::sqrt(m_eff / stiffness)).epsilon(1e-12));
}

TEST_CASE("auto dt scales as k^-1/2 under (g, phi, E) x k and not at all under (rho, phi, E) x k") {
  const RunConfig c = small_run(1);
  const double dt = auto_time_step(c);
  for (const double k : {1.0 / 16, 16.0, 1.0 / 4096}) {
    CAPTURE(k);
    CHECK(auto_time_step(with_gravity_scaled(c, k)) * std::sqrt(k) == dt);  // bit for bit
    CHECK(auto_time_step(with_density_scaled(c, k)) == dt);
  }
  for (const double k : {0.01, 100.0}) {
    CAPTURE(k);
    CHECK(auto_time_step(with_gravity_scaled(c, k)) * std::sqrt(k) == doctest::Approx(dt).epsilon(1e-14));
    CHECK(auto_time_step(with_density_scaled(c, k)) == doctest::Approx(dt).epsilon(1e-14));
  }
}

TEST_CASE("a whole run scaled by k = 1/16 in (g, phi, E), or by 4 in (rho, phi, E), is the same run bit for bit") {
  const RunConfig base = small_run(3);
  const RunResult a = run(base);
  // Intermittent flow stopped by its rule with the orifice open: the stop rules' pauses, their
  // still-speed and the open-orifice test were all exercised.
  REQUIRE(a.status == RunStatus::wall_stuck);
  REQUIRE(a.restarts > 0);
  const double k = 1.0 / 16;
  const RunResult b = run(with_gravity_scaled(base, k));
  CHECK(b.fill_steps == a.fill_steps);
  CHECK(b.steps == a.steps);
  CHECK(b.status == a.status);
  CHECK(b.discharged == a.discharged);
  CHECK(b.restarts == a.restarts);
  CHECK(b.packing_fraction == a.packing_fraction);
  CHECK(b.max_overlap_ratio_seen == a.max_overlap_ratio_seen);
  CHECK(b.fill_time_s * std::sqrt(k) == a.fill_time_s);
  CHECK(b.sim_time_s * std::sqrt(k) == a.sim_time_s);
  CHECK(b.max_time_s * std::sqrt(k) == a.max_time_s);
  REQUIRE(a.flow_rate_per_s.has_value());
  CHECK(*b.flow_rate_per_s / std::sqrt(k) == doctest::Approx(*a.flow_rate_per_s).epsilon(1e-14));
  CHECK(b.speed.samples == a.speed.samples);  // sampled at the same steps
  CHECK(b.speed.mean_m_per_s == a.speed.mean_m_per_s * std::sqrt(k));

  const RunResult c = run(with_density_scaled(base, 4.0));
  CHECK(c.fill_steps == a.fill_steps);
  CHECK(c.steps == a.steps);
  CHECK(c.discharged == a.discharged);
  CHECK(c.sim_time_s == a.sim_time_s);
  CHECK(c.speed.mean_m_per_s == a.speed.mean_m_per_s);
}

TEST_CASE("k = 100 and k = 0.01: the scaled fill follows the same trajectory to rounding over its first steps") {
  const RunConfig base = small_run(3);
  for (const double k : {100.0, 0.01}) {
    CAPTURE(k);
    const RunConfig scaled = with_gravity_scaled(base, k);
    const Hopper hopper = make_hopper(base.hopper);
    Simulation sa(hopper_simulation_setup(base, hopper)), sb(hopper_simulation_setup(scaled, hopper));
    Rng ra(base.seed), rb(scaled.seed);
    HopperFill fa(sa, base, hopper, ra), fb(sb, scaled, hopper, rb);
    // 10^5 steps (10 ms at 1 G): the first batch fallen onto the plug and into contact. The
    // rounding differences then grow with every collision (1e-13 <d> before the landing,
    // 1e-8 after it, <d> within another 2e5 steps: the pile is chaotic), while a rule on an
    // absolute clock or speed would differ by far more from the first time it applies.
    for (int advance = 0; advance < 2000; ++advance) {
      REQUIRE(fa.advance());
      REQUIRE(fb.advance());
    }
    const Particles &pa = sa.particles(), &pb = sb.particles();
    REQUIRE(pa.size() == pb.size());
    REQUIRE(pa.size() >= 15);
    const double d = mean_diameter_m(base.particles.diameter), v = std::sqrt(base.gravity_G * kStandardGravity * d);
    double worst_x = 0, worst_v = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
      worst_x = std::max({worst_x, std::fabs(pa.x[i] - pb.x[i]) / d, std::fabs(pa.y[i] - pb.y[i]) / d});
      worst_v = std::max({worst_v, std::fabs(pa.vx[i] - pb.vx[i] / std::sqrt(k)) / v,
                          std::fabs(pa.vy[i] - pb.vy[i] / std::sqrt(k)) / v});
    }
    MESSAGE("k = " << k << ": worst position difference " << worst_x << " <d>, speed " << worst_v << " sqrt(g <d>)");
    CHECK(worst_x < 1e-6);
    // A speed differs by the contact frequency (~1/t_c, t_c ~ 20 dt) times a position's difference.
    CHECK(worst_v < 1e-4);
    CHECK(fb.time_s() * std::sqrt(k) == doctest::Approx(fa.time_s()).epsilon(1e-12));
  }
}

TEST_CASE("k = 100 and k = 0.01: the same outcome statistics over seeds") {
  // Past its first steps a scaled run is another sample of the same process: its packing,
  // fill time x sqrt(k), discharged fraction and clog count agree with the unscaled runs'
  // within 3 standard errors of the difference of their means.
  constexpr int kSeeds = 6;
  struct Sample {
    std::vector<double> packing, fill_time, discharged;
  };
  auto sample = [](double k) {
    Sample s;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const RunResult r = run(with_gravity_scaled(small_run(seed, 100), k));
      s.packing.push_back(r.packing_fraction);
      s.fill_time.push_back(r.fill_time_s * std::sqrt(k));
      s.discharged.push_back(r.discharged_fraction);
    }
    return s;
  };
  auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (const double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  auto variance = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double sum = 0;
    for (const double x : v) sum += (x - m) * (x - m);
    return sum / static_cast<double>(v.size() - 1);
  };
  auto agree = [&](const std::vector<double>& a, const std::vector<double>& b) {
    const double se = std::sqrt((variance(a) + variance(b)) / kSeeds);
    return std::fabs(mean(a) - mean(b)) <= 3.0 * se;
  };
  const Sample base = sample(1.0);
  for (const double k : {100.0, 0.01}) {
    CAPTURE(k);
    const Sample scaled = sample(k);
    CHECK(agree(base.packing, scaled.packing));
    CHECK(agree(base.fill_time, scaled.fill_time));
    CHECK(agree(base.discharged, scaled.discharged));
  }
}
