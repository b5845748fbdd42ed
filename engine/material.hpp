// Everything the engine derives from a RunConfig before the first step: moduli, the contact
// law, damping calibration, size statistics, and the stable time step (physics.md §2-3).
#pragma once

#include <numbers>

#include "engine/config.hpp"
#include "engine/contact.hpp"

namespace clogmap::engine {

struct DerivedMaterial {
  double shear_modulus_Pa;
  ContactLaw law;
  double tsuji_alpha = 0;        // restitution mode
  double gamma_n_per_m_s = 0;    // lammps_hertz_history mode
  double density_kg_m3;
  double cohesion_N_per_m;
  double wall_cohesion_N_per_m;
};

DerivedMaterial derive_material(const RunConfig& config);

// F_c / R_eff = 2 pi phi (Eq. 3): a pair's (or wall contact's) cohesion force is this times
// its R_eff. The pair loop forms F_c from it in the lanes, with these very bits.
inline double cohesion_per_radius(double cohesion_N_per_m) { return 2.0 * std::numbers::pi * cohesion_N_per_m; }

// Damping coefficient of PairConstants for a pair of effective mass m_eff.
double damping_coefficient(const DerivedMaterial& material, double effective_mass_kg);

// The constants of a pair of disks (r_i, m_i) and (r_j, m_j): R_eff, F_c = 2 pi phi R_eff and the
// damping coefficient at m_eff (physics.md §2).
PairConstants pair_constants(const DerivedMaterial& material, double r_i, double r_j, double m_i, double m_j);

double sphere_mass(double radius_m, double density_kg_m3);  // disks carry sphere mass

// Size statistics of the configured diameter distribution.
double smallest_diameter_m(const SizeParams& sizes);
double largest_diameter_m(const SizeParams& sizes);
double mean_diameter_m(const SizeParams& sizes);

// Time-step limits at R_min (physics.md §3): Rayleigh time, Hertz collision time at 1 m/s,
// and the oscillation period at the cohesive equilibrium overlap (infinite without cohesion).
struct TimeScales {
  double rayleigh_s, collision_s, cohesive_oscillation_s;
};
TimeScales time_scales(const RunConfig& config);
// auto dt = min(0.15 T_R, t_c/20, T_eq/20).
double auto_time_step(const RunConfig& config);
// A user dt is refused above min(0.2 T_R, t_c/15, T_eq/15): 4/3 of the auto margin.
double stable_time_step(const RunConfig& config);

}  // namespace clogmap::engine
