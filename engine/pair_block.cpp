#include "engine/pair_block.hpp"

#include <bit>
#include <cmath>
#include <utility>

#include <immintrin.h>


namespace clogmap::engine {

namespace {

// Lane l's geometry: |d|^2 and R_i + R_j as the pack's touch test and the list's rebuild form
// them (R_j = 0 at a wall, where R_i + 0 is R_i exactly).
[[gnu::always_inline]] inline ContactGeometry lane_geometry(const PairBlock& b, std::size_t l) {
  return {b.dx[l], b.dy[l], b.dx[l] * b.dx[l] + b.dy[l] * b.dy[l], b.radius_i[l] + b.radius_j[l], b.radius_i[l],
          b.radius_j[l], b.rvx[l], b.rvy[l], b.omega_i[l], b.omega_j[l]};
}

// Lane l: its inputs through contact.hpp's law, its outputs and state written back; 1 if the
// friction cap binds (its spring rescale then waits for the second pass), else 0. A function of
// its own so that the lane's structs are locals of an inlined body, not per-lane arrays of the
// `omp simd` loop (which would keep it from vectorising).
template <typename Kind>
[[gnu::always_inline]] inline double evaluate_lane(const ContactLaw& law, double dt_s, PairBlock& b, std::size_t l) {
  constexpr unsigned kStored = Kind::kStored;
  const ContactKinematics k = contact_kinematics(lane_geometry(b, l));
  // The column holds the mode's damping constant; the law reads only that one.
  const PairConstants constants{b.effective_radius[l], b.damping[l], b.damping[l]};
  ContactState state;
  for_each_stored_field<kStored>([&](auto field) { state.*kStateFields[field].member = b.state[field][l]; });
  SpringRescale rescale;
  const ContactForce f = contact_force_before_rescale<Kind>(law, constants, k, state, dt_s, rescale);
  for_each_stored_field<kStored>([&](auto field) { b.state[field][l] = state.*kStateFields[field].member; });
  // Flags as doubles: a byte array would set the loop's vector length to 64 lanes.
  b.capped[l] = rescale.capped ? 1.0 : 0.0;
  b.rescale_numerator[l] = rescale.numerator_N;
  b.rescale_stiffness[l] = rescale.stiffness_N_per_m;
  const ContactOutcome out = contact_outcome(k, f);
  b.force_x[l] = out.force_x_N;
  b.force_y[l] = out.force_y_N;
  b.torque_i[l] = out.torque_i_N_m;
  b.torque_j[l] = out.torque_j_N_m;
  b.overlap[l] = k.overlap_m;
  return b.capped[l];
}

template <typename Kind>
[[gnu::always_inline]] inline void evaluate(const ContactLaw& law, double dt_s, PairBlock& b) {
  const std::size_t count = b.count;
  double capped_lanes = 0;
#pragma omp simd reduction(+ : capped_lanes)
  for (std::size_t l = 0; l < count; ++l) capped_lanes += evaluate_lane<Kind>(law, dt_s, b, l);
  if (capped_lanes == 0) return;
  double* spring = b.state[0];  // kStateFields[0], the tangential spring
#pragma omp simd
  for (std::size_t l = 0; l < count; ++l)
    spring[l] = b.capped[l] != 0 ? capped_spring({true, b.rescale_numerator[l], b.rescale_stiffness[l]}) : spring[l];
}

// One instance per instruction set: 8 lanes with AVX-512, 4 with AVX2, 2 with the baseline SSE2.
template <typename Kind>
[[gnu::target("avx512f")]] void evaluate_avx512(const ContactLaw& law, double dt_s, PairBlock& b) {
  evaluate<Kind>(law, dt_s, b);
}
template <typename Kind>
[[gnu::target("avx2")]] void evaluate_avx2(const ContactLaw& law, double dt_s, PairBlock& b) {
  evaluate<Kind>(law, dt_s, b);
}
template <typename Kind>
void evaluate_baseline(const ContactLaw& law, double dt_s, PairBlock& b) {
  evaluate<Kind>(law, dt_s, b);
}

}  // namespace

void evaluate_pair_block(InstructionSet set, const ContactLaw& law, double dt_s, PairBlock& block) {
  with_law_kind(law, [&]<typename Kind>() {
    switch (set) {
      case InstructionSet::avx512: return evaluate_avx512<Kind>(law, dt_s, block);
      case InstructionSet::avx2: return evaluate_avx2<Kind>(law, dt_s, block);
      case InstructionSet::scalar: return evaluate_baseline<Kind>(law, dt_s, block);
    }
  });
}

namespace {

// The filters' shared steps. Scalar: lane m takes list entry k (disks i, j) with its
// constants and state; it stays (m moves on) only if touching, and an open entry's state is
// forgotten.
template <unsigned kStored>
inline void append_lane(PairBlock& b, std::size_t& m, bool touching, std::size_t k, std::uint32_t i, std::uint32_t j,
                        double dx, double dy, double radius_i, double radius_j, ConstantsView constants,
                        const StateView& state) {
  b.dx[m] = dx;
  b.dy[m] = dy;
  b.radius_i[m] = radius_i;
  b.radius_j[m] = radius_j;
  b.effective_radius[m] = constants.effective_radius[k];
  b.damping[m] = constants.damping[k];
  for_each_stored_field<kStored>([&](auto field) { b.state[field][m] = state.field[field][k]; });
  b.pair[m] = static_cast<std::uint32_t>(k);
  b.disk_i[m] = i;
  b.disk_j[m] = j;
  for_each_stored_field<kStored>(
      [&](auto field) { state.field[field][k] = state_after_touch_test(touching, state.field[field][k]); });
  m += touching;
}

// The `closed` field and the reach of entry k, which the touch test of a law that holds its
// contacts reads (zero otherwise: no such columns).
template <unsigned kStored>
inline double closed_of(const StateView& state, std::size_t k) {
  if constexpr (kHolds<kStored>) return state.field[kClosedField][k];
  else return 0.0;
}
template <unsigned kStored>
inline double reach_of(ConstantsView constants, std::size_t k) {
  if constexpr (kHolds<kStored>) return constants.reach[k];
  else return 0.0;
}

// AVX-512: the first `count` of 8 lanes.
[[gnu::target("avx512f,avx512vl"), gnu::always_inline]] inline __mmask8 first_lanes(std::size_t count) {
  return static_cast<__mmask8>(count >= 8 ? 0xff : (1u << count) - 1);
}

// base[index] for the `valid` lanes of eight ascending indices from `first` to `last` (zero in
// the others). The list is sorted by i, so its i indices in eight entries (or eight touching
// lanes) nearly always span fewer than 16 disks: there two contiguous loads and a permute
// fetch them, several times cheaper than a gather; elsewhere (and near the array's end, where
// the loads would run past it) a gather. The same values either way.
[[gnu::target("avx512f,avx512vl"), gnu::always_inline]] inline __m512d gather_ascending(__mmask8 valid, __m256i index,
                                                                                     std::uint32_t first,
                                                                                     std::uint32_t last,
                                                                                     const double* base,
                                                                                     std::size_t size) {
  if (last - first < 16 && first + 16 <= size) {
    const __m512i offset =
        _mm512_maskz_cvtepu32_epi64(valid, _mm256_sub_epi32(index, _mm256_set1_epi32(static_cast<int>(first))));
    return _mm512_maskz_permutex2var_pd(valid, _mm512_loadu_pd(base + first), offset, _mm512_loadu_pd(base + first + 8));
  }
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), valid, index, base, 8);
}

