// Contact law unit tests (docs/model.md §2): forces at a given overlap, pull-off, Coulomb cap
// and spring rescale, action = reaction, wall = infinite partner.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "engine/contact.hpp"
#include "engine/material.hpp"
#include "engine/simulation.hpp"

using namespace clogmap::engine;

namespace {

RunConfig base_config() {
  RunConfig c;
  c.material.cohesion_N_per_m = 0.0;
  return c;
}

// The constants of a pair of disks r1, r2 as docs/model.md §2 defines them.
PairConstants pair_for(const DerivedMaterial& m, double r1, double r2) {
  const double rho = m.density_kg_m3;
  const double m1 = sphere_mass(r1, rho), m2 = sphere_mass(r2, rho);
  const double r_eff = r1 * r2 / (r1 + r2), m_eff = m1 * m2 / (m1 + m2);
  if (m.law.damping == DampingMode::restitution)
    return {r_eff, m.tsuji_alpha * std::sqrt(m_eff * m.law.normal_stiffness_Pa), 0};
  return {r_eff, 0, m_eff * m.gamma_n_per_m_s};
}

// The run's law with work of adhesion phi.
ContactLaw law_with(const DerivedMaterial& m, double phi) {
  ContactLaw law = m.law;
  law.work_of_adhesion_N_per_m = phi;
  return law;
}

ContactForce force(const ContactLaw& law, const PairConstants& pc, double overlap, double vn, double vt, double& spring,
                   double dt) {
  ContactState state{spring};
  const ContactForce f = contact_force(law, pc, head_on(overlap, vn, vt), state, dt);
  spring = state.tangential_spring_m;
  return f;
}

}  // namespace

TEST_CASE("moduli follow the LAMMPS gran/hertz/history relations (docs/model.md §2)") {
  const DerivedMaterial m = derive_material(base_config());
  CHECK(m.shear_modulus_Pa == doctest::Approx(23.333e6).epsilon(1e-4));
  CHECK(m.law.normal_stiffness_Pa == doctest::Approx(43.556e6).epsilon(1e-4));
  CHECK(m.law.tangential_stiffness_Pa == doctest::Approx(54.444e6).epsilon(1e-4));
  RunConfig paper = base_config();
  paper.material.tangential_stiffness = TangentialStiffness::paper;
  CHECK(derive_material(paper).law.tangential_stiffness_Pa == doctest::Approx(65.33e6).epsilon(1e-3));
}

TEST_CASE("normal force at rest is K_n sqrt(R_eff delta) delta minus the DMT pull 2 pi phi R_eff") {
  const DerivedMaterial m = derive_material(base_config());
  const double r = 1e-4, overlap = 1e-7, phi = 0.05;
  const PairConstants pc = pair_for(m, r, r);
  double history = 0;
  const ContactForce f = force(law_with(m, phi), pc, overlap, 0.0, 0.0, history, 1e-7);
  const double r_eff = 0.5 * r;
  const double expected = m.law.normal_stiffness_Pa * std::sqrt(r_eff * overlap) * overlap -
                          2.0 * std::numbers::pi * phi * r_eff;
  CHECK(f.normal_N == doctest::Approx(expected).epsilon(1e-12));
  CHECK(f.tangential_N == 0.0);
}

TEST_CASE("pull-off: at vanishing overlap the force tends to -2 pi phi R_eff") {
  const DerivedMaterial m = derive_material(base_config());
  const double phi = 0.01;
  const PairConstants pc = pair_for(m, 1e-4, 3e-4);
  double history = 0;
  const ContactForce f = force(law_with(m, phi), pc, 1e-15, 0.0, 0.0, history, 1e-7);
  CHECK(f.normal_N == doctest::Approx(-2.0 * std::numbers::pi * phi * pc.effective_radius_m).epsilon(1e-6));
}

TEST_CASE("damping opposes approach and its restitution-mode coefficient is alpha sqrt(m_eff K_n a)") {
  const DerivedMaterial m = derive_material(base_config());
  const PairConstants pc = pair_for(m, 1e-4, 1e-4);
  const double overlap = 1e-7, v = -0.1;
  double h = 0;
  const ContactForce approaching = force(m.law, pc, overlap, v, 0.0, h, 1e-7);
  const ContactForce resting = force(m.law, pc, overlap, 0.0, 0.0, h, 1e-7);
  const double a = std::sqrt(pc.effective_radius_m * overlap);
  const double m_eff = 0.5 * sphere_mass(1e-4, m.density_kg_m3);
  const double eta = m.tsuji_alpha * std::sqrt(m_eff * m.law.normal_stiffness_Pa * a);
  CHECK(approaching.normal_N - resting.normal_N == doctest::Approx(-eta * v).epsilon(1e-10));
}

