// Typed, fully resolved parameters of one simulation (docs/model.md). SI units throughout;
// only gravity is given in units of G = 9.8 m/s^2, as the paper does. JSON lives in config/.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace clogmap::engine {

inline constexpr double kStandardGravity = 9.8;  // G [m/s^2], the paper's value
// Bumped whenever a change alters results for the same config and seed; part of task ids.
inline constexpr const char* kModelVersion = "6";

enum class SizeDistribution { uniform_diameter, uniform_radius, lognormal, monodisperse, table };

struct SizeParams {
  SizeDistribution distribution = SizeDistribution::uniform_diameter;
  double min_m = 0.1e-3;     // smallest diameter [m] (uniform_*; lognormal lower clip)
  double max_m = 0.3e-3;     // largest diameter [m] (uniform_*; lognormal upper clip)
  double median_m = 0.2e-3;  // lognormal median diameter [m]; monodisperse diameter [m]
  double sigma = 0.3;        // lognormal shape (std of ln d) [1]
  // Sieve table: (diameter [m], number fraction [1]); fractions are normalised.
  std::vector<std::pair<double, double>> table;
};

struct ParticleParams {
  int count = 1500;
  SizeParams diameter;
  double density_kg_m3 = 400.0;
};

enum class TangentialStiffness { lammps, paper };  // K_t = 4G/(2-nu) | K_t = 2G/(1-nu)
enum class FrictionCap { elastic_plus_cohesive, total_normal };  // mu(K_n a delta + F_c) | mu|F_n|
// DMT: Hertz plus a constant pull-off while touching | JKR: LAMMPS `pair granular ... jkr`, held
// to the pull-off distance (docs/model.md §2).
enum class CohesionModel { dmt, jkr };
// none | LAMMPS `rolling sds`: spring-dashpot on the rolling displacement, Coulomb-capped.
enum class RollingModel { none, sds };

struct MaterialParams {
  double youngs_modulus_Pa = 60e6;
  double poisson_ratio = 2.0 / 7.0;
  double friction = 0.5;              // Coulomb mu [1]
  double restitution = 0.5;           // e [1]
  double cohesion_N_per_m = 0.0;      // phi, work of adhesion [N/m]
  double wall_cohesion_N_per_m = -1;  // phi for particle-wall contacts [N/m]; < 0: same as phi
  TangentialStiffness tangential_stiffness = TangentialStiffness::lammps;
  FrictionCap friction_cap = FrictionCap::elastic_plus_cohesive;
  CohesionModel cohesion_model = CohesionModel::dmt;
  RollingModel rolling_resistance = RollingModel::none;
  double rolling_stiffness_N_per_m = 0;    // k_roll (sds)
  double rolling_damping_N_s_per_m = 0;    // gamma_roll (sds)
  double rolling_friction = 0;             // mu_roll [1] (sds)
};

enum class DampingMode { restitution, lammps_hertz_history };
enum class GammaSource { value, restitution, paper_formula };

struct DampingParams {
  DampingMode mode = DampingMode::restitution;
  GammaSource gamma_n_from = GammaSource::restitution;  // lammps_hertz_history only
  double gamma_n_per_m_s = 0.0;             // gamma_n [1/(m s)] when gamma_n_from == value
  double reference_radius_m = 0.05e-3;      // equal pair used to derive gamma_n [m]
  double reference_speed_m_per_s = 0.1;     // impact speed at which e is matched [m/s]
};

struct HopperParams {
  double included_angle_deg = 75.0;  // full angle between the converging walls [deg]
  double top_width_m = 20e-3;        // width of the vertical reservoir [m]
  double height_m = 40e-3;           // orifice to top of the reservoir [m] (throat not included)
  double orifice_m = 1.75e-3;        // orifice and throat width D [m]
  double throat_length_m = 10e-3;    // straight throat below the orifice [m]
};

struct FillParams {
  double batch_fraction = 0.1;       // particles inserted per batch, as a fraction of N [1]
  double settle_speed_factor = 1e-3; // settled when mean speed < factor * sqrt(g <d>) [1]
  double max_time_s = 0.0;           // cap on simulated fill time [s]; 0: auto (40 T_fall)
};

struct RunConfig {
  std::string preset = "fast";
  ParticleParams particles;
  MaterialParams material;
  DampingParams damping;
  HopperParams hopper;
  FillParams fill;
  double gravity_G = 1.0;   // gravity [G = 9.8 m/s^2], along -y
  double dt_s = 0.0;        // time step [s]; 0: auto (docs/model.md §3)
  bool force_dt = false;    // accept a dt above the stable bound
  double max_overlap_ratio = 0.5;  // overlap / R_eff (wall: / R) that stops a run as unstable [1]
  double max_time_s = 0.0;  // simulated time after plug removal [s]; 0: 3 T_drain + the fall to the removal line
  // After a clog, tap (kick the disks over the orifice upward) and go on, up to this many
  // taps, recording every avalanche: the repeated-avalanche protocol of clogging experiments.
  // 0: the run stops at its first clog (docs/model.md §4).
  int unclog_taps = 0;
  // Put every disk that leaves back at the top (docs/model.md §4, "Recirculation"), so that a
  // hopper of N disks passes any number of grains: with unclog_taps, a long stationary sequence
  // of avalanches and clogs. The run then ends after recirculate_grains exits (0: no such
  // limit), at a clog with no taps left, or at its time cap.
  bool recirculate = false;
  std::int64_t recirculate_grains = 0;
  std::uint64_t seed = 1;
};

// The run's gravity in SI units (configs and specs give it in G, as the paper does): the one
// conversion, so that every part of the code computes the same bits.
inline double gravity_m_per_s2(const RunConfig& config) { return config.gravity_G * kStandardGravity; }


}  // namespace clogmap::engine
