// The laws of docs/model.md §7 items 1-5, each with the tolerance the spec states.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "engine/collision.hpp"
#include "engine/damping.hpp"
#include "engine/material.hpp"
#include "engine/rng.hpp"
#include "engine/simulation.hpp"

using namespace clogmap::engine;

namespace {

RunConfig material(double restitution, double phi = 0.0, double friction = 0.5) {
  RunConfig c;
  c.material.restitution = restitution;
  c.material.cohesion_N_per_m = phi;
  c.material.friction = friction;
  return c;
}

}  // namespace

TEST_CASE("§7.1 Hertz collision without damping: contact time and max overlap within 1%, e = 1 within 1e-4") {
  const RunConfig c = material(1.0);
  for (const double v : {1e-3, 0.1, 1.0}) {
    for (const bool wall : {false, true}) {
      CAPTURE(v);
      CAPTURE(wall);
      const CollisionResult r = simulate_collision(c, {5e-5, 1.5e-4, wall, v});
      CHECK(r.contact_time_s == doctest::Approx(r.hertz_contact_time_s).epsilon(0.01));
      CHECK(r.max_overlap_m == doctest::Approx(r.hertz_max_overlap_m).epsilon(0.01));
      CHECK(r.restitution == doctest::Approx(1.0).epsilon(1e-4));
    }
  }
}

TEST_CASE("alpha(e) from the two-body ODE matches docs/model.md §2's reference values") {
  const double e[] = {0.1, 0.3, 0.5, 0.7, 0.9};
  const double alpha[] = {1.3219, 0.8002, 0.4818, 0.2522, 0.0749};
  for (int k = 0; k < 5; ++k) {
    CAPTURE(e[k]);
    CHECK(tsuji_alpha(e[k]) == doctest::Approx(alpha[k]).epsilon(2e-4));
  }
}

TEST_CASE("§7.2 restitution damping: e(v) within 0.005 of the target, equal and 1:100 pairs, disk and wall") {
  for (const double target : {0.1, 0.5, 0.9}) {
    const RunConfig c = material(target);
    for (const double v : {1e-3, 1e-2, 0.1, 1.0}) {
      const CollisionSpec cases[] = {{5e-5, 5e-5, false, v}, {2.5e-4, 2.5e-6, false, v}, {5e-5, 0, true, v},
                                     {2.5e-6, 0, true, v}};
      for (const CollisionSpec& spec : cases) {
        CAPTURE(target);
        CAPTURE(v);
        CAPTURE(spec.radius1_m);
        CAPTURE(spec.radius2_m);
        CAPTURE(spec.wall);
        const CollisionResult r = simulate_collision(c, spec);
        CHECK_FALSE(r.stuck);
        CHECK(std::fabs(r.restitution - target) < 0.005);
      }
    }
  }
}

TEST_CASE("lammps_hertz_history: gamma_n derived at a reference pair reproduces LAMMPS' measured value") {
  // docs/model.md §2: in LAMMPS, two R = 0.05 mm disks with gamma_n = 3.081e11 give e = 0.5 at 0.1 m/s.
  RunConfig c = material(0.5);
  c.damping.mode = DampingMode::lammps_hertz_history;
  c.damping.gamma_n_from = GammaSource::restitution;
  c.damping.reference_radius_m = 5e-5;
  c.damping.reference_speed_m_per_s = 0.1;
  CHECK(derive_material(c).gamma_n_per_m_s == doctest::Approx(3.081e11).epsilon(0.01));
  // ... and the speed dependence LAMMPS shows: e = 0.643 / 0.500 / 0.334 at 0.01 / 0.1 / 1 m/s.
  c.damping.gamma_n_from = GammaSource::value;
  c.damping.gamma_n_per_m_s = 3.081e11;
  const double speeds[] = {0.01, 0.1, 1.0}, expected[] = {0.643, 0.500, 0.334};
  for (int k = 0; k < 3; ++k) {
    CAPTURE(speeds[k]);
    CHECK(simulate_collision(c, {5e-5, 5e-5, false, speeds[k]}).restitution == doctest::Approx(expected[k]).epsilon(0.01));
  }
  SUBCASE("the paper's printed formula gives gamma_n ~ 1e8 and nearly elastic collisions") {
    c.damping.gamma_n_from = GammaSource::paper_formula;
    const double gamma = derive_material(c).gamma_n_per_m_s;
    CHECK(gamma > 1e8);
    CHECK(gamma < 1e9);
    CHECK(simulate_collision(c, {5e-5, 5e-5, false, 0.1}).restitution > 0.99);
  }
}

