#include "engine/material.hpp"

#include <algorithm>
#include <cmath>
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

TimeScales time_scales(const RunConfig& config) {
  const DerivedMaterial mat = derive_material(config);
  const double nu = config.material.poisson_ratio;
  const double r = 0.5 * smallest_diameter_m(config.particles.diameter);
  const double rho = config.particles.density_kg_m3;
  TimeScales t{};
  t.rayleigh_s = std::numbers::pi * r * std::sqrt(rho / mat.shear_modulus_Pa) / (0.1631 * nu + 0.8766);
  const double m_eff = 0.5 * sphere_mass(r, rho), r_eff = 0.5 * r;
  const double e_star = 0.75 * mat.law.normal_stiffness_Pa;
  const double v_max = 1.0;
  t.collision_s = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v_max), 0.2);
  const double phi = std::max(mat.cohesion_N_per_m, mat.wall_cohesion_N_per_m);
  if (phi > 0) {
    ContactLaw law = mat.law;
    law.work_of_adhesion_N_per_m = phi;
    const double f_c = pull_off_force(law, r_eff);
    const double k_n_root_r = mat.law.normal_stiffness_Pa * std::sqrt(r_eff);
    const double overlap = std::pow(f_c / k_n_root_r, 2.0 / 3.0);
    const double stiffness = 1.5 * k_n_root_r * std::sqrt(overlap);  // dF/d delta at equilibrium
    t.cohesive_oscillation_s = 2.0 * std::numbers::pi * std::sqrt(m_eff / stiffness);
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

}  // namespace clogmap::engine
