// The contact law over a block of touching pairs, evaluated in vector lanes. The pair loop
// gathers only the pairs in contact into a block (a quarter to over half of the Verlet list is
// open at any step), so every lane does useful work; the block is small enough to stay in L1.
// Only data moves here; the physics is contact.hpp's. Vector sqrt and division are exactly
// rounded and FMA contraction is off, so every instruction-set path gives the bits of a plain
// scalar loop.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "engine/contact.hpp"
#include "engine/huge_pages.hpp"
#include "engine/instruction_set.hpp"

namespace clogmap::engine {

struct PairBlock {
  static constexpr std::size_t kCapacity = 128;  // a multiple of 8: the AVX-512 passes store whole vectors
  std::size_t count = 0;
  // Inputs, one lane per touching pair: ContactGeometry (separation i - j, radii (wall: R_j =
  // 0), relative velocity v_i - v_j, spins; the lane forms |d|^2 and R_i + R_j with the touch
  // test's own operations, the same bits, rather than have the pack store two more columns),
  // the pair's constants (R_eff and the mode's damping constant, from the list's rebuild), its
  // ContactState (state[f]: field f of kStateFields; only the law's stored fields are loaded and
  // advanced).
  alignas(64) double dx[kCapacity], dy[kCapacity];
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity];
  alignas(64) double effective_radius[kCapacity], damping[kCapacity];
  alignas(64) double rvx[kCapacity], rvy[kCapacity], omega_i[kCapacity], omega_j[kCapacity];
  alignas(64) double state[kStateFieldCount][kCapacity];
  // Outputs: force on i, torque lost by i and by j (arm x tangential force), overlap.
  alignas(64) double force_x[kCapacity], force_y[kCapacity], torque_i[kCapacity], torque_j[kCapacity];
  alignas(64) double overlap[kCapacity];
  // The evaluation's scratch: the friction cap's spring rescale (SpringRescale), lane by lane.
  alignas(64) double capped[kCapacity], rescale_numerator[kCapacity], rescale_stiffness[kCapacity];
  alignas(64) std::uint32_t pair[kCapacity];  // index in the pair list
  // The disks. A wall lane has no disk j: kNoDisk there, never an index to scatter to.
  alignas(64) std::uint32_t disk_i[kCapacity], disk_j[kCapacity];
  static constexpr std::uint32_t kNoDisk = 0xffffffffu;
};

// A list's per-entry constants (PairConstants) as one array each, so that the packs load eight
// entries' at a time with the entries' other arrays rather than gather them. `damping` holds
// the run's mode's damping constant (PairConstants::tsuji_damping or hertz_damping); `reach`
// where a closed contact breaks (contact_reach_m), only for a law that holds its contacts
// beyond touching (holds_beyond_touching; else empty).
struct ConstantColumns {
  HugePageVector<double> effective_radius, damping, reach;
  // An entry of radius sum R_i + R_j (wall: R_i) under `law`.
  void push_back(const ContactLaw& law, const PairConstants& c, double radius_sum_m) {
    effective_radius.push_back(c.effective_radius_m);
    damping.push_back(law.damping == DampingMode::restitution ? c.tsuji_damping : c.hertz_damping);
    if (holds_beyond_touching(law)) reach.push_back(contact_reach_m(law, radius_sum_m, c.effective_radius_m));
  }
  void clear() {
    effective_radius.clear();
    damping.clear();
    reach.clear();
  }
  void reserve(std::size_t n) {
    effective_radius.reserve(n);
    damping.reserve(n);
    reach.reserve(n);
  }
};

struct ConstantsView {
  const double *effective_radius, *damping, *reach;
  ConstantsView(const ConstantColumns& c)  // NOLINT: a view converts implicitly
      : effective_radius(c.effective_radius.data()), damping(c.damping.data()), reach(c.reach.data()) {}
};