namespace {

// A disk on a flat wall (y = 0) under gravity, started at `overlap` at rest.
Simulation disk_on_floor(const RunConfig& c, double r, double overlap, double g, double dt) {
  SimulationSetup s = few_disks_setup(c, r, 1);
  s.dt_s = dt;
  s.gravity_m_per_s2 = g;
  s.walls = {{-1.0, 0.0, 1.0, 0.0, true, true}};
  Simulation sim(s);
  sim.add_particle(0.0, r - overlap, r);
  return sim;
}

double hertz_dt(const RunConfig& c, double r) {
  RunConfig probe = c;
  probe.particles.diameter.distribution = SizeDistribution::monodisperse;
  probe.particles.diameter.median_m = 2 * r;
  return auto_time_step(probe);
}

}  // namespace

TEST_CASE("§7.3 cohesion: a disk resting on a wall settles at ((m g + F_c)/(K_n sqrt R))^(2/3) within 1%") {
  const double r = 1e-4, phi = 0.01, g = 9.8;
  const RunConfig c = material(0.5, phi);
  const DerivedMaterial m = derive_material(c);
  const double mass = sphere_mass(r, m.density_kg_m3);
  const double f_c = 2 * std::numbers::pi * phi * r;
  const double expected = std::pow((mass * g + f_c) / (m.law.normal_stiffness_Pa * std::sqrt(r)), 2.0 / 3.0);
  Simulation sim = disk_on_floor(c, r, 0.0, g, hertz_dt(c, r));
  for (int s = 0; s < 20000; ++s) sim.step();
  const double overlap = r - sim.particles().y[0];
  CHECK(overlap == doctest::Approx(expected).epsilon(0.01));
  CHECK(std::fabs(sim.particles().vy[0]) < 1e-6);
}

TEST_CASE("§7.3 cohesion: quasi-static pull-off force 2 pi phi R within 1% (a disk hanging from a ceiling)") {
  // Hanging under gravity the disk holds on iff its weight is below the pull-off force.
  const double r = 1e-4, g = 9.8;
  RunConfig c = material(0.5);
  const double mass = sphere_mass(r, c.particles.density_kg_m3);
  const double phi_at_pull_off = mass * g / (2 * std::numbers::pi * r);
  for (const double factor : {1.01, 0.99}) {
    CAPTURE(factor);
    c.material.cohesion_N_per_m = factor * phi_at_pull_off;
    const DerivedMaterial m = derive_material(c);
    const double f_c = 2 * std::numbers::pi * c.material.cohesion_N_per_m * r;
    // Start at the equilibrium overlap when one exists (F_c > m g), else at a small overlap.
    const double net = std::max(f_c - mass * g, 1e-3 * mass * g);
    const double overlap = std::pow(net / (m.law.normal_stiffness_Pa * std::sqrt(r)), 2.0 / 3.0);
    SimulationSetup s = few_disks_setup(c, r, 1);
    s.dt_s = hertz_dt(c, r);
    s.gravity_m_per_s2 = g;
    s.walls = {{1.0, 0.0, -1.0, 0.0, true, true}};
    Simulation sim(s);
    sim.add_particle(0.0, -(r - overlap), r);
    for (int k = 0; k < 20000; ++k) sim.step();
    const bool attached = sim.particles().y[0] > -r;
    CHECK(attached == (factor > 1));
  }
}

TEST_CASE("§7.3 cohesion: slow impacts stick, fast ones bounce") {
  const RunConfig c = material(0.5, 0.01);
  CHECK(simulate_collision(c, {5e-5, 5e-5, false, 1e-3}).stuck);
  CHECK_FALSE(simulate_collision(c, {5e-5, 5e-5, false, 1.0}).stuck);
  const double capture = capture_speed(c, {5e-5, 5e-5, false, 1.0});
  CHECK(capture > 1e-3);
  CHECK(capture < 1.0);
  CHECK(simulate_collision(c, {5e-5, 5e-5, false, 0.9 * capture}).stuck);
  CHECK_FALSE(simulate_collision(c, {5e-5, 5e-5, false, 1.1 * capture}).stuck);
}

