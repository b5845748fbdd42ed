#include "engine/collision.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/material.hpp"
#include "engine/simulation.hpp"

namespace clogmap::engine {

CollisionResult simulate_collision(const RunConfig& config, const CollisionSpec& spec) {
  if (!(spec.radius1_m > 0) || (!spec.wall && !(spec.radius2_m > 0)))
    throw std::invalid_argument("radius: must be > 0");
  if (!(spec.speed_m_per_s > 0)) throw std::invalid_argument("speed: must be > 0");
  const DerivedMaterial material = derive_material(config);
  const double rho = config.particles.density_kg_m3;
  const double r1 = spec.radius1_m, r2 = spec.wall ? 0.0 : spec.radius2_m;
  const double m1 = sphere_mass(r1, rho), m2 = spec.wall ? 0.0 : sphere_mass(r2, rho);
  const double r_eff = spec.wall ? r1 : r1 * r2 / (r1 + r2);
  const double m_eff = spec.wall ? m1 : m1 * m2 / (m1 + m2);
  const double e_star = 0.75 * material.law.normal_stiffness_Pa;
  const double v = spec.speed_m_per_s;

  CollisionResult out{};
  out.hertz_contact_time_s = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v), 0.2);
  out.hertz_max_overlap_m = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
  out.dt_s = spec.dt_s > 0 ? spec.dt_s : out.hertz_contact_time_s / 200.0;

  // Disk 1 moves along -n towards disk 2 (or the wall), n = +y.
  const double angle = spec.angle_deg * std::numbers::pi / 180.0;
  const double vn = -v * std::cos(angle), vt = v * std::sin(angle);
  const double gap = 2.0 * v * out.dt_s;  // touch within a couple of steps
  SimulationSetup setup = default_simulation_setup(config);
  setup.material = material;
  setup.dt_s = out.dt_s;
  setup.gravity_m_per_s2 = 0.0;
  setup.skin_m = 0.5 * r1;
  setup.cell_size_m = 4 * (r1 + r2);
  setup.capacity = 2;
  if (spec.wall) setup.walls.push_back({-1e3 * r1, 0.0, 1e3 * r1, 0.0, true, true});
  Simulation sim(setup);
  if (spec.wall) {
    sim.add_particle(0.0, r1 + gap, r1, vt, vn);
  } else {
    // Share the approach by momentum so the centre of mass rests.
    const double f1 = m2 / (m1 + m2), f2 = m1 / (m1 + m2);
    sim.add_particle(0.0, r1 + r2 + gap, r1, f1 * vt, f1 * vn);
    sim.add_particle(0.0, 0.0, r2, -f2 * vt, -f2 * vn);
  }
  const Particles& p = sim.particles();
  auto overlap = [&] {
    if (spec.wall) return r1 - p.y[0];
    return r1 + r2 - std::hypot(p.x[0] - p.x[1], p.y[0] - p.y[1]);
  };
  // Relative velocity along n = +y and tangential contact-point velocity (contact at -y of disk 1).
  auto relative = [&](double& normal, double& tangential) {
    const double vx = spec.wall ? p.vx[0] : p.vx[0] - p.vx[1];
    const double vy = spec.wall ? p.vy[0] : p.vy[0] - p.vy[1];
    const double spin = spec.wall ? p.omega[0] * r1 : p.omega[0] * r1 + p.omega[1] * r2;
    normal = vy;
    tangential = vx + spin;  // t = z x n = -x for n = +y: use +x with the matching sign
  };
  double vn_in, vt_in;
  relative(vn_in, vt_in);
  const double stuck_after = 200.0 * out.hertz_contact_time_s;
  bool touched = false;
  double t_touch = 0;
  double previous = overlap();
  // Touch and separation times interpolated linearly within the step where the overlap
  // changes sign, so the measured contact time does not carry a +-dt quantisation.
  auto crossing = [&](double before, double after) { return sim.time() - out.dt_s * after / (after - before); };
  const auto max_steps = static_cast<std::int64_t>(1e8);
  for (std::int64_t step = 0; step < max_steps; ++step) {
    sim.step();
    const double delta = overlap();
    if (delta > 0) {
      if (!touched) {
        touched = true;
        t_touch = crossing(previous, delta);
      }
      out.max_overlap_m = std::max(out.max_overlap_m, delta);
      if (sim.time() - t_touch > stuck_after) {
        out.stuck = true;
        break;
      }
    } else if (touched) {
      out.contact_time_s = crossing(previous, delta) - t_touch;
      break;
    }
    previous = delta;
  }
  double vn_out, vt_out;
  relative(vn_out, vt_out);
  out.restitution = out.stuck ? 0.0 : -vn_out / vn_in;
  out.tangential_ratio = std::fabs(vt_in) > 0 ? vt_out / vt_in : 0.0;
  out.omega1_rad_per_s = p.omega[0];
  out.omega2_rad_per_s = spec.wall ? 0.0 : p.omega[1];
  if (out.stuck) out.contact_time_s = sim.time() - t_touch;
  return out;
}

double capture_speed(const RunConfig& config, CollisionSpec spec, double lo, double hi) {
  auto sticks = [&](double v) {
    spec.speed_m_per_s = v;
    spec.dt_s = 0;
    return simulate_collision(config, spec).stuck;
  };
  if (!sticks(lo)) return 0.0;    // nothing sticks
  if (sticks(hi)) return hi;       // everything sticks up to hi
  for (int i = 0; i < 40 && hi / lo > 1.0 + 1e-4; ++i) {
    const double mid = std::sqrt(lo * hi);
    (sticks(mid) ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace clogmap::engine