// A list's per-entry ContactState, one column per field of kStateFields; the fields the law
// does not store (stored_fields) stay empty. Everything that stores, carries, checkpoints or
// scatters contact state goes through this list of columns.
struct StateColumns {
  std::array<HugePageVector<double>, kStateFieldCount> field;
  unsigned stored = 1;
  void push_back(const ContactState& s) {
    for (std::size_t f = 0; f < kStateFieldCount; ++f)
      if ((stored >> f & 1u) != 0) field[f].push_back(s.*kStateFields[f].member);
  }
  ContactState at(std::size_t k) const {
    ContactState s;
    for (std::size_t f = 0; f < kStateFieldCount; ++f)
      if ((stored >> f & 1u) != 0) s.*kStateFields[f].member = field[f][k];
    return s;
  }
  bool zero(std::size_t k) const {
    for (std::size_t f = 0; f < kStateFieldCount; ++f)
      if ((stored >> f & 1u) != 0 && field[f][k] != 0.0) return false;
    return true;
  }
  void clear() {
    for (auto& column : field) column.clear();
  }
  void reserve(std::size_t n) {
    for (std::size_t f = 0; f < kStateFieldCount; ++f)
      if ((stored >> f & 1u) != 0) field[f].reserve(n);
  }
};

struct StateView {
  std::array<double*, kStateFieldCount> field;
  StateView(StateColumns& c)  // NOLINT: a view converts implicitly
      : field{c.field[0].data(), c.field[1].data(), c.field[2].data()} {}
  explicit StateView(const std::array<double*, kStateFieldCount>& columns) : field(columns) {}
};
static_assert(kStateFieldCount == 3, "StateView lists every column");

// Where a block's inputs come from: the disks' arrays and the pair list.
struct PairSources {
  const double *x, *y, *vx, *vy, *omega, *radius;
  std::size_t disks;  // the disks' arrays' length
  const std::uint32_t *pair_i, *pair_j;
  const double* radius_sum;  // per pair, R_i + R_j
  const double *radius_i, *radius_j;  // per pair, R_i and R_j: loaded as they lie, not gathered
  ConstantsView constants;
  StateView state;  // ContactState per entry; the filter forgets the open entries'
};

// Packs the block with the touching pairs among list entries [begin, end), at most kCapacity,
// by `law`'s touch test: every lane's inputs, in list order; the open ones' state forgotten
// (state_after_touch_test).
void pack_pair_block(InstructionSet set, const ContactLaw& law, const PairSources& sources, std::size_t begin,
                     std::size_t end, PairBlock& block);

// Where a block of wall contacts comes from: the disks' arrays and the wall list, whose entries
// carry their segment (a, b - a, |b - a|^2, and which end vertices it owns: bit 0 a, bit 1 b).
// A wall contact takes a lane as a pair with a disk of zero radius, mass and speed at the
// segment's closest point, with the entry's constants (R_eff = R_i, damping of m_i).
struct WallSources {
  const double *x, *y, *vx, *vy, *omega, *radius;
  const std::uint32_t* disk;
  const double *ax, *ay, *ex, *ey, *length_sq;
  const std::uint32_t* owns;
  ConstantsView constants;
  StateView state;
};

// As pack_pair_block, for wall entries [begin, end).
void pack_wall_block(InstructionSet set, const ContactLaw& law, const WallSources& sources, std::size_t begin,
                     std::size_t end, PairBlock& block);

// Evaluates lanes [0, block.count) with `law`: outputs written, `state` advanced.
void evaluate_pair_block(InstructionSet set, const ContactLaw& law, double dt_s, PairBlock& block);

// Writes lane l's stored state fields back to entry k of `to` (the scatter, in its loop over the lanes).
template <unsigned kStored>
[[gnu::always_inline]] inline void store_lane_state(const PairBlock& b, std::size_t l, const StateView& to,
                                                    std::size_t k) {
  for_each_stored_field<kStored>([&](auto field) { to.field[field][k] = b.state[field][l]; });
}

}  // namespace clogmap::engine