namespace {

struct InclineMotion {
  double acceleration;  // along the slope, downhill positive
  double slip_speed;    // |v - omega R| at the end
  double speed;         // along the slope at the end
};

InclineMotion roll_down(double theta_deg, double mu) {
  const double theta = theta_deg * std::numbers::pi / 180.0, r = 1e-4, g = 9.8;
  RunConfig c = material(0.5, 0.0, mu);
  const DerivedMaterial m = derive_material(c);
  const double mass = sphere_mass(r, m.density_kg_m3);
  // Slope descending towards +x; start at the static normal overlap.
  const double ux = std::cos(theta), uy = -std::sin(theta), nx = std::sin(theta), ny = std::cos(theta);
  const double overlap = std::pow(mass * g * std::cos(theta) / (m.law.normal_stiffness_Pa * std::sqrt(r)), 2.0 / 3.0);
  SimulationSetup s = few_disks_setup(c, r, 1);
  s.dt_s = hertz_dt(c, r);
  s.gravity_m_per_s2 = g;
  s.walls = {{-0.1 * ux, -0.1 * uy, 0.1 * ux, 0.1 * uy, true, true}};
  Simulation sim(s);
  sim.add_particle(nx * (r - overlap), ny * (r - overlap), r);
  const Particles& p = sim.particles();
  auto along = [&] { return p.vx[0] * ux + p.vy[0] * uy; };
  for (int k = 0; k < 5000; ++k) sim.step();  // let the normal contact settle
  const double v1 = along(), t1 = sim.time();
  for (int k = 0; k < 50000; ++k) sim.step();
  const double v2 = along(), t2 = sim.time();
  // Contact point velocity along the slope: v + omega x (-r n); rolling: v = -omega r.
  return {(v2 - v1) / (t2 - t1), std::fabs(v2 + p.omega[0] * r), v2};
}

}  // namespace

TEST_CASE("§7.4 incline: rolls without slipping at (5/7) g sin(theta) within 1% when tan(theta) < 3.5 mu") {
  const double g = 9.8;
  for (const double theta : {10.0, 25.0}) {
    CAPTURE(theta);
    const double mu = 0.5;  // tan 25 deg = 0.47 < 1.75
    const InclineMotion m = roll_down(theta, mu);
    CHECK(m.acceleration == doctest::Approx(5.0 / 7.0 * g * std::sin(theta * std::numbers::pi / 180)).epsilon(0.01));
    CHECK(m.slip_speed < 1e-3 * m.speed);
  }
}

TEST_CASE("§7.4 incline: slides at g (sin - mu cos) when tan(theta) > 3.5 mu") {
  const double g = 9.8, theta = 30.0, mu = 0.1;  // tan 30 deg = 0.577 > 0.35
  const InclineMotion m = roll_down(theta, mu);
  const double t = theta * std::numbers::pi / 180;
  CHECK(m.acceleration == doctest::Approx(g * (std::sin(t) - mu * std::cos(t))).epsilon(0.01));
  CHECK(m.slip_speed > 0.1 * m.speed);
}

TEST_CASE("§7.5 energy: e = 1, mu = 0, phi = 0 in a closed box drifts < 1e-4 over 1e5 steps") {
  RunConfig c = material(1.0, 0.0, 0.0);
  c.particles.diameter.min_m = 1e-4;
  c.particles.diameter.max_m = 3e-4;
  const DerivedMaterial m = derive_material(c);
  const double side = 3e-3;
  const std::vector<Segment> box = {{0, 0, side, 0, true, true},
                                    {side, 0, side, side, true, true},
                                    {side, side, 0, side, true, true},
                                    {0, side, 0, 0, true, true}};
  SimulationSetup s = default_simulation_setup(c);
  s.material = m;
  s.dt_s = auto_time_step(c);
  s.gravity_m_per_s2 = 0.0;
  s.walls = box;
  s.skin_m = 2e-5;
  s.cell_size_m = 3e-4;
  s.capacity = 64;
  Simulation sim(s);
  Rng rng(7);
  for (int row = 0; row < 8; ++row)
    for (int col = 0; col < 8; ++col)
      sim.add_particle((col + 0.5) * side / 8, (row + 0.5) * side / 8, rng.uniform(0.5e-4, 1.5e-4),
                       rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));  // hopper-flow speeds
  const double k_n = m.law.normal_stiffness_Pa;
  auto energy = [&] {
    const Particles& p = sim.particles();
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double overlap = p.radius[i] + p.radius[j] - std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]);
        const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        if (overlap > 0) e += 0.4 * k_n * std::sqrt(r_eff) * std::pow(overlap, 2.5);  // integral of K_n sqrt(R) d^{3/2}
      }
      for (const Segment& w : box) {
        const WallProximity prox = wall_proximity(w, p.x[i], p.y[i]);
        const double overlap = p.radius[i] - prox.distance_m;
        if (prox.valid && overlap > 0) e += 0.4 * k_n * std::sqrt(p.radius[i]) * std::pow(overlap, 2.5);
      }
    }
    return e;
  };
  const double e0 = energy();
  double worst = 0;
  for (int block = 0; block < 100; ++block) {
    for (int k = 0; k < 1000; ++k) sim.step();
    worst = std::max(worst, std::fabs(energy() - e0) / e0);
  }
  CHECK(sim.steps() == 100000);
  CHECK(worst < 1e-4);
}

