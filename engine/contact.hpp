// The contact law of docs/model.md §2, all of it, for one contact (disk-disk, or disk-wall with
// R_eff = R_i and m_eff = m_i): how far apart two bodies may interact (the neighbour list's
// reach), when they touch and what a contact remembers (its state fields), the kinematics at
// the contact point, the Hertz spring, the damping (Tsuji restitution or LAMMPS
// gran/hertz/history), the cohesion (DMT, or JKR held to its pull-off distance) and its pull-off
// force (which the observers' Bond number reads), Coulomb friction with tangential history and
// its capped-spring rescale, the rolling resistance (LAMMPS rolling sds), the torques, and the
// disk-wall closest point.
// The pair loop (pair_block.cpp) only moves data to and from these functions: the law's lanes
// call them, so one edit here changes every instruction-set path. The ones the lanes call are
// always inlined: the loop vectorises only with the law inside it. How to change the law:
// docs/contact_law.md.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <type_traits>
#include <utility>

#include "engine/config.hpp"

namespace clogmap::engine {

// ---- constants --------------------------------------------------------------------------------

// Constants of the whole run (one for the pairs, one for the walls: they differ in phi).
struct ContactLaw {
  double normal_stiffness_Pa = 0;      // K_n = 4 G_s / (3 (1 - nu))
  double tangential_stiffness_Pa = 0;  // K_t = 4 G_s / (2 - nu) (or the paper's 2 G_s/(1 - nu))
  double friction = 0;                 // mu [1]
  double work_of_adhesion_N_per_m = 0;  // phi (Eq. 3)
  FrictionCap cap = FrictionCap::elastic_plus_cohesive;
  DampingMode damping = DampingMode::restitution;
  CohesionModel cohesion = CohesionModel::dmt;
  RollingModel rolling = RollingModel::none;
  double rolling_stiffness_N_per_m = 0;  // k_roll (sds)
  double rolling_damping_N_s_per_m = 0;  // gamma_roll (sds)
  double rolling_friction = 0;           // mu_roll [1] (sds)
};

// The per-contact state fields a law stores (bit f: kStateFields[f], below): the tangential
// spring always, the rolling spring with rolling resistance, `closed` for JKR's hysteresis.
// The others stay zero and take no storage.
constexpr unsigned stored_fields_of(CohesionModel cohesion, RollingModel rolling) noexcept {
  return 1u | (rolling == RollingModel::sds ? 2u : 0u) | (cohesion == CohesionModel::jkr ? 4u : 0u);
}

// The law's choices the hot loops are compiled for, one instance each, so that they carry no
// branch on them: the fills need the cohesion and rolling models (touch test, state fields), the
// lanes all four.
template <DampingMode kDamping_, FrictionCap kCap_, CohesionModel kCohesion_, RollingModel kRolling_>
struct LawKind {
  static constexpr DampingMode kDamping = kDamping_;
  static constexpr FrictionCap kCap = kCap_;
  static constexpr CohesionModel kCohesion = kCohesion_;
  static constexpr RollingModel kRolling = kRolling_;
  static constexpr unsigned kStored = stored_fields_of(kCohesion_, kRolling_);
};

// Calls f.template operator()<kCohesion, kRolling>() for the law's models.
template <typename F>
inline void with_state_kind(const ContactLaw& law, F&& f) {
  using enum CohesionModel;
  using enum RollingModel;
  if (law.cohesion == dmt)
    law.rolling == none ? f.template operator()<dmt, none>() : f.template operator()<dmt, sds>();
  else
    law.rolling == none ? f.template operator()<jkr, none>() : f.template operator()<jkr, sds>();
}

// Calls f.template operator()<LawKind<...>>() for the law's four choices.
template <typename F>
inline void with_law_kind(const ContactLaw& law, F&& f) {
  with_state_kind(law, [&]<CohesionModel kCohesion, RollingModel kRolling>() {
    using enum DampingMode;
    using enum FrictionCap;
    if (law.damping == restitution)
      law.cap == elastic_plus_cohesive
          ? f.template operator()<LawKind<restitution, elastic_plus_cohesive, kCohesion, kRolling>>()
          : f.template operator()<LawKind<restitution, total_normal, kCohesion, kRolling>>();
    else
      law.cap == elastic_plus_cohesive
          ? f.template operator()<LawKind<lammps_hertz_history, elastic_plus_cohesive, kCohesion, kRolling>>()
          : f.template operator()<LawKind<lammps_hertz_history, total_normal, kCohesion, kRolling>>();
  });
}

// Constants of one pair (or disk-wall contact), computed once when it enters the neighbour
// list. Only the damping constant of the run's mode is read.
struct PairConstants {
  double effective_radius_m;  // R_eff = R_i R_j / (R_i + R_j)
  double tsuji_damping = 0;   // restitution: alpha(e) sqrt(m_eff K_n), eta_n = this sqrt(a) [kg^1/2 Pa^1/2]
  double hertz_damping = 0;   // lammps_hertz_history: m_eff gamma_n, eta_n = this a [kg/(m s)]
};

// The constants of a contact of effective radius R_eff and mass m_eff: the per-pair factor of
// eta_n in the run's damping mode, from alpha(e) or gamma_n (both calibrated in damping.cpp).
inline PairConstants contact_constants(const ContactLaw& law, double tsuji_alpha, double gamma_n_per_m_s,
                                       double effective_radius_m, double effective_mass_kg) noexcept {
  if (law.damping == DampingMode::restitution)
    return {effective_radius_m, tsuji_alpha * std::sqrt(effective_mass_kg * law.normal_stiffness_Pa), 0};
  return {effective_radius_m, 0, effective_mass_kg * gamma_n_per_m_s};
}

// ---- cohesion ------------------------------------------------------------------------------------
// JKR is LAMMPS `pair granular ... jkr` (3D Hertzian JKR, applied to disks as the Hertz spring
// is), with its surface energy gamma = phi / 2 and the pair's Hertz modulus E* = 3 K_n / 4.

inline double hertz_modulus_Pa(const ContactLaw& law) noexcept { return 0.75 * law.normal_stiffness_Pa; }

// Pull-off force F_c of a contact: DMT 2 pi phi R_eff (Eq. 3); JKR 3 pi gamma R_eff = 1.5 pi phi
// R_eff, the largest pull the contact withstands before it breaks.
template <CohesionModel kCohesion>
[[gnu::always_inline]] inline double pull_off_force(const ContactLaw& law, double effective_radius_m) noexcept {
  if constexpr (kCohesion == CohesionModel::dmt)
    return 2.0 * std::numbers::pi * law.work_of_adhesion_N_per_m * effective_radius_m;
  else
    return 1.5 * std::numbers::pi * law.work_of_adhesion_N_per_m * effective_radius_m;
}
inline double pull_off_force(const ContactLaw& law, double effective_radius_m) noexcept {
  return law.cohesion == CohesionModel::dmt ? pull_off_force<CohesionModel::dmt>(law, effective_radius_m)
                                            : pull_off_force<CohesionModel::jkr>(law, effective_radius_m);
}

// The granular Bond number of a disk of radius R (sphere mass m = (4/3) pi rho R^3) whose
// contacts' R_eff sum to `effective_radius_sum_m`: sum F_c / (m g). F_c = c phi R_eff in both
// models, so Bo = 3 c phi sum R_eff / (4 pi rho R^3 g), written with 3 c / (2 pi) as the exact
// constant it is (DMT 3, JKR 9/4); tests/test_contact.cpp holds it to pull_off_force.
inline double bond_number(const ContactLaw& law, double effective_radius_sum_m, double radius_m, double density_kg_m3,
                          double gravity_m_per_s2) noexcept {
  const double factor = law.cohesion == CohesionModel::dmt ? 3.0 : 2.25;
  return factor * law.work_of_adhesion_N_per_m * effective_radius_sum_m /
         (2.0 * density_kg_m3 * radius_m * radius_m * radius_m * gravity_m_per_s2);
}

// JKR: how far beyond touching (R_i + R_j) a closed contact holds, -delta at the pull-off,
// (3 pi^2 gamma^2 R_eff / (16 E*^2))^(1/3) (where the JKR force is at its minimum, -F_c).
inline double jkr_pull_off_distance_m(const ContactLaw& law, double effective_radius_m) noexcept {
  const double gamma = 0.5 * law.work_of_adhesion_N_per_m, e_star = hertz_modulus_Pa(law);
  return std::cbrt(3.0 * std::numbers::pi * std::numbers::pi * gamma * gamma * effective_radius_m /
                   (16.0 * e_star * e_star));
}

// JKR contact radius at overlap delta (negative while a closed contact is stretched), the stable
// root of delta = a^2/R - 2 sqrt(pi gamma a / E*), in LAMMPS' closed form.
[[gnu::always_inline]] inline double jkr_contact_radius_m(const ContactLaw& law, double effective_radius_m,
                                                          double overlap_m) noexcept {
  const double gamma = 0.5 * law.work_of_adhesion_N_per_m, e = hertz_modulus_Pa(law);
  const double pi = std::numbers::pi, r2 = effective_radius_m * effective_radius_m;
  const double d = overlap_m * effective_radius_m, d2 = d * d;
  const double t0 = gamma * gamma * r2 * r2 * e;
  const double t1 = 27.0 * pi * pi * t0;
  const double t2 = 8.0 * d * d2 * e * e * e;
  const double t3 = 4.0 * d2 * e;
  const double t4 = std::cbrt(t1 + t2 + 3.0 * std::numbers::sqrt3 * pi * std::sqrt(std::fmax(0.0, t0 * (t1 + 2.0 * t2))));
  const double t5 = t3 / t4 + t4 / e;
  const double t6 = std::sqrt(std::fmax(0.0, 2.0 * d + t5));
  const double t7 = std::fmax(0.0, 4.0 * d - t5 + 6.0 * std::sqrt(6.0) * gamma * pi * r2 / (e * t6));
  return (t6 + std::sqrt(t7)) / std::sqrt(6.0);
}

// How far apart (centre distance; disk-wall: centre to closest point) two bodies of radius sum
// R_i + R_j (wall: R_i) may be and still interact: where the neighbour list must reach.
inline double contact_reach_m(const ContactLaw& law, double radius_sum_m, double effective_radius_m) noexcept {
  return law.cohesion == CohesionModel::jkr ? radius_sum_m + jkr_pull_off_distance_m(law, effective_radius_m)
                                            : radius_sum_m;
}

// ---- per-contact state -------------------------------------------------------------------------

// What a contact carries from step to step, zeroed when it opens, so that a new contact starts
// with no history. 2D: the springs are scalar lengths along t (Eq. 4).
struct ContactState {
  double tangential_spring_m = 0;
  double rolling_spring_m = 0;  // rolling sds: the rolling displacement
  double closed = 0;            // JKR: 1 once the contact has closed; it then holds to its pull-off distance
};

// The state's fields, one column each wherever contacts are stored (the lists, the pair block,
// the carry across a rebuild, checkpoints): the storage is written once over this list. A field
// odd under exchange changes sign when a contact's i and j swap (the rolling spring follows
// omega_i - omega_j; the tangential one is the same in either order, see Simulation::rebuild).
struct StateField {
  double ContactState::* member;
  bool odd_under_exchange;
};
inline constexpr std::array<StateField, 3> kStateFields{{{&ContactState::tangential_spring_m, false},
                                                          {&ContactState::rolling_spring_m, true},
                                                          {&ContactState::closed, false}}};
inline constexpr std::size_t kStateFieldCount = kStateFields.size();
inline constexpr std::size_t kClosedField = 2;  // the JKR touch test reads it
static_assert(kStateFields[kClosedField].member == &ContactState::closed);

template <CohesionModel kCohesion, RollingModel kRolling>
inline constexpr unsigned kStoredFields = stored_fields_of(kCohesion, kRolling);
// Calls f.template operator()<kStored>() with the law's stored fields: what the fills and the
// scatter are compiled for.
template <typename F>
inline void with_stored_fields(const ContactLaw& law, F&& f) {
  with_state_kind(law, [&]<CohesionModel kC, RollingModel kR>() { f.template operator()<kStoredFields<kC, kR>>(); });
}
inline unsigned stored_fields(const ContactLaw& law) noexcept {
  unsigned stored = 0;
  with_stored_fields(law, [&]<unsigned kStored>() { stored = kStored; });
  return stored;
}

// Calls f(std::integral_constant<std::size_t, field>) for every field in `kStored`.
template <unsigned kStored, typename F>
[[gnu::always_inline]] inline void for_each_stored_field(F&& f) {
  [&]<std::size_t... kField>(std::index_sequence<kField...>) {
    (
        [&] {
          if constexpr ((kStored >> kField & 1u) != 0) f(std::integral_constant<std::size_t, kField>{});
        }(),
        ...);
  }(std::make_index_sequence<kStateFieldCount>{});
}

// ---- when a contact exists -------------------------------------------------------------------
// The AVX-512 fills (pair_block.cpp) transcribe these four functions in intrinsics; a change
// here must be made there too, and tests/test_pair_block.cpp fails until both agree bit for bit.

// Two disks touch when |r_i - r_j| < R_i + R_j, from the squared distance (no square root
// spent on the open pairs of the list). A law that stores the `closed` field (kHolds) keeps a
// closed contact while |r_i - r_j| < its reach (contact_reach_m: JKR's pull-off distance
// beyond R_i + R_j): hysteresis.
template <unsigned kStored>
inline constexpr bool kHolds = (kStored >> kClosedField & 1u) != 0;
inline bool holds_beyond_touching(const ContactLaw& law) noexcept { return (stored_fields(law) >> kClosedField & 1u) != 0; }

template <bool kHold>
inline bool pairs_touch(double dist_sq_m2, double radius_sum_m, double reach_m, double closed) noexcept {
  if constexpr (!kHold) {
    return dist_sq_m2 < radius_sum_m * radius_sum_m;
  } else {
    const double limit = closed != 0 ? reach_m : radius_sum_m;
    return dist_sq_m2 < limit * limit;
  }
}
inline bool pairs_touch(const ContactLaw& law, double dist_sq_m2, double radius_sum_m, double reach_m,
                        double closed) noexcept {
  return holds_beyond_touching(law) ? pairs_touch<true>(dist_sq_m2, radius_sum_m, reach_m, closed)
                                    : pairs_touch<false>(dist_sq_m2, radius_sum_m, reach_m, closed);
}

// A disk touches a wall when the distance to the segment's closest point is below R (a closed
// contact of a law that holds: below its reach), and that point counts for the segment
// (`counted`: not an end vertex it does not own). Written as the overlap R - dist > 0 that the
// law sees.
template <bool kHold>
inline bool disk_touches_wall(bool counted, double dist_sq_m2, double radius_m, double reach_m, double closed) noexcept {
  if constexpr (!kHold)
    return counted && std::sqrt(dist_sq_m2) < radius_m;
  else
    return counted && std::sqrt(dist_sq_m2) < (closed != 0 ? reach_m : radius_m);
}

// A state field after the list's touching test: kept while the contact touches, forgotten
// (zero) once it opens, so that a new contact starts with no history.
inline double state_after_touch_test(bool touching, double state) noexcept { return touching ? state : 0.0; }

// The centre (px, py) minus the closest point of the segment from a along e = b - a,
// |e|^2 = length_sq; `counted` false when that point is an end vertex the segment does not own
// (a vertex shared by two segments belongs to one, so a disk at a convex corner feels one contact).
struct WallOffset {
  bool counted;
  double dx_m, dy_m;
};
inline WallOffset wall_offset(double ax, double ay, double ex, double ey, double length_sq, bool owns_a, bool owns_b,
                              double px, double py) noexcept {
  const double t_line = ((px - ax) * ex + (py - ay) * ey) / length_sq;
  const bool before = t_line <= 0.0, after = t_line >= 1.0;
  const double t = before ? 0.0 : after ? 1.0 : t_line;
  return {before ? owns_a : after ? owns_b : true, px - (ax + t * ex), py - (ay + t * ey)};
}

// ---- kinematics --------------------------------------------------------------------------------

// One touching contact's geometry and relative motion. Disk-disk: separation d = r_i - r_j,
// relative velocity v_i - v_j. Disk-wall: d = centre minus closest point, the wall a partner of
// zero radius and speed.
struct ContactGeometry {
  double dx_m, dy_m, dist_sq_m2, radius_sum_m;  // d, |d|^2, R_i + R_j (wall: R_i)
  double radius_i_m, radius_j_m;                // wall: R_j = 0
  double rvx_m_per_s, rvy_m_per_s;              // v_i - v_j
  double omega_i_rad_per_s, omega_j_rad_per_s;
};

struct ContactKinematics {
  double overlap_m;           // delta = R_i + R_j - |d| > 0
  double nx, ny;              // unit normal from j to i
  double arm_i_m, arm_j_m;    // lever arms from the centres to the contact point
  double normal_speed_m_per_s;      // (v_i - v_j) . n, positive when separating
  double tangential_speed_m_per_s;  // contact-point relative velocity . t, t = z x n, rotation included
  double relative_spin_rad_per_s;   // omega_i - omega_j (the rolling resistance's)
};

[[gnu::always_inline]] inline ContactKinematics contact_kinematics(const ContactGeometry& g) noexcept {
  const double dist = std::sqrt(g.dist_sq_m2);
  const double overlap = g.radius_sum_m - dist;
  const double inv = 1.0 / dist;
  const double nx = g.dx_m * inv, ny = g.dy_m * inv;
  const double tx = -ny, ty = nx;
  // The contact point sits at R - delta/2 from each centre (LAMMPS gran/hertz/history).
  const double arm_i = g.radius_i_m - 0.5 * overlap, arm_j = g.radius_j_m - 0.5 * overlap;
  return {overlap,
          nx,
          ny,
          arm_i,
          arm_j,
          g.rvx_m_per_s * nx + g.rvy_m_per_s * ny,
          g.rvx_m_per_s * tx + g.rvy_m_per_s * ty - (g.omega_i_rad_per_s * arm_i + g.omega_j_rad_per_s * arm_j),
          g.omega_i_rad_per_s - g.omega_j_rad_per_s};
}

// ---- forces ------------------------------------------------------------------------------------

struct ContactForce {
  double normal_N;      // along n (from j to i), positive = repulsive, on i
  double tangential_N;  // along t, on i
  // Rolling resistance's torques (z) on i and on j (its opposite); both zero without it, so
  // that contact_outcome only subtracts a zero there, which leaves every bit as it was.
  double rolling_torque_i_N_m = 0, rolling_torque_j_N_m = 0;
};

// Where the friction cap binds, LAMMPS rescales the spring so that spring + dashpot equal the
// cap: s = numerator / stiffness (capped_spring). Kept apart because that division is needed
// only where the cap binds (a cohesive pile, whose cap includes F_c, has hardly any such
// contact) and the pair loop's lanes wait on the divider.
struct SpringRescale {
  bool capped;
  double numerator_N;        // -(capped force + tangential dashpot force)
  double stiffness_N_per_m;  // k_t
};

[[gnu::always_inline]] inline double capped_spring(const SpringRescale& r) noexcept { return r.numerator_N / r.stiffness_N_per_m; }

// Advances the springs by one step of length dt_s, up to the tangential cap's rescale, which
// `rescale` describes. The law's choices are template arguments (LawKind) so that the hot loop
// has no branch on them.
template <typename Kind>
[[gnu::always_inline]] inline ContactForce contact_force_before_rescale(const ContactLaw& law, const PairConstants& pair,
                                                 const ContactKinematics& k, ContactState& state, double dt_s,
                                                 SpringRescale& rescale) noexcept {
  const double overlap = k.overlap_m, vn = k.normal_speed_m_per_s, vt = k.tangential_speed_m_per_s;
  const double pull_off = pull_off_force<Kind::kCohesion>(law, pair.effective_radius_m);
  // a: the contact radius; elastic: the normal force but for damping (LAMMPS' Fne); cap_base:
  // the critical force of the friction caps (LAMMPS' Fncrit, |Fne + 2 F_c| for a cohesive law).
  double a, elastic, cap_base;
  if constexpr (Kind::kCohesion == CohesionModel::dmt) {
    a = std::sqrt(pair.effective_radius_m * overlap);
    elastic = law.normal_stiffness_Pa * a * overlap;  // K_n a delta; F_c is taken off below
  } else {
    a = jkr_contact_radius_m(law, pair.effective_radius_m, overlap);
    // 4 E* a^3 / (3 R_eff) - 4 sqrt(pi gamma E* a^3), gamma = phi / 2 (K_n = 4 E* / 3)
    const double a2 = a * a;
    elastic = law.normal_stiffness_Pa * a * a2 / pair.effective_radius_m -
              2.0 * std::numbers::pi * a2 *
                  std::sqrt(2.0 * law.work_of_adhesion_N_per_m * hertz_modulus_Pa(law) / (std::numbers::pi * a));
    state.closed = 1.0;
  }
  const double eta_n = Kind::kDamping == DampingMode::restitution ? pair.tsuji_damping * std::sqrt(a) : pair.hertz_damping * a;
  double normal;
  if constexpr (Kind::kCohesion == CohesionModel::dmt) {
    normal = elastic - eta_n * vn - pull_off;
    cap_base = Kind::kCap == FrictionCap::elastic_plus_cohesive ? elastic + pull_off : std::fabs(normal);
  } else {
    normal = elastic - eta_n * vn;
    cap_base = Kind::kCap == FrictionCap::elastic_plus_cohesive ? std::fabs(elastic + 2.0 * pull_off) : std::fabs(normal);
  }

  // In 2D the tangent plane is one line: projecting s onto the new tangent keeps it whole.
  double& spring = state.tangential_spring_m;
  spring += vt * dt_s;
  const double k_t = law.tangential_stiffness_Pa * a;
  const double eta_t = 0.5 * eta_n;  // gamma_t = gamma_n / 2
  double tangential = -(k_t * spring + eta_t * vt);

  const double limit = law.friction * cap_base;
  // Written as selects, not branches, so the pair loop vectorises.
  const bool capped = std::fabs(tangential) > limit;
  const double scaled = std::copysign(limit, tangential);
  rescale = {capped, -(scaled + eta_t * vt), k_t};
  tangential = capped ? scaled : tangential;

  double rolling_torque_i = 0, rolling_torque_j = 0;
  if constexpr (Kind::kRolling == RollingModel::sds) {
    // LAMMPS rolling sds in 2D: the rolling velocity R_eff (omega_i - omega_j) along t, a spring
    // and dashpot on it capped at mu_roll times the same critical force, the spring rescaled to
    // the cap as the tangential one (a spring at exactly zero gives no force instead), torque
    // R_eff n x F_r on i.
    const double v_roll = pair.effective_radius_m * k.relative_spin_rad_per_s;
    double& roll = state.rolling_spring_m;
    roll += v_roll * dt_s;
    const double trial = -(law.rolling_stiffness_N_per_m * roll + law.rolling_damping_N_s_per_m * v_roll);
    const double roll_limit = law.rolling_friction * cap_base;
    const bool roll_capped = std::fabs(trial) > roll_limit;
    const double roll_scaled = roll != 0 ? std::copysign(roll_limit, trial) : 0.0;
    roll = roll_capped && roll != 0 ? -(roll_scaled + law.rolling_damping_N_s_per_m * v_roll) / law.rolling_stiffness_N_per_m
                                    : roll;
    rolling_torque_i = pair.effective_radius_m * (roll_capped ? roll_scaled : trial);
    rolling_torque_j = -rolling_torque_i;
  }
  return {normal, tangential, rolling_torque_i, rolling_torque_j};
}

// What a contact does to its two bodies: force on i (j gets its opposite), torques lost by i
// and by j (lever arm x tangential force; torque on i: (R_i - delta/2)(-n) x F_t, and the
// rolling torque).
struct ContactOutcome {
  double force_x_N, force_y_N;
  double torque_i_N_m, torque_j_N_m;
};

[[gnu::always_inline]] inline ContactOutcome contact_outcome(const ContactKinematics& k, const ContactForce& f) noexcept {
  const double tx = -k.ny, ty = k.nx;
  return {f.normal_N * k.nx + f.tangential_N * tx, f.normal_N * k.ny + f.tangential_N * ty,
          k.arm_i_m * f.tangential_N - f.rolling_torque_i_N_m, k.arm_j_m * f.tangential_N - f.rolling_torque_j_N_m};
}

// The whole law for one contact: contact_force_before_rescale with the rescale applied.
template <typename Kind>
inline ContactForce contact_force(const ContactLaw& law, const PairConstants& pair, const ContactKinematics& k,
                                  ContactState& state, double dt_s) noexcept {
  SpringRescale rescale;
  const ContactForce f = contact_force_before_rescale<Kind>(law, pair, k, state, dt_s, rescale);
  if (rescale.capped) state.tangential_spring_m = capped_spring(rescale);
  return f;
}

// The same law with its choices taken from `law` at run time.
inline ContactForce contact_force(const ContactLaw& law, const PairConstants& pair, const ContactKinematics& k,
                                  ContactState& state, double dt_s) noexcept {
  ContactForce f{};
  with_law_kind(law, [&]<typename Kind>() { f = contact_force<Kind>(law, pair, k, state, dt_s); });
  return f;
}

// A contact of given overlap and normal/tangential speeds, no geometry (tests, calibration).
inline ContactKinematics head_on(double overlap_m, double normal_speed_m_per_s, double tangential_speed_m_per_s) noexcept {
  return {overlap_m, 0.0, 1.0, 0.0, 0.0, normal_speed_m_per_s, tangential_speed_m_per_s, 0.0};
}

}  // namespace clogmap::engine