TEST_CASE("Coulomb cap mu (K_n a delta + F_c) and the LAMMPS spring rescale") {
  const DerivedMaterial m = derive_material(base_config());
  const double phi = 0.02, overlap = 2e-8, vt = 0.05, dt = 1e-7;
  const PairConstants pc = pair_for(m, 1e-4, 2e-4);
  const ContactLaw law = law_with(m, phi);
  const double f_c = 2.0 * std::numbers::pi * phi * pc.effective_radius_m;
  const double a = std::sqrt(pc.effective_radius_m * overlap);
  double history = 1e-5;  // far beyond the elastic limit
  const ContactForce f = force(law, pc, overlap, 0.0, vt, history, dt);
  const double elastic = m.law.normal_stiffness_Pa * a * overlap;
  const double cap = m.law.friction * (elastic + f_c);
  CHECK(f.tangential_N == doctest::Approx(-cap).epsilon(1e-12));
  // After the rescale the spring + dashpot reproduce exactly the capped force.
  const double eta_t = 0.5 * pc.tsuji_damping * std::sqrt(a);
  CHECK(-(m.law.tangential_stiffness_Pa * a * history + eta_t * vt) == doctest::Approx(f.tangential_N).epsilon(1e-12));

  SUBCASE("the paper-literal cap mu |F_n| vanishes at a resting cohesive contact") {
    ContactLaw literal = law;
    literal.cap = FrictionCap::total_normal;
    const double k_n_root = m.law.normal_stiffness_Pa * std::sqrt(pc.effective_radius_m);
    const double rest_overlap = std::pow(f_c / k_n_root, 2.0 / 3.0);  // F_n = 0
    double s = 1e-6;
    const ContactForce g = force(literal, pc, rest_overlap, 0.0, 0.0, s, dt);
    CHECK(std::fabs(g.normal_N) < 1e-9 * f_c);
    CHECK(std::fabs(g.tangential_N) < 1e-9 * f_c);
  }
}

TEST_CASE("the friction cap of an approaching cohesive contact, both modes, against hand-computed forces") {
  // A contact closing at 0.2 m/s: the dashpot part of F_n is large, so a cap that drops it
  // (or adds it) is off by far more than the tolerance.
  const DerivedMaterial m = derive_material(base_config());
  const double phi = 0.01, overlap = 5e-8, vn = -0.2, vt = 0.3, dt = 1e-7;
  const PairConstants pc = pair_for(m, 1e-4, 1.5e-4);
  const double a = std::sqrt(pc.effective_radius_m * overlap);
  const double eta_n = pc.tsuji_damping * std::sqrt(a);
  const double elastic = m.law.normal_stiffness_Pa * a * overlap;
  const double f_c = 2.0 * std::numbers::pi * phi * pc.effective_radius_m;
  const double f_n = elastic - eta_n * vn - f_c;
  REQUIRE(std::fabs(eta_n * vn) > 0.5 * elastic);  // the dashpot matters here

  SUBCASE("elastic_plus_cohesive: mu (K_n a delta + F_c), the dashpot left out") {
    double s = 1e-5;  // far beyond the cap
    const ContactForce f = force(law_with(m, phi), pc, overlap, vn, vt, s, dt);
    CHECK(f.normal_N == doctest::Approx(f_n).epsilon(1e-12));
    CHECK(f.tangential_N == doctest::Approx(-m.law.friction * (elastic + f_c)).epsilon(1e-12));
  }
  SUBCASE("total_normal: mu |F_n| with F_n = K_n a delta - eta_n v_n - F_c, dashpot included") {
    ContactLaw literal = law_with(m, phi);
    literal.cap = FrictionCap::total_normal;
    double s = 1e-5;
    const ContactForce f = force(literal, pc, overlap, vn, vt, s, dt);
    CHECK(f.normal_N == doctest::Approx(f_n).epsilon(1e-12));
    CHECK(f.tangential_N == doctest::Approx(-m.law.friction * std::fabs(f_n)).epsilon(1e-12));
    // The spring rescaled so that spring + dashpot give the capped force.
    const double eta_t = 0.5 * eta_n;
    CHECK(-(m.law.tangential_stiffness_Pa * a * s + eta_t * vt) == doctest::Approx(f.tangential_N).epsilon(1e-12));
  }
}

