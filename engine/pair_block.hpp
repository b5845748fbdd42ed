// The contact law over a block of touching pairs, evaluated in vector lanes. The pair loop
// gathers only the pairs in contact into a block (a quarter to a half of the Verlet list is
// open at any step), so every lane does useful work; the block is small enough to stay in L1.
// Only data moves here; the physics is contact.hpp's. Vector sqrt and division are exactly
// rounded and FMA contraction is off, so every instruction-set path gives the bits of a plain
// scalar loop.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/contact.hpp"
#include "engine/huge_pages.hpp"
#include "engine/instruction_set.hpp"

namespace clogmap::engine {

struct PairBlock {
  static constexpr std::size_t kCapacity = 128;  // a multiple of 8: the AVX-512 passes store whole vectors
  std::size_t count = 0;
  // Inputs, one lane per touching pair: ContactGeometry (separation i - j, its square, the
  // radius sum, radii, relative velocity v_i - v_j, spins), the pair's constants (R_eff and the
  // mode's damping constant, from the list's rebuild), its ContactState (the tangential spring).
  alignas(64) double dx[kCapacity], dy[kCapacity], dist_sq[kCapacity], radius_sum[kCapacity];
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity];
  alignas(64) double effective_radius[kCapacity], damping[kCapacity];
  alignas(64) double rvx[kCapacity], rvy[kCapacity], omega_i[kCapacity], omega_j[kCapacity];
  alignas(64) double spring[kCapacity];
  // Outputs: force on i, torque lost by i and by j (arm x tangential force), overlap.
  alignas(64) double force_x[kCapacity], force_y[kCapacity], torque_i[kCapacity], torque_j[kCapacity];
  alignas(64) double overlap[kCapacity];
  // The evaluation's scratch: the friction cap's spring rescale (SpringRescale), lane by lane.
  alignas(64) double capped[kCapacity], rescale_numerator[kCapacity], rescale_stiffness[kCapacity];
  alignas(64) std::uint32_t pair[kCapacity];  // index in the pair list
  alignas(64) std::uint32_t disk_i[kCapacity], disk_j[kCapacity];  // the disks (wall lanes: j = 0)
};

// A list's per-entry constants (PairConstants) as one array each, so that the fills load eight
// entries' at a time with the entries' other arrays rather than gather them. `damping` holds
// the run's mode's damping constant (PairConstants::tsuji_damping or hertz_damping).
struct ConstantColumns {
  HugePageVector<double> effective_radius, damping;
  void push_back(const PairConstants& c, DampingMode mode) {
    effective_radius.push_back(c.effective_radius_m);
    damping.push_back(mode == DampingMode::restitution ? c.tsuji_damping : c.hertz_damping);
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
  double* spring;  // ContactState per entry; the filter forgets the open entries'
};

// Fills the block with the touching pairs among list entries [begin, end), at most kCapacity:
// every lane's inputs, in list order; the open ones' state forgotten (state_after_touch_test).
void fill_pair_block(InstructionSet set, const PairSources& sources, std::size_t begin, std::size_t end,
                     PairBlock& block);

// Where a block of wall contacts comes from: the disks' arrays and the wall list, whose entries
// carry their segment (a, b - a, |b - a|^2, and which end vertices it owns: bit 0 a, bit 1 b).
// A wall contact fills a lane as a pair with a disk of zero radius, mass and speed at the
// segment's closest point, with the entry's constants (R_eff = R_i, damping of m_i).
struct WallSources {
  const double *x, *y, *vx, *vy, *omega, *radius;
  const std::uint32_t* disk;
  const double *ax, *ay, *ex, *ey, *length_sq;
  const std::uint32_t* owns;
  ConstantsView constants;
  double* spring;
};

// As fill_pair_block, for wall entries [begin, end).
void fill_wall_block(InstructionSet set, const WallSources& sources, std::size_t begin, std::size_t end,
                     PairBlock& block);

// Evaluates lanes [0, block.count) with `law`: outputs written, `spring` advanced.
void evaluate_pair_block(InstructionSet set, const ContactLaw& law, double dt_s, PairBlock& block);

}  // namespace clogmap::engine