// The touching lanes of `v` stored packed from `to`.
[[gnu::target("avx512f,avx512vl"), gnu::always_inline]] inline void compress_store(double* to, __mmask8 touching, __m512d v) {
  _mm512_storeu_pd(to, _mm512_maskz_compress_pd(touching, v));
}

// The distance below which eight entries from k touch (pairs_touch, disk_touches_wall): the
// radius sum, or a closed contact's reach.
template <unsigned kStored>
[[gnu::target("avx512f,avx512vl"), gnu::always_inline]] inline __m512d touch_limit(__mmask8 valid, __m512d radius_sum,
                                                                                 ConstantsView constants,
                                                                                 const StateView& state, std::size_t k) {
  if constexpr (!kHolds<kStored>) {
    return radius_sum;
  } else {
    const __m512d closed = _mm512_maskz_loadu_pd(valid, state.field[kClosedField] + k);
    const __mmask8 held = _mm512_cmp_pd_mask(closed, _mm512_setzero_pd(), _CMP_NEQ_UQ);
    return _mm512_mask_mov_pd(radius_sum, held, _mm512_maskz_loadu_pd(valid, constants.reach + k));
  }
}

// State field kField of eight entries from k, if stored: the touching ones' packed at lane m,
// the open valid ones' forgotten. (A function, not a lambda: a lambda would not inherit the
// target.)
template <std::size_t kField, unsigned kStored>
[[gnu::target("avx512f,avx512vl"), gnu::always_inline]] inline void append_field(PairBlock& b, std::size_t m,
                                                                               __mmask8 valid, __mmask8 touching,
                                                                               std::size_t k, const StateView& state) {
  if constexpr ((kStored >> kField & 1u) != 0) {
    compress_store(b.state[kField] + m, touching, _mm512_maskz_loadu_pd(touching, state.field[kField] + k));
    _mm512_mask_storeu_pd(state.field[kField] + k, valid & static_cast<__mmask8>(~touching), _mm512_setzero_pd());
  }
}
template <unsigned kStored, std::size_t... kField>
[[gnu::target("avx512f,avx512vl"), gnu::always_inline]] inline void append_state(PairBlock& b, std::size_t m,
                                                                               __mmask8 valid, __mmask8 touching,
                                                                               std::size_t k, const StateView& state,
                                                                               std::index_sequence<kField...>) {
  (append_field<kField, kStored>(b, m, valid, touching, k, state), ...);
}