TEST_CASE("below the cap the tangential spring accumulates v_t dt") {
  const DerivedMaterial m = derive_material(base_config());
  const PairConstants pc = pair_for(m, 1e-4, 1e-4);
  double history = 0;
  const double vt = 1e-3, dt = 1e-7, overlap = 1e-7;
  force(m.law, pc, overlap, 0.0, vt, history, dt);
  CHECK(history == doctest::Approx(vt * dt));
  force(m.law, pc, overlap, 0.0, vt, history, dt);
  CHECK(history == doctest::Approx(2 * vt * dt));
}

namespace {

SimulationSetup bare_setup(const RunConfig& c) {
  SimulationSetup s = default_simulation_setup(c);
  s.dt_s = 1e-8;
  s.gravity_m_per_s2 = 0.0;
  s.skin_m = 1e-5;
  s.cell_size_m = 1e-3;
  s.capacity = 4;
  return s;
}

}  // namespace

TEST_CASE("pair constants formed at the list's rebuild are bit for bit those of the definitions") {
  // The rebuild forms R_eff and the damping constant of every listed pair from its two disks;
  // they must be exactly docs/model.md §2's definitions, in both modes; F_c is the law's.
  for (const DampingMode mode : {DampingMode::restitution, DampingMode::lammps_hertz_history}) {
    RunConfig c = base_config();
    c.material.cohesion_N_per_m = 0.037;
    c.damping.mode = mode;
    const DerivedMaterial m = derive_material(c);
    for (const auto& [r1, r2] : {std::pair{1e-4, 1e-4}, std::pair{5.3e-5, 1.49e-4}, std::pair{1e-3, 1e-5}}) {
      const PairConstants expected = pair_for(m, r1, r2);
      const double m1 = sphere_mass(r1, m.density_kg_m3), m2 = sphere_mass(r2, m.density_kg_m3);
      const PairConstants got = pair_constants(m, r1, r2, m1, m2);
      CHECK(got.effective_radius_m == expected.effective_radius_m);
      CHECK(pull_off_force(m.law, got.effective_radius_m) ==
            2.0 * std::numbers::pi * c.material.cohesion_N_per_m * expected.effective_radius_m);
      CHECK(expected.tsuji_damping + expected.hertz_damping > 0);
      CHECK(got.tsuji_damping == expected.tsuji_damping);
      CHECK(got.hertz_damping == expected.hertz_damping);
    }
  }
}

TEST_CASE("pair forces obey action = reaction and conserve angular momentum about the origin") {
  RunConfig c = base_config();
  c.material.cohesion_N_per_m = 0.03;
  Simulation sim(bare_setup(c));
  sim.add_particle(0.0, 0.0, 1e-4, 0.01, -0.02, 30.0);
  sim.add_particle(0.9e-4 + 1.9e-4, 0.4e-4, 2e-4, -0.03, 0.01, -10.0);
  sim.compute_forces();
  sim.step();  // builds tangential history
  const Particles& p = sim.particles();
  CHECK(std::fabs(p.fx[0]) > 0);
  CHECK(p.fx[0] == doctest::Approx(-p.fx[1]).epsilon(1e-12));
  CHECK(p.fy[0] == doctest::Approx(-p.fy[1]).epsilon(1e-12));
  // Torques about the origin: r x F plus spins sum to zero (the contact point's lever arms).
  const double l_total = p.x[0] * p.fy[0] - p.y[0] * p.fx[0] + p.x[1] * p.fy[1] - p.y[1] * p.fx[1] + p.torque[0] +
                         p.torque[1];
  const double scale = std::fabs(p.torque[0]) + std::fabs(p.x[1] * p.fy[1]);
  CHECK(std::fabs(l_total) < 1e-10 * scale);
}

