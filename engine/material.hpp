// Everything the engine derives from a RunConfig before the first step: moduli, the contact
// law, damping calibration, size statistics, and the stable time step (docs/model.md §2-3).
#pragma once

#include "engine/config.hpp"
#include "engine/contact.hpp"

#include <string>

namespace clogmap::engine {

struct DerivedMaterial {
  double shear_modulus_Pa;
  ContactLaw law;       // disk-disk contacts
  ContactLaw wall_law;  // disk-wall contacts: the same but phi = wall_cohesion_N_per_m
  double tsuji_alpha = 0;        // restitution mode
  double gamma_n_per_m_s = 0;    // lammps_hertz_history mode
  double density_kg_m3;
  double cohesion_N_per_m;
  double wall_cohesion_N_per_m;
};

DerivedMaterial derive_material(const RunConfig& config);

// The constants of a pair of disks (r_i, m_i) and (r_j, m_j): R_eff and the damping constant of
// the run's mode at m_eff (docs/model.md §2).
PairConstants pair_constants(const DerivedMaterial& material, double r_i, double r_j, double m_i, double m_j);
// The same at given R_eff and m_eff (a disk and a wall: its own radius and mass).
PairConstants contact_constants(const DerivedMaterial& material, double effective_radius_m, double effective_mass_kg);

double sphere_mass(double radius_m, double density_kg_m3);  // disks carry sphere mass

// Size statistics of the configured diameter distribution.
double smallest_diameter_m(const SizeParams& sizes);
double largest_diameter_m(const SizeParams& sizes);
double mean_diameter_m(const SizeParams& sizes);

// Time-step limits at R_min (docs/model.md §3): Rayleigh time, Hertz collision time at the
// free-fall speed sqrt(2 g H) from the hopper's top,
// and the oscillation period at the cohesive equilibrium overlap (infinite without cohesion).
struct TimeScales {
  double rayleigh_s, collision_s, cohesive_oscillation_s;
};
TimeScales time_scales(const RunConfig& config);
// auto dt = min(0.15 T_R, t_c/20, T_eq/20).
double auto_time_step(const RunConfig& config);
// A user dt is refused above min(0.2 T_R, t_c/15, T_eq/15): 4/3 of the auto margin.
double stable_time_step(const RunConfig& config);
// Why the config's dt_s cannot run (above the stable bound, force_dt off), for the config
// reader's error and the engine's own guard alike; empty when it can.
std::string dt_refusal(const RunConfig& config);

}  // namespace clogmap::engine
