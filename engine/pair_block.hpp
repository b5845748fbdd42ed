// The contact law over a block of touching pairs, evaluated in vector lanes. The pair loop
// gathers only the pairs in contact into a block (a quarter to a half of the Verlet list is
// open at any step), so every lane does useful work; the block is small enough to stay in L1.
// Vector sqrt and division are exactly rounded and FMA contraction is off, so every clone gives
// the bits of a plain scalar loop.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/contact.hpp"
#include "engine/huge_pages.hpp"

namespace clogmap::engine {

struct PairBlock {
  static constexpr std::size_t kCapacity = 128;  // a multiple of 8: the AVX-512 passes store whole vectors
  std::size_t count = 0;
  // Inputs, one lane per touching pair: separation i - j, its square and the radius sum,
  // radii, the pair's constants (R_eff and damping from the list's rebuild, F_c formed by the
  // fill), relative velocity v_i - v_j, spins, tangential spring.
  alignas(64) double dx[kCapacity], dy[kCapacity], dist_sq[kCapacity], radius_sum[kCapacity];
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity];
  alignas(64) double effective_radius[kCapacity], cohesion[kCapacity], damping[kCapacity];
  alignas(64) double rvx[kCapacity], rvy[kCapacity], omega_i[kCapacity], omega_j[kCapacity];
  alignas(64) double history[kCapacity];
  // Outputs: force on i, torque lost by i and by j (arm x tangential force), overlap.
  alignas(64) double force_x[kCapacity], force_y[kCapacity], torque_i[kCapacity], torque_j[kCapacity];
  alignas(64) double overlap[kCapacity];
  // The evaluation's scratch: the friction cap's spring rescale (SpringRescale), lane by lane.
  alignas(64) double capped[kCapacity], rescale_numerator[kCapacity], rescale_stiffness[kCapacity];
  alignas(64) std::uint32_t pair[kCapacity];  // index in the pair list
  alignas(64) std::uint32_t disk_i[kCapacity], disk_j[kCapacity];  // the disks (wall lanes: j = 0)
};

// A list's per-entry constants (PairConstants but F_c, which the fills form from R_eff) as one
// array each, so that the fills load eight entries' at a time with the entries' other arrays
// rather than gather them.
struct ConstantColumns {
  HugePageVector<double> effective_radius, damping;
  void push_back(double effective_radius_m, double damping_coefficient) {
    effective_radius.push_back(effective_radius_m);
    damping.push_back(damping_coefficient);
  }
  void clear() {
    effective_radius.clear();
    damping.clear();
  }
  void reserve(std::size_t n) {
    effective_radius.reserve(n);
    damping.reserve(n);
  }
};

struct ConstantsView {
  const double *effective_radius, *damping;
  ConstantsView(const ConstantColumns& c)  // NOLINT: a view converts implicitly
      : effective_radius(c.effective_radius.data()), damping(c.damping.data()) {}
};

// Where a block's inputs come from: the disks' arrays and the pair list.
struct PairSources {
  const double *x, *y, *vx, *vy, *omega, *radius;
  const std::uint32_t *pair_i, *pair_j;
  const double* radius_sum;  // per pair, R_i + R_j
  ConstantsView constants;
  double cohesion_per_radius_N_per_m;  // F_c = this x R_eff (cohesion_per_radius)
  double* history;  // the filter forgets the springs of open pairs
};

// Fills the block with the touching pairs among list entries [begin, end), at most kCapacity:
// every lane's inputs, in list order; sets the history of the open ones to zero.
void fill_pair_block(const PairSources& sources, std::size_t begin, std::size_t end, PairBlock& block);

// Where a block of wall contacts comes from: the disks' arrays and the wall list, whose entries
// carry their segment (a, b - a, |b - a|^2, and which end vertices it owns: bit 0 a, bit 1 b).
// A wall contact fills a lane as a pair with a disk of zero radius, mass and speed at the
// segment's closest point, with the entry's constants (R_eff = R_i, F_c, damping of m_i).
struct WallSources {
  const double *x, *y, *vx, *vy, *omega, *radius;
  const std::uint32_t* disk;
  const double *ax, *ay, *ex, *ey, *length_sq;
  const std::uint32_t* owns;
  ConstantsView constants;
  double cohesion_per_radius_N_per_m;
  double* history;
};

// As fill_pair_block, for wall entries [begin, end).
void fill_wall_block(const WallSources& sources, std::size_t begin, std::size_t end, PairBlock& block);

// Evaluates lanes [0, block.count): outputs written, `history` advanced.
void evaluate_pair_block(const ContactLaw& law, double dt_s, PairBlock& block);

namespace detail {
// The two ways fill_pair_block works, for the test that they agree bit for bit: AVX-512
// gathers and compress (used where the CPU has AVX-512 F and VL), and plain scalar code.
void fill_pair_block_scalar(const PairSources& sources, std::size_t begin, std::size_t end, PairBlock& block);
void fill_pair_block_avx512(const PairSources& sources, std::size_t begin, std::size_t end, PairBlock& block);
void fill_wall_block_scalar(const WallSources& sources, std::size_t begin, std::size_t end, PairBlock& block);
void fill_wall_block_avx512(const WallSources& sources, std::size_t begin, std::size_t end, PairBlock& block);
bool cpu_has_avx512();
}  // namespace detail

}  // namespace clogmap::engine