TEST_CASE("rolling sds: a disk rolling on a floor decelerates at (5/7) mu_roll g within 2%, and rolls on without it") {
  // Once the rolling spring reaches its cap the resistance is the torque R mu_roll m g, so
  // rolling without slipping loses speed at mu_roll g / (1 + 2/5) (I = 2/5 m R^2).
  const double r = 1e-4, g = 9.8, mu_roll = 0.1, v0 = 0.01;
  for (const bool rolling : {true, false}) {
    CAPTURE(rolling);
    RunConfig c = material(0.5);
    if (rolling) {
      c.material.rolling_resistance = RollingModel::sds;
      c.material.rolling_stiffness_N_per_m = 1.0;
      c.material.rolling_damping_N_s_per_m = 0.0;
      c.material.rolling_friction = mu_roll;
    }
    const DerivedMaterial m = derive_material(c);
    const double mass = sphere_mass(r, m.density_kg_m3);
    const double overlap = std::pow(mass * g / (m.law.normal_stiffness_Pa * std::sqrt(r)), 2.0 / 3.0);
    Simulation sim = disk_on_floor(c, r, overlap, g, hertz_dt(c, r));
    Particles& p = sim.particles_mutable();
    p.vx[0] = v0;
    p.omega[0] = -v0 / r;  // rolling: the contact point at rest
    for (int k = 0; k < 5000; ++k) sim.step();
    const double v1 = p.vx[0], t1 = sim.time();
    for (int k = 0; k < 40000; ++k) sim.step();
    const double v2 = p.vx[0], t2 = sim.time();
    const double deceleration = (v1 - v2) / (t2 - t1);
    if (rolling) {
      CHECK(deceleration == doctest::Approx(5.0 / 7.0 * mu_roll * g).epsilon(0.02));
      CHECK(std::fabs(v2 + p.omega[0] * r) < 1e-3 * v2);  // still rolling, not sliding
    } else {
      CHECK(std::fabs(deceleration) < 1e-3 * 5.0 / 7.0 * mu_roll * g);
    }
  }
}

TEST_CASE("rolling sds with cohesion: on a cohesive floor the cap grows to mu_roll (m g + 2 F_c), within 2%") {
  // DMT at rest: the Hertz force carries the weight and the pull-off, K_n a delta = m g + F_c,
  // and the critical force of the caps is that plus F_c again (LAMMPS' |Fne + 2 F_c|).
  const double r = 1e-4, g = 9.8, mu_roll = 0.1, v0 = 0.01;
  RunConfig c = material(0.5);
  const double mass = sphere_mass(r, c.particles.density_kg_m3);
  const double f_c = 5 * mass * g;  // cohesion dominates the cap: a wrong cap base shows
  c.material.cohesion_N_per_m = f_c / (2 * std::numbers::pi * r);
  c.material.rolling_resistance = RollingModel::sds;
  c.material.rolling_stiffness_N_per_m = 1.0;
  c.material.rolling_damping_N_s_per_m = 0.0;
  c.material.rolling_friction = mu_roll;
  const DerivedMaterial m = derive_material(c);
  const double expected = 5.0 / 7.0 * mu_roll * (mass * g + 2 * f_c) / mass;
  const double overlap = std::pow((mass * g + f_c) / (m.law.normal_stiffness_Pa * std::sqrt(r)), 2.0 / 3.0);
  Simulation sim = disk_on_floor(c, r, overlap, g, hertz_dt(c, r));
  Particles& p = sim.particles_mutable();
  p.vx[0] = v0;
  p.omega[0] = -v0 / r;
  // Measured between a tenth and seven tenths of the time it takes to stop.
  const double t_stop = v0 / expected;
  while (sim.time() < 0.1 * t_stop) sim.step();
  const double v1 = p.vx[0], t1 = sim.time();
  while (sim.time() < 0.7 * t_stop) sim.step();
  const double v2 = p.vx[0], t2 = sim.time();
  CHECK((v1 - v2) / (t2 - t1) == doctest::Approx(expected).epsilon(0.02));
  CHECK(std::fabs(v2 + p.omega[0] * r) < 1e-3 * v2);  // still rolling, not sliding
}