// Eight entries from k on (disks i, j): the touching ones packed at lane m (m + 8 <= kCapacity,
// since m counts touching entries of the earlier groups only), with their constants and state
// loaded as they lie; the open valid ones' state forgotten (state_after_touch_test). A touching
// pair's constants are packed rather than gathered: a quarter to over half of the entries are
// open, and a gather costs several times a compress.
template <unsigned kStored>
[[gnu::target("avx512f,avx512vl"), gnu::always_inline]] inline void append_lanes(
    PairBlock& b, std::size_t& m, __mmask8 valid, __mmask8 touching, std::size_t k, __m256i i, __m256i j,
    __m512d dx, __m512d dy, __m512d radius_i, __m512d radius_j, ConstantsView constants, const StateView& state) {
  compress_store(b.dx + m, touching, dx);
  compress_store(b.dy + m, touching, dy);
  compress_store(b.radius_i + m, touching, radius_i);
  compress_store(b.radius_j + m, touching, radius_j);
  compress_store(b.effective_radius + m, touching, _mm512_maskz_loadu_pd(touching, constants.effective_radius + k));
  compress_store(b.damping + m, touching, _mm512_maskz_loadu_pd(touching, constants.damping + k));
  append_state<kStored>(b, m, valid, touching, k, state, std::make_index_sequence<kStateFieldCount>{});
  const __m256i entry = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.pair + m), _mm256_maskz_compress_epi32(touching, entry));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.disk_i + m), _mm256_maskz_compress_epi32(touching, i));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.disk_j + m), _mm256_maskz_compress_epi32(touching, j));
  m += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(touching)));
}

template <unsigned kStored>
void pack_pair_block_scalar(const PairSources& s, std::size_t begin, std::size_t end, PairBlock& b) {
  std::size_t m = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t i = s.pair_i[k], j = s.pair_j[k];
    const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
    const double dist_sq = dx * dx + dy * dy;
    const double radius_sum = s.radius_sum[k];
    const bool touching = pairs_touch<kHolds<kStored>>(dist_sq, radius_sum, reach_of<kStored>(s.constants, k),
                                                     closed_of<kStored>(s.state, k));
    append_lane<kStored>(b, m, touching, k, i, j, dx, dy, s.radius_i[k], s.radius_j[k], s.constants, s.state);
  }
  b.count = m;
  for (std::size_t l = 0; l < m; ++l) {
    const std::uint32_t i = b.disk_i[l], j = b.disk_j[l];
    b.rvx[l] = s.vx[i] - s.vx[j];
    b.rvy[l] = s.vy[i] - s.vy[j];
    b.omega_i[l] = s.omega[i];
    b.omega_j[l] = s.omega[j];
  }
}

