// The pair loop's filter and gather: the AVX-512 path (gathers, compress) fills the block with
// exactly the scalar path's bits, for every chunk length, and both forget the same springs.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "engine/pair_block.hpp"
#include "engine/rng.hpp"

using namespace clogmap::engine;

namespace {

struct Scene {
  std::vector<double> x, y, vx, vy, omega, radius, radius_sum, history;
  std::vector<std::uint32_t> pair_i, pair_j;
  std::vector<PairConstants> constants;
  PairSources sources() {
    return {x.data(),      y.data(),      vx.data(),         vy.data(),        omega.data(), radius.data(),
            pair_i.data(), pair_j.data(), radius_sum.data(), constants.data(), history.data()};
  }
};

// Disks on a jittered lattice, listed with the neighbours of a Verlet list: about half touch.
Scene scene(std::size_t disks, std::uint64_t seed) {
  Rng rng(seed);
  Scene s;
  const std::size_t row = 20;
  for (std::size_t d = 0; d < disks; ++d) {
    s.x.push_back(2e-4 * static_cast<double>(d % row) + rng.uniform(-2e-5, 2e-5));
    s.y.push_back(2e-4 * static_cast<double>(d / row) + rng.uniform(-2e-5, 2e-5));
    s.vx.push_back(rng.uniform(-0.1, 0.1));
    s.vy.push_back(rng.uniform(-0.1, 0.1));
    s.omega.push_back(rng.uniform(-100, 100));
    s.radius.push_back(rng.uniform(0.95e-4, 1.1e-4));
  }
  for (std::uint32_t i = 0; i < disks; ++i)
    for (const std::uint32_t step : {1u, static_cast<std::uint32_t>(row), static_cast<std::uint32_t>(row + 1)}) {
      const std::uint32_t j = i + step;
      if (j >= disks) continue;
      s.pair_i.push_back(i);
      s.pair_j.push_back(j);
      s.radius_sum.push_back(s.radius[i] + s.radius[j]);
      s.constants.push_back({rng.uniform(4e-5, 6e-5), rng.uniform(0, 1e-6), rng.uniform(1e-3, 2e-3)});
      s.history.push_back(rng.uniform(-1e-6, 1e-6));
    }
  return s;
}

template <typename T>
bool same_bits(const T* a, const T* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(T)) == 0;
}

}  // namespace

TEST_CASE("the AVX-512 filter and gather give the scalar path's block bit for bit, at every chunk length") {
  if (!detail::cpu_has_avx512()) {
    MESSAGE("this CPU has no AVX-512 F + VL: only the scalar path runs here");
    return;
  }
  Scene base = scene(400, 7);
  REQUIRE(base.pair_i.size() > 3 * PairBlock::kCapacity);
  std::size_t touching_total = 0, open_total = 0;
  // Chunks of every length 1..kCapacity, starting at varied offsets: partial vector groups at
  // both the filter's and the gather's ends.
  for (std::size_t length = 1; length <= PairBlock::kCapacity; ++length) {
    const std::size_t begin = (length * 37) % (base.pair_i.size() - PairBlock::kCapacity);
    Scene a = base, b = base;
    auto block_a = std::make_unique<PairBlock>(), block_b = std::make_unique<PairBlock>();
    detail::fill_pair_block_scalar(a.sources(), begin, begin + length, *block_a);
    detail::fill_pair_block_avx512(b.sources(), begin, begin + length, *block_b);
    REQUIRE(block_a->count == block_b->count);
    const std::size_t m = block_a->count;
    touching_total += m;
    open_total += length - m;
    CHECK(same_bits(block_a->pair, block_b->pair, m));
    for (const auto member : {&PairBlock::dx, &PairBlock::dy, &PairBlock::dist_sq, &PairBlock::radius_sum,
                              &PairBlock::radius_i, &PairBlock::radius_j, &PairBlock::effective_radius,
                              &PairBlock::cohesion, &PairBlock::damping, &PairBlock::rvx, &PairBlock::rvy,
                              &PairBlock::omega_i, &PairBlock::omega_j, &PairBlock::history})
      CHECK(same_bits((*block_a).*member, (*block_b).*member, m));
    CHECK(same_bits(a.history.data(), b.history.data(), a.history.size()));  // open springs forgotten alike
    // The lanes are the touching pairs, in list order; the open ones' springs are zero.
    std::vector<std::uint32_t> touching;
    for (std::size_t k = begin; k < begin + length; ++k) {
      const double dx = base.x[base.pair_i[k]] - base.x[base.pair_j[k]];
      const double dy = base.y[base.pair_i[k]] - base.y[base.pair_j[k]];
      const bool touches = dx * dx + dy * dy < base.radius_sum[k] * base.radius_sum[k];
      if (touches) touching.push_back(static_cast<std::uint32_t>(k));
      CHECK(a.history[k] == (touches ? base.history[k] : 0.0));
    }
    CHECK(std::vector<std::uint32_t>(block_a->pair, block_a->pair + m) == touching);
  }
  CHECK(touching_total > 1000);  // both kinds well represented
  CHECK(open_total > 1000);
}