TEST_CASE("a pair's tangential spring is the same whichever disk is i: re-sorting the list leaves the motion unchanged") {
  // Two cohesive disks spinning about each other (the contact slides, so the spring loads),
  // once alone and once with 400 far-away disks, one of which leaves every 100 steps: that
  // rebuilds the list 400 times and re-sorts it by cell every 20th time, which swaps which of
  // the two is i whenever their cells change order. Swapping i and j reverses n, t and
  // v_i - v_j, so the scalar spring must carry over unchanged; the pair's motion (one pair:
  // the same arithmetic whatever the indices) must then be identical in both runs.
  RunConfig c = base_config();
  c.material.cohesion_N_per_m = 0.3;  // holds the spinning pair together
  SimulationSetup setup = bare_setup(c);
  setup.cell_size_m = 1.5e-4;  // smaller than the pair: the two change cells as it turns
  Simulation alone(setup), crowded(setup);
  for (Simulation* sim : {&alone, &crowded}) {
    sim->add_particle(-0.999e-4, 0.0, 1e-4, 0.0, 0.5);
    sim->add_particle(0.999e-4, 0.0, 1e-4, 0.0, -0.5);
  }
  for (int k = 0; k < 400; ++k) crowded.add_particle(1e-3 * k, 0.01, 1e-4);
  bool swapped = false;
  for (int s = 0; s < 40000; ++s) {
    if (s % 100 == 99) crowded.remove_particle(crowded.particles().size() - 1);
    alone.step();
    crowded.step();
    const Particles& q = crowded.particles();
    swapped = swapped || q.id[0] != 0;
  }
  CHECK(swapped);  // the test exercised what it is about
  CHECK(crowded.rebuilds() > 400);
  const Particles& a = alone.particles();
  const Particles& b = crowded.particles();
  // The pair has turned by more than a right angle.
  const std::size_t a0 = a.id[0] == 0 ? 0 : 1, b0 = b.id[0] == 0 ? 0 : 1;
  CHECK(std::fabs(a.x[a0] - a.x[1 - a0]) < 1.5e-4);
  for (const auto& [ia, ib] : {std::pair{a0, b0}, std::pair{1 - a0, 1 - b0}}) {
    CHECK(a.x[ia] == b.x[ib]);
    CHECK(a.y[ia] == b.y[ib]);
    CHECK(a.vx[ia] == b.vx[ib]);
    CHECK(a.omega[ia] == b.omega[ib]);
  }
}

TEST_CASE("stepping in chunks is bit-identical to stepping one step at a time") {
  // step(k) does each step's closing half-kick in the same pass as the next step's opening
  // one, disk range by disk range as the forces complete; the arithmetic must be exactly that
  // of k single steps, across list rebuilds, removals (which re-index the disks) and wall
  // contacts.
  RunConfig c = base_config();
  c.material.cohesion_N_per_m = 0.05;
  SimulationSetup setup = bare_setup(c);
  setup.gravity_m_per_s2 = 2e4;
  setup.walls = {{-2e-3, 0.0, 2e-3, 0.0}};
  Simulation single(setup), chunked(setup), swept(setup);
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
  };
  for (int k = 0; k < 80; ++k) {
    const double x = -8e-4 + 2.1e-4 * (k % 8), y = 1.1e-4 + 2.1e-4 * (k / 8);
    const double r = 1e-4 * (0.9 + 0.2 * (uniform() + 0.5)), vx = uniform(), vy = uniform(), w = 1e3 * uniform();
    for (Simulation* sim : {&single, &chunked, &swept}) sim->add_particle(x, y, r, vx, vy, w);
  }
  for (int round = 0; round < 20; ++round) {
    for (int s = 0; s < 700; ++s) single.step();
    for (int s = 0; s < 100; ++s) chunked.step(7);
    for (int s = 0; s < 14; ++s) swept.step(50);
    for (Simulation* sim : {&single, &chunked, &swept}) sim->remove_particle(static_cast<std::size_t>(round * 3));
  }
  CHECK(single.wall_contact_count() > 0);
  // Lifted from rest by a huge upward gravity: rebuilds every few steps, inside the chunks.
  for (Simulation* sim : {&single, &chunked, &swept}) sim->set_gravity(-1e8);
  for (int s = 0; s < 200; ++s) single.step();
  for (int s = 0; s < 40; ++s) chunked.step(5);
  for (int s = 0; s < 4; ++s) swept.step(50);
  for (Simulation* sim : {&single, &chunked, &swept}) sim->step();
  CHECK(single.rebuilds() > 40);  // the chunks crossed rebuilds, not only the removals'
  for (const Simulation* other : {&chunked, &swept}) {
    CHECK(single.rebuilds() == other->rebuilds());
    CHECK(single.steps() == other->steps());
    CHECK(single.time() == other->time());
    const Particles& a = single.particles();
    const Particles& b = other->particles();
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      CHECK(a.id[i] == b.id[i]);
      CHECK(a.x[i] == b.x[i]);
      CHECK(a.y[i] == b.y[i]);
      CHECK(a.vx[i] == b.vx[i]);
      CHECK(a.vy[i] == b.vy[i]);
      CHECK(a.omega[i] == b.omega[i]);
      CHECK(a.fx[i] == b.fx[i]);
    }
  }
}