// The same operations eight pairs at a time: the disks' values by gathers, the touching pairs
// packed by compress, pairs_touch transcribed. Indices are taken as signed 32-bit (the gathers' form): lists and disk
// counts stay below 2^31.
template <unsigned kStored>
[[gnu::target("avx512f,avx512vl")]] void pack_pair_block_avx512(const PairSources& s, std::size_t begin,
                                                                  std::size_t end, PairBlock& b) {
  static_assert(PairBlock::kCapacity % 8 == 0);
  const __m512d zero = _mm512_setzero_pd();
  std::size_t m = 0;
  for (std::size_t k = begin; k < end; k += 8) {
    // The last group may be partial: its missing lanes are masked off (never touching).
    const __mmask8 valid = first_lanes(end - k);
    const __m256i i = _mm256_maskz_loadu_epi32(valid, s.pair_i + k);
    const __m256i j = _mm256_maskz_loadu_epi32(valid, s.pair_j + k);
    const std::uint32_t i_first = s.pair_i[k], i_last = s.pair_i[std::min(end, k + 8) - 1];
    const __m512d dx = _mm512_sub_pd(gather_ascending(valid, i, i_first, i_last, s.x, s.disks),
                                     _mm512_mask_i32gather_pd(zero, valid, j, s.x, 8));
    const __m512d dy = _mm512_sub_pd(gather_ascending(valid, i, i_first, i_last, s.y, s.disks),
                                     _mm512_mask_i32gather_pd(zero, valid, j, s.y, 8));
    const __m512d dist_sq = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __m512d radius_sum = _mm512_maskz_loadu_pd(valid, s.radius_sum + k);
    const __m512d limit = touch_limit<kStored>(valid, radius_sum, s.constants, s.state, k);
    const __mmask8 touching = _mm512_mask_cmp_pd_mask(valid, dist_sq, _mm512_mul_pd(limit, limit), _CMP_LT_OQ);
    append_lanes<kStored>(b, m, valid, touching, k, i, j, dx, dy, _mm512_maskz_loadu_pd(touching, s.radius_i + k),
                          _mm512_maskz_loadu_pd(touching, s.radius_j + k), s.constants, s.state);
  }
  b.count = m;
  for (std::size_t l = 0; l < m; l += 8) {
    const __mmask8 valid = first_lanes(m - l);
    const __m256i i = _mm256_maskz_loadu_epi32(valid, b.disk_i + l);
    const __m256i j = _mm256_maskz_loadu_epi32(valid, b.disk_j + l);
    const std::uint32_t i_first = b.disk_i[l], i_last = b.disk_i[std::min(m, l + 8) - 1];
#define CLOGMAP_GATHER_I(base) gather_ascending(valid, i, i_first, i_last, base, s.disks)
#define CLOGMAP_GATHER_J(base) _mm512_mask_i32gather_pd(zero, valid, j, base, 8)
    _mm512_storeu_pd(b.rvx + l, _mm512_sub_pd(CLOGMAP_GATHER_I(s.vx), CLOGMAP_GATHER_J(s.vx)));
    _mm512_storeu_pd(b.rvy + l, _mm512_sub_pd(CLOGMAP_GATHER_I(s.vy), CLOGMAP_GATHER_J(s.vy)));
    _mm512_storeu_pd(b.omega_i + l, CLOGMAP_GATHER_I(s.omega));
    _mm512_storeu_pd(b.omega_j + l, CLOGMAP_GATHER_J(s.omega));
#undef CLOGMAP_GATHER_I
#undef CLOGMAP_GATHER_J
  }
}

template <unsigned kStored>
void pack_wall_block_scalar(const WallSources& s, std::size_t begin, std::size_t end, PairBlock& b) {
  std::size_t m = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t i = s.disk[k];
    const WallOffset offset = wall_offset(s.ax[k], s.ay[k], s.ex[k], s.ey[k], s.length_sq[k], (s.owns[k] & 1u) != 0,
                                          (s.owns[k] & 2u) != 0, s.x[i], s.y[i]);
    const double dx = offset.dx_m, dy = offset.dy_m;
    const double dist_sq = dx * dx + dy * dy;
    const double r = s.radius[i];
    const bool touching = disk_touches_wall<kHolds<kStored>>(offset.counted, dist_sq, r, reach_of<kStored>(s.constants, k),
                                                           closed_of<kStored>(s.state, k));
    append_lane<kStored>(b, m, touching, k, i, PairBlock::kNoDisk, dx, dy, r, 0.0, s.constants, s.state);
  }
  b.count = m;
  for (std::size_t l = 0; l < m; ++l) {
    const std::uint32_t i = b.disk_i[l];
    b.rvx[l] = s.vx[i];
    b.rvy[l] = s.vy[i];
    b.omega_i[l] = s.omega[i];
    b.omega_j[l] = 0.0;
  }
}

