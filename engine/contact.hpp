// The contact law of physics.md §2 in one pure function: Hertz spring, damping (Tsuji
// restitution or LAMMPS gran/hertz/history), contact-only DMT cohesion, Coulomb friction with
// tangential history. 2D: the history is the scalar spring length along t = z x n.
#pragma once

#include <cmath>

#include "engine/config.hpp"

namespace clogmap::engine {

// Constants of the whole run.
struct ContactLaw {
  double normal_stiffness_Pa = 0;      // K_n = 4 G_s / (3 (1 - nu))
  double tangential_stiffness_Pa = 0;  // K_t = 4 G_s / (2 - nu) (or the paper's 2 G_s/(1 - nu))
  double friction = 0;                 // mu
  FrictionCap cap = FrictionCap::elastic_plus_cohesive;
  DampingMode damping = DampingMode::restitution;
};

// Constants of one pair (or particle-wall contact: effective radius R_i, mass m_i),
// computed once when the pair enters the neighbour list.
struct PairConstants {
  double effective_radius_m;  // R_eff = R_i R_j / (R_i + R_j)
  double cohesion_force_N;    // F_c = 2 pi phi R_eff (Eq. 3)
  // restitution: alpha(e) sqrt(m_eff K_n), so eta_n = c sqrt(a)     [kg^1/2 Pa^1/2]
  // lammps_hertz_history: m_eff gamma_n, so eta_n = c a              [kg/(m s)]
  double damping_coefficient;
};

struct ContactInput {
  double overlap_m;           // delta = R_i + R_j - |r_i - r_j| > 0
  double normal_speed_m_per_s;      // (v_i - v_j) . n, positive when separating
  double tangential_speed_m_per_s;  // contact-point relative velocity . t, rotation included
};

struct ContactForce {
  double normal_N;      // along n (from j to i), positive = repulsive, on i
  double tangential_N;  // along t, on i
};

// Where the friction cap binds, LAMMPS rescales the spring so that spring + dashpot equal the
// cap: s = numerator / stiffness. Kept apart because that division is needed only where the cap
// binds (a cohesive pile, whose cap includes F_c, has hardly any such contact) and the pair
// loop's lanes wait on the divider.
struct SpringRescale {
  bool capped;
  double numerator_N;        // -(capped force + tangential dashpot force)
  double stiffness_N_per_m;  // k_t
};

// Advances the tangential spring `history_m` (s, Eq. 4) by one step of length dt_s, up to the
// cap's rescale, which `rescale` describes. Damping and cap are template arguments so that the
// hot loop has no branch on them.
template <DampingMode kDamping, FrictionCap kCap>
inline ContactForce contact_force_before_rescale(const ContactLaw& law, const PairConstants& pair,
                                                 const ContactInput& in, double& history_m, double dt_s,
                                                 SpringRescale& rescale) noexcept {
  const double a = std::sqrt(pair.effective_radius_m * in.overlap_m);  // contact radius
  const double eta_n = kDamping == DampingMode::restitution ? pair.damping_coefficient * std::sqrt(a)
                                                             : pair.damping_coefficient * a;
  const double elastic = law.normal_stiffness_Pa * a * in.overlap_m;  // K_n a delta
  const double normal = elastic - eta_n * in.normal_speed_m_per_s - pair.cohesion_force_N;

  // In 2D the tangent plane is one line: projecting s onto the new tangent keeps it whole.
  history_m += in.tangential_speed_m_per_s * dt_s;
  const double k_t = law.tangential_stiffness_Pa * a;
  const double eta_t = 0.5 * eta_n;  // gamma_t = gamma_n / 2
  double tangential = -(k_t * history_m + eta_t * in.tangential_speed_m_per_s);

  const double cap_base =
      kCap == FrictionCap::elastic_plus_cohesive ? elastic + pair.cohesion_force_N : std::fabs(normal);
  const double limit = law.friction * cap_base;
  // Written as selects, not branches, so the pair loop vectorises.
  const bool capped = std::fabs(tangential) > limit;
  const double scaled = std::copysign(limit, tangential);
  rescale = {capped, -(scaled + eta_t * in.tangential_speed_m_per_s), k_t};
  tangential = capped ? scaled : tangential;
  return {normal, tangential};
}

// The whole law: contact_force_before_rescale with the rescale applied.
template <DampingMode kDamping, FrictionCap kCap>
inline ContactForce contact_force(const ContactLaw& law, const PairConstants& pair, const ContactInput& in,
                                  double& history_m, double dt_s) noexcept {
  SpringRescale rescale;
  const ContactForce f = contact_force_before_rescale<kDamping, kCap>(law, pair, in, history_m, dt_s, rescale);
  if (rescale.capped) history_m = rescale.numerator_N / rescale.stiffness_N_per_m;
  return f;
}

// The same law with damping and cap taken from `law` at run time.
inline ContactForce contact_force(const ContactLaw& law, const PairConstants& pair, const ContactInput& in,
                                  double& history_m, double dt_s) noexcept {
  using enum DampingMode;
  using enum FrictionCap;
  if (law.damping == restitution)
    return law.cap == elastic_plus_cohesive
               ? contact_force<restitution, elastic_plus_cohesive>(law, pair, in, history_m, dt_s)
               : contact_force<restitution, total_normal>(law, pair, in, history_m, dt_s);
  return law.cap == elastic_plus_cohesive
             ? contact_force<lammps_hertz_history, elastic_plus_cohesive>(law, pair, in, history_m, dt_s)
             : contact_force<lammps_hertz_history, total_normal>(law, pair, in, history_m, dt_s);
}

}  // namespace clogmap::engine