TEST_CASE("an overlap above max_overlap_ratio of R_eff flags the simulation unstable, naming the limit") {
  const RunConfig c = base_config();
  for (const double limit : {0.02, 0.05}) {
    SimulationSetup setup = bare_setup(c);
    setup.max_overlap_ratio = limit;
    Simulation sim(setup);
    // Equal disks, R_eff = R / 2 = 5e-5 m, overlap 3% of R_eff.
    sim.add_particle(0.0, 0.0, 1e-4);
    sim.add_particle(2e-4 - 0.03 * 5e-5, 0.0, 1e-4);
    sim.compute_forces();
    CHECK(sim.unstable() == (limit < 0.03));
    if (sim.unstable()) CHECK(sim.instability().rfind("overlap above 2% (max_overlap_ratio) of R_eff", 0) == 0);
  }
}

TEST_CASE("a wall is a disk of infinite radius and mass") {
  RunConfig c = base_config();
  c.material.cohesion_N_per_m = 0.02;
  const double r = 1e-4, overlap = 2e-7, big = 1e4 * r;
  SimulationSetup with_wall = bare_setup(c);
  with_wall.walls.push_back({-1.0, 0.0, 1.0, 0.0, true, true});
  Simulation wall_sim(with_wall);
  wall_sim.add_particle(0.0, r - overlap, r, 0.02, -0.05, 40.0);
  Simulation pair_sim(bare_setup(c));
  pair_sim.add_particle(0.0, r - overlap, r, 0.02, -0.05, 40.0);
  pair_sim.add_particle(0.0, -big, big);
  // Make the partner immovable and its mass infinite in m_eff.
  pair_sim.particles_mutable().mass[1] = 1e30;
  pair_sim.particles_mutable().inv_mass[1] = 0;
  pair_sim.particles_mutable().inv_inertia[1] = 0;
  for (int s = 0; s < 20; ++s) {
    wall_sim.step();
    pair_sim.step();
  }
  const Particles& a = wall_sim.particles();
  const Particles& b = pair_sim.particles();
  CHECK(a.fy[0] == doctest::Approx(b.fy[0]).epsilon(1e-3));
  CHECK(a.fx[0] == doctest::Approx(b.fx[0]).epsilon(1e-3));
  CHECK(a.torque[0] == doctest::Approx(b.torque[0]).epsilon(1e-3));
}

namespace {

// A JKR law: the default moduli, phi = 0.05 N/m (gamma = 0.025 N/m).
ContactLaw jkr_law(double phi = 0.05) {
  RunConfig c = base_config();
  c.material.cohesion_N_per_m = phi;
  c.material.cohesion_model = CohesionModel::jkr;
  return derive_material(c).law;
}

// JKR's overlap at contact radius a, delta = a^2/R - 2 sqrt(pi gamma a / E*) (3D, w = 2 gamma).
double jkr_overlap(const ContactLaw& law, double r_eff, double a) {
  const double gamma = 0.5 * law.work_of_adhesion_N_per_m, e = 0.75 * law.normal_stiffness_Pa;
  return a * a / r_eff - 2.0 * std::sqrt(std::numbers::pi * gamma * a / e);
}

// JKR's force at contact radius a, 4 E* a^3 / (3 R) - sqrt(8 pi w E* a^3).
double jkr_force(const ContactLaw& law, double r_eff, double a) {
  const double e = 0.75 * law.normal_stiffness_Pa;
  return 4.0 * e * a * a * a / (3.0 * r_eff) - std::sqrt(8.0 * std::numbers::pi * law.work_of_adhesion_N_per_m * e * a * a * a);
}

}  // namespace

