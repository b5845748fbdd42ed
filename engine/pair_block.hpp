// The contact law over a block of touching pairs, evaluated in vector lanes. The pair loop
// gathers only the pairs in contact into a block (a quarter to a half of the Verlet list is
// open at any step), so every lane does useful work; the block is small enough to stay in L1.
// Vector sqrt and division are exactly rounded and FMA contraction is off, so every clone gives
// the bits of a plain scalar loop.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/contact.hpp"

namespace clogmap::engine {

struct PairBlock {
  static constexpr std::size_t kCapacity = 128;
  std::size_t count = 0;
  // Inputs, one lane per touching pair: separation i - j, its square and the radius sum,
  // radii, the pair's constants (formed at the list's rebuild), relative velocity v_i - v_j,
  // spins, tangential spring.
  alignas(64) double dx[kCapacity], dy[kCapacity], dist_sq[kCapacity], radius_sum[kCapacity];
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity];
  alignas(64) double effective_radius[kCapacity], cohesion[kCapacity], damping[kCapacity];
  alignas(64) double rvx[kCapacity], rvy[kCapacity], omega_i[kCapacity], omega_j[kCapacity];
  alignas(64) double history[kCapacity];
  // Outputs: force on i, torque lost by i and by j (arm x tangential force), overlap.
  alignas(64) double force_x[kCapacity], force_y[kCapacity], torque_i[kCapacity], torque_j[kCapacity];
  alignas(64) double overlap[kCapacity];
  std::uint32_t pair[kCapacity];  // index in the pair list
};

// Evaluates lanes [0, block.count): outputs written, `history` advanced.
void evaluate_pair_block(const ContactLaw& law, double dt_s, PairBlock& block);

}  // namespace clogmap::engine
