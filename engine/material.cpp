#include "engine/material.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "engine/damping.hpp"

namespace clogmap::engine {

double sphere_mass(double radius_m, double density_kg_m3) {
  return density_kg_m3 * (4.0 / 3.0) * std::numbers::pi * radius_m * radius_m * radius_m;
}

DerivedMaterial derive_material(const RunConfig& config) {
  const MaterialParams& m = config.material;
  DerivedMaterial d{};
  const double nu = m.poisson_ratio;
  d.shear_modulus_Pa = m.youngs_modulus_Pa / (2.0 * (1.0 + nu));
  d.law.normal_stiffness_Pa = 4.0 * d.shear_modulus_Pa / (3.0 * (1.0 - nu));
  d.law.tangential_stiffness_Pa = m.tangential_stiffness == TangentialStiffness::lammps
                                      ? 4.0 * d.shear_modulus_Pa / (2.0 - nu)
                                      : 2.0 * d.shear_modulus_Pa / (1.0 - nu);
  d.law.friction = m.friction;
  d.law.cap = m.friction_cap;
  d.law.damping = config.damping.mode;
  d.law.cohesion = m.cohesion_model;
  d.law.rolling = m.rolling_resistance;
  d.law.rolling_stiffness_N_per_m = m.rolling_stiffness_N_per_m;
  d.law.rolling_damping_N_s_per_m = m.rolling_damping_N_s_per_m;
  d.law.rolling_friction = m.rolling_friction;
  d.density_kg_m3 = config.particles.density_kg_m3;
  d.cohesion_N_per_m = m.cohesion_N_per_m;
  d.wall_cohesion_N_per_m = m.wall_cohesion_N_per_m < 0 ? m.cohesion_N_per_m : m.wall_cohesion_N_per_m;
  d.law.work_of_adhesion_N_per_m = d.cohesion_N_per_m;

  if (config.damping.mode == DampingMode::restitution) {
    d.tsuji_alpha = tsuji_alpha(m.restitution);
  } else {
    const double r_ref = config.damping.reference_radius_m;  // equal pair: R_eff = R/2, m_eff = m/2
    const double m_eff = 0.5 * sphere_mass(r_ref, d.density_kg_m3);
    switch (config.damping.gamma_n_from) {
      case GammaSource::value: d.gamma_n_per_m_s = config.damping.gamma_n_per_m_s; break;
      case GammaSource::restitution:
        d.gamma_n_per_m_s = lammps_gamma_for_restitution(m.restitution, d.law.normal_stiffness_Pa, m_eff, 0.5 * r_ref,
                                                         config.damping.reference_speed_m_per_s);
        break;
      case GammaSource::paper_formula:
        d.gamma_n_per_m_s = paper_formula_gamma(m.restitution, d.law.normal_stiffness_Pa, m_eff);
        break;
    }
  }
  d.wall_law = d.law;
  d.wall_law.work_of_adhesion_N_per_m = d.wall_cohesion_N_per_m;
  return d;
}

PairConstants contact_constants(const DerivedMaterial& material, double r_eff, double m_eff) {
  return contact_constants(material.law, material.tsuji_alpha, material.gamma_n_per_m_s, r_eff, m_eff);
}

PairConstants pair_constants(const DerivedMaterial& material, double r_i, double r_j, double m_i, double m_j) {
  return contact_constants(material, r_i * r_j / (r_i + r_j), m_i * m_j / (m_i + m_j));
}

namespace {

// The smallest (`largest` false) or largest diameter a distribution can draw: its bounds, or a
// sieve table's extreme rows with a positive fraction.
double extreme_diameter_m(const SizeParams& s, bool largest) {
  switch (s.distribution) {
    case SizeDistribution::monodisperse: return s.median_m;
    case SizeDistribution::table: {
      double d = largest ? 0.0 : std::numeric_limits<double>::infinity();
      for (const auto& [diameter, fraction] : s.table)
        if (fraction > 0) d = largest ? std::max(d, diameter) : std::min(d, diameter);
      return d;
    }
    default: return largest ? s.max_m : s.min_m;
  }
}

}  // namespace

double smallest_diameter_m(const SizeParams& s) { return extreme_diameter_m(s, false); }
double largest_diameter_m(const SizeParams& s) { return extreme_diameter_m(s, true); }

double mean_diameter_m(const SizeParams& s) {
  switch (s.distribution) {
    case SizeDistribution::monodisperse: return s.median_m;
    case SizeDistribution::uniform_diameter:
    case SizeDistribution::uniform_radius: return 0.5 * (s.min_m + s.max_m);
    case SizeDistribution::lognormal:  // clipped to [min, max]; the unclipped mean is close enough here
      return std::clamp(s.median_m * std::exp(0.5 * s.sigma * s.sigma), s.min_m, s.max_m);
    case SizeDistribution::table: {
      double sum = 0, weight = 0;
      for (const auto& [diameter, fraction] : s.table) {
        sum += diameter * fraction;
        weight += fraction;
      }
      return sum / weight;
    }
  }
  return s.median_m;
}

// Every time scale is sqrt(R/g) (R the smallest radius) times a function of dimensionless
// groups only: the moduli over the weight stress rho g R, the pull-off force over the weight
// rho g R^3, the free-fall height over R. So (g, phi, E) -> k (g, phi, E) divides each by
// sqrt(k) (docs/model.md §8), exactly in floating point when k is a power of 4, and the same
// (rho, phi, E) -> k (rho, phi, E) at fixed g leaves them unchanged.
TimeScales time_scales(const RunConfig& config) {
  const DerivedMaterial mat = derive_material(config);
  const double nu = config.material.poisson_ratio;
  const double r = 0.5 * smallest_diameter_m(config.particles.diameter);
  const double g = gravity_m_per_s2(config);
  const double t0 = std::sqrt(r / g);
  const double weight_stress = config.particles.density_kg_m3 * g * r;  // rho g R [Pa]
  // An equal pair of the smallest disks: R_eff = R/2, m_eff = m/2 = c_m rho R^3.
  const double c_m = (2.0 / 3.0) * std::numbers::pi;
  const double k_n = mat.law.normal_stiffness_Pa / weight_stress;

  TimeScales t{};
  // T_R = pi R sqrt(rho/G_s) / (0.1631 nu + 0.8766).
  t.rayleigh_s = std::numbers::pi * t0 / std::sqrt(mat.shear_modulus_Pa / weight_stress) / (0.1631 * nu + 0.8766);
  // t_c = 2.868 (m_eff^2 / (R_eff E*^2 v))^(1/5) at v = sqrt(2 g H), the free-fall speed from
  // the hopper's top: 2.868 t0 (2 c_m^2 sqrt(R/(2H)) / (E*/(rho g R))^2)^(1/5).
  const double e_star = 0.75 * k_n;
  const double fall = std::sqrt(r / (2.0 * config.hopper.height_m));
  t.collision_s = 2.868 * t0 * std::pow(2.0 * c_m * c_m * fall / (e_star * e_star), 0.2);
  const double phi = std::max(mat.cohesion_N_per_m, mat.wall_cohesion_N_per_m);
  if (phi > 0) {
    // The period of a disk pair at the cohesive equilibrium overlap delta = x R, where the
    // Hertz force K_n sqrt(R_eff) delta^(3/2) equals the pull-off F_c:
    // x^(3/2) = sqrt(2) F_c / (rho g R^3 K_n/(rho g R)), stiffness 1.5 K_n sqrt(R_eff delta).
    ContactLaw law = mat.law;
    law.work_of_adhesion_N_per_m = phi;
    const double pull_off = pull_off_force(law, 0.5 * r) / (weight_stress * r * r);
    const double x = std::pow(std::numbers::sqrt2 * pull_off / k_n, 2.0 / 3.0);
    t.cohesive_oscillation_s = 2.0 * std::numbers::pi * t0 * std::sqrt(c_m / (1.5 * k_n * std::sqrt(0.5 * x)));
  } else {
    t.cohesive_oscillation_s = std::numeric_limits<double>::infinity();
  }
  return t;
}

double auto_time_step(const RunConfig& config) {
  const TimeScales t = time_scales(config);
  return std::min({0.15 * t.rayleigh_s, t.collision_s / 20.0, t.cohesive_oscillation_s / 20.0});
}

double stable_time_step(const RunConfig& config) {
  const TimeScales t = time_scales(config);
  return std::min({0.2 * t.rayleigh_s, t.collision_s / 15.0, t.cohesive_oscillation_s / 15.0});
}

std::string dt_refusal(const RunConfig& config) {
  if (!(config.dt_s > 0) || config.force_dt) return {};
  const double bound = stable_time_step(config);
  if (!(config.dt_s > bound)) return {};
  const auto text = [](double x) {  // as the config reader writes numbers in its errors
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.15g", x);
    return std::string(buffer);
  };
  return text(config.dt_s) + " s exceeds the stable bound " + text(bound) +
         " s (docs/model.md §3); set force_dt=true to run anyway";
}

}  // namespace clogmap::engine