TEST_CASE("JKR: the contact radius solves delta = a^2/R - 2 sqrt(pi gamma a/E*) on the stable branch, to 1e-9") {
  const ContactLaw law = jkr_law();
  const double r_eff = 5e-5;
  const double gamma = 0.025, e = 0.75 * law.normal_stiffness_Pa;
  const double a_pull_off = std::cbrt(9.0 * std::numbers::pi * gamma * r_eff * r_eff / (4.0 * e));  // F = -F_c there
  // From the pull-off radius up to ten times it: every overlap the law meets, stretched and pressed.
  for (const double ratio : {1.0, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0}) {
    CAPTURE(ratio);
    const double a = ratio * a_pull_off;
    const double delta = jkr_overlap(law, r_eff, a);
    CHECK(jkr_contact_radius_m(law, r_eff, delta) == doctest::Approx(a).epsilon(1e-9));
  }
  // Without cohesion it is Hertz's sqrt(R delta).
  CHECK(jkr_contact_radius_m(jkr_law(0.0), r_eff, 1e-7) == doctest::Approx(std::sqrt(r_eff * 1e-7)).epsilon(1e-12));
}

TEST_CASE("JKR: the normal force is 4 E* a^3/(3R) - sqrt(8 pi phi E* a^3), zero at a0^2/(3R), -3 pi gamma R at pull-off") {
  const ContactLaw law = jkr_law();
  const double r_eff = 5e-5, gamma = 0.025, e = 0.75 * law.normal_stiffness_Pa;
  const PairConstants pc{r_eff, 0, 0};  // no damping
  const double f_c = 3.0 * std::numbers::pi * gamma * r_eff;
  CHECK(pull_off_force(law, r_eff) == doctest::Approx(f_c).epsilon(1e-15));
  for (const double a : {2e-6, 4e-6, 8e-6}) {
    double spring = 0;
    CAPTURE(a);
    CHECK(force(law, pc, jkr_overlap(law, r_eff, a), 0, 0, spring, 1e-8).normal_N ==
          doctest::Approx(jkr_force(law, r_eff, a)).epsilon(1e-8));
  }
  // Zero load at a0 = (9 pi gamma R^2 / E*)^(1/3), delta0 = a0^2/(3R) > 0.
  const double a0 = std::cbrt(9.0 * std::numbers::pi * gamma * r_eff * r_eff / e);
  double spring = 0;
  CHECK(std::fabs(force(law, pc, a0 * a0 / (3.0 * r_eff), 0, 0, spring, 1e-8).normal_N) < 1e-8 * f_c);
  // At the pull-off distance the force is -F_c, the strongest pull of any overlap.
  const double delta_c = -jkr_pull_off_distance_m(law, r_eff);
  CHECK(delta_c == doctest::Approx(-std::pow(3.0 * std::numbers::pi * std::numbers::pi * gamma * gamma * r_eff /
                                                 (16.0 * e * e), 1.0 / 3.0)).epsilon(1e-12));
  CHECK(force(law, pc, delta_c, 0, 0, spring, 1e-8).normal_N == doctest::Approx(-f_c).epsilon(1e-8));
  double strongest = 0;
  for (int k = 0; k <= 400; ++k) {
    const double delta = delta_c + (a0 * a0 / r_eff - delta_c) * k / 400.0;
    strongest = std::min(strongest, force(law, pc, delta, 0, 0, spring, 1e-8).normal_N);
  }
  CHECK(strongest >= -f_c * (1 + 1e-9));
  CHECK(strongest <= -f_c * (1 - 1e-4));
}

TEST_CASE("JKR holds a contact to its pull-off distance (hysteresis); DMT touches only at overlap") {
  const ContactLaw jkr = jkr_law(), dmt = derive_material(base_config()).law;
  const double r1 = 1e-4, r2 = 6e-5, rs = r1 + r2, r_eff = r1 * r2 / rs;
  const double reach = contact_reach_m(jkr, rs, r_eff);
  CHECK(reach == doctest::Approx(rs + jkr_pull_off_distance_m(jkr, r_eff)).epsilon(1e-15));
  CHECK(contact_reach_m(dmt, rs, r_eff) == rs);
  CHECK(jkr_pull_off_distance_m(jkr, r_eff) > 1e-5 * rs);  // a reach the test below resolves
  const double inside = rs + 0.99 * (reach - rs), beyond = rs + 1.01 * (reach - rs);
  // An open contact forms only at touching, whichever the law.
  CHECK_FALSE(pairs_touch(jkr, inside * inside, rs, reach, 0.0));
  CHECK(pairs_touch(jkr, (0.999 * rs) * (0.999 * rs), rs, reach, 0.0));
  // A closed one holds until its reach.
  CHECK(pairs_touch(jkr, inside * inside, rs, reach, 1.0));
  CHECK_FALSE(pairs_touch(jkr, beyond * beyond, rs, reach, 1.0));
  CHECK_FALSE(pairs_touch(dmt, inside * inside, rs, reach, 1.0));
  // The law closes the contact it evaluates.
  ContactState state;
  contact_force(jkr, PairConstants{r_eff, 0, 0}, head_on(1e-8, 0, 0), state, 1e-8);
  CHECK(state.closed == 1.0);
}