TEST_CASE("rolling sds between disks: counter-spinning disks held by cohesion lose spin at R_eff mu_roll 2 F_c / I (2%), angular momentum kept") {
  // Two equal disks side by side spinning at +omega and -omega roll on each other without
  // slipping; at zero load (g = 0) the Hertz force balances F_c, so the critical force is 2 F_c
  // and each disk's torque is R_eff mu_roll 2 F_c against I = 2/5 m R^2.
  const double r = 1e-4, phi = 2e-3, mu_roll = 0.1, r_eff = 0.5 * r, omega0 = 100.0;
  RunConfig c = material(0.5, phi);
  c.material.rolling_resistance = RollingModel::sds;
  c.material.rolling_stiffness_N_per_m = 1.0;
  c.material.rolling_damping_N_s_per_m = 0.0;
  c.material.rolling_friction = mu_roll;
  const DerivedMaterial m = derive_material(c);
  const double mass = sphere_mass(r, m.density_kg_m3), f_c = 2 * std::numbers::pi * phi * r_eff;
  const double expected = r_eff * mu_roll * 2 * f_c / (0.4 * mass * r * r);
  const double overlap = std::pow(f_c / (m.law.normal_stiffness_Pa * std::sqrt(r_eff)), 2.0 / 3.0);
  SimulationSetup s = few_disks_setup(c, r, 2);
  s.dt_s = hertz_dt(c, r);
  Simulation sim(s);
  sim.add_particle(0.0, 0.0, r);
  sim.add_particle(2 * r - overlap, 0.0, r);
  Particles& p = sim.particles_mutable();
  p.omega[0] = omega0;
  p.omega[1] = -omega0;
  const double t_stop = omega0 / expected;
  while (sim.time() < 0.1 * t_stop) sim.step();
  const double w1 = p.omega[0], t1 = sim.time();
  while (sim.time() < 0.7 * t_stop) sim.step();
  const double w2 = p.omega[0], t2 = sim.time();
  REQUIRE(sim.steps() > 200);  // resolved in time
  CHECK((w1 - w2) / (t2 - t1) == doctest::Approx(expected).epsilon(0.02));
  CHECK(std::fabs(p.omega[0] + p.omega[1]) < 1e-9 * omega0);             // equal and opposite torques
  CHECK(std::fabs(p.x[1] - p.x[0] - (2 * r - overlap)) < 0.05 * overlap);  // still held together
}

TEST_CASE("JKR: two disks pulled apart hold to the pull-off distance, pulling at most 3 pi gamma R_eff (1%); they close only at touching") {
  const double r = 1e-4, phi = 0.05, r_eff = 0.5 * r;
  RunConfig c = material(0.5, phi);
  c.material.cohesion_model = CohesionModel::jkr;
  const DerivedMaterial m = derive_material(c);
  const double f_c = 1.5 * std::numbers::pi * phi * r_eff;
  const double e = 0.75 * m.law.normal_stiffness_Pa, gamma = 0.5 * phi;
  const double pull_off_distance =
      std::cbrt(3.0 * std::numbers::pi * std::numbers::pi * gamma * gamma * r_eff / (16.0 * e * e));
  const double a0 = std::cbrt(9.0 * std::numbers::pi * gamma * r_eff * r_eff / e);
  SimulationSetup s = few_disks_setup(c, r, 2);
  s.dt_s = 1e-8;
  Simulation sim(s);
  // Disk 0 at the origin, disk 1 at +x from the zero-load overlap a0^2/(3 R_eff) on, moved
  // quasi-statically (no velocity, so no damping) in steps of 1e-4 of the pull-off distance.
  const double start = 2 * r - a0 * a0 / (3.0 * r_eff), step = 1e-4 * pull_off_distance;
  sim.add_particle(0.0, 0.0, r);
  sim.add_particle(start, 0.0, r);
  Particles& p = sim.particles_mutable();
  double strongest = 0, broke_at = 0;
  for (double d = start; d < 2 * r + 2 * pull_off_distance; d += step) {
    p.x[1] = d;
    sim.compute_forces();
    const double pull = p.fx[0];  // on disk 0 towards disk 1: attraction
    if (pull == 0.0 && d > 2 * r) {
      broke_at = d - 2 * r;
      break;
    }
    strongest = std::max(strongest, pull);
  }
  CHECK(strongest == doctest::Approx(f_c).epsilon(0.01));
  CHECK(broke_at == doctest::Approx(pull_off_distance).epsilon(0.01));
  // Brought back from beyond the reach, the pair feels nothing until it touches.
  bool early = false;
  for (double d = 2 * r + 0.9 * pull_off_distance; d > 2 * r - 0.1 * pull_off_distance; d -= step) {
    p.x[1] = d;
    sim.compute_forces();
    if (d > 2 * r) early = early || p.fx[0] != 0.0;
    else CHECK(p.fx[0] != 0.0);
  }
  CHECK_FALSE(early);
}