// wall_offset's and disk_touches_wall's operations eight entries at a time, transcribed.
template <unsigned kStored>
[[gnu::target("avx512f,avx512vl")]] void pack_wall_block_avx512(const WallSources& s, std::size_t begin,
                                                                  std::size_t end, PairBlock& b) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  std::size_t m = 0;
  for (std::size_t k = begin; k < end; k += 8) {
    const __mmask8 valid = first_lanes(end - k);
    const __m256i i = _mm256_maskz_loadu_epi32(valid, s.disk + k);
    const __m512d px = _mm512_mask_i32gather_pd(zero, valid, i, s.x, 8);
    const __m512d py = _mm512_mask_i32gather_pd(zero, valid, i, s.y, 8);
    const __m512d r = _mm512_mask_i32gather_pd(zero, valid, i, s.radius, 8);
    const __m512d ax = _mm512_maskz_loadu_pd(valid, s.ax + k), ay = _mm512_maskz_loadu_pd(valid, s.ay + k);
    const __m512d ex = _mm512_maskz_loadu_pd(valid, s.ex + k), ey = _mm512_maskz_loadu_pd(valid, s.ey + k);
    const __m512d length_sq = _mm512_mask_loadu_pd(one, valid, s.length_sq + k);
    const __m512d t_line = _mm512_div_pd(
        _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(px, ax), ex), _mm512_mul_pd(_mm512_sub_pd(py, ay), ey)), length_sq);
    const __mmask8 before = _mm512_cmp_pd_mask(t_line, zero, _CMP_LE_OQ);
    const __mmask8 after = static_cast<__mmask8>(_mm512_cmp_pd_mask(t_line, one, _CMP_GE_OQ) & ~before);
    const __m512d t = _mm512_mask_mov_pd(_mm512_mask_mov_pd(t_line, before, zero), after, one);
    const __m256i owns = _mm256_maskz_loadu_epi32(valid, s.owns + k);
    const __mmask8 owns_a = _mm256_test_epi32_mask(owns, _mm256_set1_epi32(1));
    const __mmask8 owns_b = _mm256_test_epi32_mask(owns, _mm256_set1_epi32(2));
    const auto inside = static_cast<__mmask8>(~(before | after));
    const auto counted = static_cast<__mmask8>(valid & ((before & owns_a) | (after & owns_b) | inside));
    const __m512d dx = _mm512_sub_pd(px, _mm512_add_pd(ax, _mm512_mul_pd(t, ex)));
    const __m512d dy = _mm512_sub_pd(py, _mm512_add_pd(ay, _mm512_mul_pd(t, ey)));
    const __m512d dist_sq = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __m512d limit = touch_limit<kStored>(valid, r, s.constants, s.state, k);
    const __mmask8 touching =
        _mm512_mask_cmp_pd_mask(counted, _mm512_maskz_sqrt_pd(counted, dist_sq), limit, _CMP_LT_OQ);
    append_lanes<kStored>(b, m, valid, touching, k, i, _mm256_set1_epi32(static_cast<int>(PairBlock::kNoDisk)), dx, dy,
                          r, zero, s.constants, s.state);
  }
  b.count = m;
  for (std::size_t l = 0; l < m; l += 8) {
    const __mmask8 valid = first_lanes(m - l);
    const __m256i i = _mm256_maskz_loadu_epi32(valid, b.disk_i + l);
    _mm512_storeu_pd(b.rvx + l, _mm512_mask_i32gather_pd(zero, valid, i, s.vx, 8));
    _mm512_storeu_pd(b.rvy + l, _mm512_mask_i32gather_pd(zero, valid, i, s.vy, 8));
    _mm512_storeu_pd(b.omega_i + l, _mm512_mask_i32gather_pd(zero, valid, i, s.omega, 8));
    _mm512_storeu_pd(b.omega_j + l, zero);
  }
}

}  // namespace

void pack_wall_block(InstructionSet set, const ContactLaw& law, const WallSources& sources, std::size_t begin,
                     std::size_t end, PairBlock& block) {
  with_stored_fields(law, [&]<unsigned kStored>() {
    set == InstructionSet::avx512 ? pack_wall_block_avx512<kStored>(sources, begin, end, block)
                                  : pack_wall_block_scalar<kStored>(sources, begin, end, block);
  });
}

void pack_pair_block(InstructionSet set, const ContactLaw& law, const PairSources& sources, std::size_t begin,
                     std::size_t end, PairBlock& block) {
  with_stored_fields(law, [&]<unsigned kStored>() {
    set == InstructionSet::avx512 ? pack_pair_block_avx512<kStored>(sources, begin, end, block)
                                  : pack_pair_block_scalar<kStored>(sources, begin, end, block);
  });
}

}  // namespace clogmap::engine