TEST_CASE("the Bond number is the contacts' pull-off forces over the weight, in both cohesion models") {
  for (const CohesionModel model : {CohesionModel::dmt, CohesionModel::jkr}) {
    RunConfig c = base_config();
    c.material.cohesion_N_per_m = 0.03;
    c.material.cohesion_model = model;
    const ContactLaw law = derive_material(c).law;
    const double r = 8e-5, rho = 400, g = 9.8, sum = 1.3e-4;
    CHECK(bond_number(law, sum, r, rho, g) == doctest::Approx(pull_off_force(law, sum) / (sphere_mass(r, rho) * g)).epsilon(1e-14));
  }
}

TEST_CASE("rolling sds: torque -R_eff (k_roll s_r + gamma_roll R_eff (omega_i - omega_j)), capped at mu_roll F_cap") {
  RunConfig c = base_config();
  c.material.rolling_resistance = RollingModel::sds;
  c.material.rolling_stiffness_N_per_m = 50.0;
  c.material.rolling_damping_N_s_per_m = 2e-5;
  c.material.rolling_friction = 0.2;
  const DerivedMaterial m = derive_material(c);
  const double r1 = 1e-4, r2 = 1e-4, r_eff = 5e-5, dt = 1e-7, overlap = 1e-7;
  const PairConstants pc = pair_for(m, r1, r2);
  const double cap = 0.2 * m.law.normal_stiffness_Pa * std::sqrt(r_eff * overlap) * overlap;  // mu_roll K_n a delta
  // Two disks spinning the same way roll on each other at R_eff (omega_i - omega_j).
  const auto geometry = [&](double omega_i, double omega_j) {
    const double d = r1 + r2 - overlap;
    return contact_kinematics({0.0, d, d * d, r1 + r2, r1, r2, 0.0, 0.0, omega_i, omega_j});
  };
  {
    ContactState state{0.0, 1e-9, 0.0};
    const ContactKinematics k = geometry(3.0, -1.0);
    const ContactForce f = contact_force(m.law, pc, k, state, dt);
    const double v_roll = r_eff * 4.0, s = 1e-9 + v_roll * dt;
    CHECK(state.rolling_spring_m == doctest::Approx(s).epsilon(1e-12));
    const double f_r = -(50.0 * s + 2e-5 * v_roll);
    REQUIRE(std::fabs(f_r) < cap);
    CHECK(f.rolling_torque_i_N_m == doctest::Approx(r_eff * f_r).epsilon(1e-12));
    CHECK(f.rolling_torque_j_N_m == -f.rolling_torque_i_N_m);
    const ContactOutcome out = contact_outcome(k, f);
    CHECK(out.torque_i_N_m == doctest::Approx(k.arm_i_m * f.tangential_N - r_eff * f_r).epsilon(1e-12));
    CHECK(out.torque_j_N_m == doctest::Approx(k.arm_j_m * f.tangential_N + r_eff * f_r).epsilon(1e-12));
  }
  {  // beyond the cap: the torque is R_eff mu_roll F_cap and the spring is rewritten to match it
    ContactState state{0.0, -1e-6, 0.0};
    const double v_roll = r_eff * 2.0;
    const ContactForce f = contact_force(m.law, pc, geometry(1.0, -1.0), state, dt);
    CHECK(f.rolling_torque_i_N_m == doctest::Approx(r_eff * cap).epsilon(1e-9));
    CHECK(state.rolling_spring_m == doctest::Approx(-(cap + 2e-5 * v_roll) / 50.0).epsilon(1e-9));
  }
  // Off (the default), spins meet no rolling torque and the rolling spring stays zero.
  ContactState state;
  const ContactForce f = contact_force(derive_material(base_config()).law, pc, geometry(3.0, -1.0), state, dt);
  CHECK(f.rolling_torque_i_N_m == 0.0);
  CHECK(state.rolling_spring_m == 0.0);
}
