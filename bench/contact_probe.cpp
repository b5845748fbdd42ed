// bench/contact_probe: the engine's own law in the two experiments bench/lammps_contact_check.py
// repeats in LAMMPS, which `clogmap contact` (a binary collision) cannot stage: one JSON line.
//
//   bench_contact_probe pull-off R [--set key=value ...]
//     Two disks of radius R, no gravity, from the zero-load JKR overlap pulled apart
//     quasi-statically (positions set, no velocity, so no damping) in steps of 1e-4 of the
//     pull-off distance: the strongest pull and the separation beyond 2 R at which the contact
//     broke, with the analytic 3 pi gamma R_eff and (3 pi^2 gamma^2 R_eff / (16 E*^2))^(1/3).
//   bench_contact_probe rolling R V0 STEPS1 STEPS2 [--set key=value ...]
//     A disk of radius R on a floor under g = gravity_G G, started rolling at V0 at its static
//     overlap: its speed after STEPS1 and STEPS1 + STEPS2 steps, the deceleration between, and
//     the analytic (5/7) mu_roll g of a capped rolling resistance.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"
#include "engine/material.hpp"
#include "engine/simulation.hpp"

using namespace clogmap;

namespace {

engine::RunConfig config_of(const std::vector<std::string>& sets) {
  return config::to_run_config(config::resolve_run_json(config::json::object(), sets));
}

config::json pull_off(double r, const engine::RunConfig& c) {
  const engine::DerivedMaterial m = engine::derive_material(c);
  const engine::ContactLaw& law = m.law;
  const double r_eff = 0.5 * r, gamma = 0.5 * law.work_of_adhesion_N_per_m, e = engine::hertz_modulus_Pa(law);
  const double distance = engine::jkr_pull_off_distance_m(law, r_eff);
  const double a0 = std::cbrt(9.0 * std::numbers::pi * gamma * r_eff * r_eff / e);
  engine::SimulationSetup s = engine::few_disks_setup(c, r, 2);
  s.dt_s = 1e-8;
  engine::Simulation sim(s);
  const double start = 2 * r - a0 * a0 / (3.0 * r_eff), step = 1e-4 * distance;
  sim.add_particle(0.0, 0.0, r);
  sim.add_particle(start, 0.0, r);
  engine::Particles& p = sim.particles_mutable();
  double strongest = 0, broke_at = -1;
  for (double d = start; d < 2 * r + 4 * distance; d += step) {
    p.x[1] = d;
    sim.compute_forces();
    if (p.fx[0] == 0.0 && d > 2 * r) {
      broke_at = d - 2 * r;
      break;
    }
    strongest = std::max(strongest, p.fx[0]);
  }
  return {{"pull_off_force_N", strongest},
          {"pull_off_distance_m", broke_at},
          {"analytic_pull_off_force_N", 3.0 * std::numbers::pi * gamma * r_eff},
          {"analytic_pull_off_distance_m", distance},
          {"zero_load_overlap_m", a0 * a0 / (3.0 * r_eff)}};
}

config::json rolling(double r, double v0, long steps1, long steps2, const engine::RunConfig& c) {
  const engine::DerivedMaterial m = engine::derive_material(c);
  const double g = c.gravity_G * engine::kStandardGravity;
  const double mass = engine::sphere_mass(r, m.density_kg_m3);
  const double overlap = std::pow(mass * g / (m.law.normal_stiffness_Pa * std::sqrt(r)), 2.0 / 3.0);
  engine::SimulationSetup s = engine::few_disks_setup(c, r, 1);
  s.gravity_m_per_s2 = g;
  s.walls = {{-1.0, 0.0, 1.0, 0.0, true, true}};
  engine::Simulation sim(s);
  sim.add_particle(0.0, r - overlap, r, v0, 0.0, -v0 / r);
  sim.step(static_cast<int>(steps1));
  const double v1 = sim.particles().vx[0], t1 = sim.time();
  sim.step(static_cast<int>(steps2));
  const double v2 = sim.particles().vx[0], t2 = sim.time();
  return {{"dt_s", sim.dt()},
          {"static_overlap_m", overlap},
          {"v1_m_per_s", v1},
          {"v2_m_per_s", v2},
          {"omega2_rad_per_s", sim.particles().omega[0]},
          {"deceleration_m_per_s2", (v1 - v2) / (t2 - t1)},
          {"analytic_deceleration_m_per_s2", 5.0 / 7.0 * m.law.rolling_friction * g}};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc), positional, sets;
    for (std::size_t k = 0; k < args.size(); ++k) {
      if (args[k] == "--set" && k + 1 < args.size()) {
        sets.push_back(args[++k]);
      } else {
        positional.push_back(args[k]);
      }
    }
    const engine::RunConfig c = config_of(sets);
    if (positional.size() == 2 && positional[0] == "pull-off") {
      std::cout << pull_off(std::stod(positional[1]), c).dump() << "\n";
    } else if (positional.size() == 5 && positional[0] == "rolling") {
      std::cout << rolling(std::stod(positional[1]), std::stod(positional[2]), std::stol(positional[3]),
                           std::stol(positional[4]), c)
                       .dump()
                << "\n";
    } else {
      std::cerr << "usage: bench_contact_probe pull-off R | rolling R V0 STEPS1 STEPS2 [--set key=value ...]\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_contact_probe: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
