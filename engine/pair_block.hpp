// The contact law over a block of touching pairs, evaluated in vector lanes. The pair loop
// gathers only the pairs in contact into a block (a quarter to a half of the Verlet list is
// open at any step), so every lane does useful work; the block is small enough to stay in L1.
// Vector sqrt and division are exactly rounded and FMA contraction is off, so every clone gives
// the bits of a plain scalar loop.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/contact.hpp"
#include "engine/material.hpp"

namespace clogmap::engine {

// What the lanes need to form each pair's constants from its two disks.
struct PairBlockMaterial {
  ContactLaw law;
  double cohesion_per_radius_N_per_m;  // 2 pi phi: F_c = 2 pi phi R_eff
  double damping_factor;               // restitution: alpha(e) [-]; lammps_hertz_history: gamma_n [1/(m s)]
};

PairBlockMaterial pair_block_material(const DerivedMaterial& material);

// R_eff, F_c and the damping coefficient of disks (r_i, m_i) and (r_j, m_j): the bits of
// physics.md's definitions as material.cpp's damping_coefficient forms them.
template <DampingMode kDamping>
inline PairConstants pair_constants(const PairBlockMaterial& material, double r_i, double r_j, double m_i,
                                    double m_j) noexcept {
  const double r_eff = r_i * r_j / (r_i + r_j);
  const double m_eff = m_i * m_j / (m_i + m_j);
  const double damping = kDamping == DampingMode::restitution
                             ? material.damping_factor * std::sqrt(m_eff * material.law.normal_stiffness_Pa)
                             : m_eff * material.damping_factor;
  return {r_eff, material.cohesion_per_radius_N_per_m * r_eff, damping};
}

struct PairBlock {
  static constexpr std::size_t kCapacity = 128;
  std::size_t count = 0;
  // Inputs, one lane per touching pair: separation i - j, its square and the radius sum,
  // radii, masses, relative velocity v_i - v_j, spins, tangential spring.
  alignas(64) double dx[kCapacity], dy[kCapacity], dist_sq[kCapacity], radius_sum[kCapacity];
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity], mass_i[kCapacity], mass_j[kCapacity];
  alignas(64) double rvx[kCapacity], rvy[kCapacity], omega_i[kCapacity], omega_j[kCapacity];
  alignas(64) double history[kCapacity];
  // Outputs: force on i, torque lost by i and by j (arm x tangential force), overlap / R_eff.
  alignas(64) double force_x[kCapacity], force_y[kCapacity], torque_i[kCapacity], torque_j[kCapacity];
  alignas(64) double overlap_ratio[kCapacity];
  std::uint32_t pair[kCapacity];  // index in the pair list
};

// Evaluates lanes [0, block.count): outputs written, `history` advanced.
void evaluate_pair_block(const PairBlockMaterial& material, double dt_s, PairBlock& block);

}  // namespace clogmap::engine
