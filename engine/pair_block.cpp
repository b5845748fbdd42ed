#include "engine/pair_block.hpp"

#include <cmath>

namespace clogmap::engine {

namespace {

template <DampingMode kDamping, FrictionCap kCap>
[[gnu::always_inline]] inline void evaluate(const ContactLaw& law, double dt_s, PairBlock& b) {
  const std::size_t count = b.count;
#pragma omp simd
  for (std::size_t l = 0; l < count; ++l) {
    const double dist = std::sqrt(b.dist_sq[l]);
    const double overlap = b.radius_sum[l] - dist;
    const double inv = 1.0 / dist;
    const double nx = b.dx[l] * inv, ny = b.dy[l] * inv;  // from j to i
    const double tx = -ny, ty = nx;
    const double arm_i = b.radius_i[l] - 0.5 * overlap, arm_j = b.radius_j[l] - 0.5 * overlap;
    const ContactInput in{overlap, b.rvx[l] * nx + b.rvy[l] * ny,
                          b.rvx[l] * tx + b.rvy[l] * ty - (b.omega_i[l] * arm_i + b.omega_j[l] * arm_j)};
    const PairConstants constants{b.effective_radius[l], b.cohesion[l], b.damping[l]};
    double history = b.history[l];
    const ContactForce f = contact_force<kDamping, kCap>(law, constants, in, history, dt_s);
    b.history[l] = history;
    b.force_x[l] = f.normal_N * nx + f.tangential_N * tx;
    b.force_y[l] = f.normal_N * ny + f.tangential_N * ty;
    b.torque_i[l] = arm_i * f.tangential_N;
    b.torque_j[l] = arm_j * f.tangential_N;
    b.overlap[l] = overlap;
  }
}

// One clone per instruction set, chosen at load time: 8 lanes with AVX-512, 4 with AVX2,
// 2 with the baseline SSE2.
#define CLOGMAP_PAIR_BLOCK_CLONE(name, damping, cap)                                                  \
  [[gnu::target_clones("avx512f", "avx2", "default")]] void name(const ContactLaw& law, double dt_s, \
                                                                   PairBlock& b) {                    \
    evaluate<DampingMode::damping, FrictionCap::cap>(law, dt_s, b);                                   \
  }
CLOGMAP_PAIR_BLOCK_CLONE(evaluate_restitution_elastic, restitution, elastic_plus_cohesive)
CLOGMAP_PAIR_BLOCK_CLONE(evaluate_restitution_total, restitution, total_normal)
CLOGMAP_PAIR_BLOCK_CLONE(evaluate_lammps_elastic, lammps_hertz_history, elastic_plus_cohesive)
CLOGMAP_PAIR_BLOCK_CLONE(evaluate_lammps_total, lammps_hertz_history, total_normal)
#undef CLOGMAP_PAIR_BLOCK_CLONE

}  // namespace

void evaluate_pair_block(const ContactLaw& law, double dt_s, PairBlock& block) {
  using enum DampingMode;
  using enum FrictionCap;
  if (law.damping == restitution) {
    law.cap == elastic_plus_cohesive ? evaluate_restitution_elastic(law, dt_s, block)
                                     : evaluate_restitution_total(law, dt_s, block);
  } else {
    law.cap == elastic_plus_cohesive ? evaluate_lammps_elastic(law, dt_s, block)
                                     : evaluate_lammps_total(law, dt_s, block);
  }
}

}  // namespace clogmap::engine
