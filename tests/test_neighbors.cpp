// Broad phase: the Verlet pair list equals brute force on random polydisperse sets with a
// 100:1 size ratio, before and after motion.
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "engine/neighbors.hpp"
#include "engine/rng.hpp"

using namespace clogmap::engine;

namespace {

struct Cloud {
  std::vector<double> x, y, r;
};

Cloud random_cloud(std::uint64_t seed, std::size_t n, double r_min, double r_max, double box) {
  Rng rng(seed);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    // Mostly small disks with a few large ones: the hard case for a single-size grid.
    const double r = rng.uniform() < 0.1 ? rng.uniform(0.5 * r_max, r_max) : rng.uniform(r_min, 5 * r_min);
    c.x.push_back(rng.uniform(0, box));
    c.y.push_back(rng.uniform(0, box));
    c.r.push_back(r);
  }
  return c;
}

}  // namespace

TEST_CASE("broad phase equals brute force for a 100:1 size ratio, also after motion") {
  NeighborFinder finder;
  std::vector<PairIndex> pairs;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Cloud c = random_cloud(seed, 1500, 2.5e-6, 2.5e-4, 6e-3);
    const double skin = 2e-6, cell = 2 * 2.5e-5 + skin;
    for (int round = 0; round < 3; ++round) {
      CAPTURE(seed);
      CAPTURE(round);
      finder.find_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), skin, cell, pairs);
      const auto reference = brute_force_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), skin);
      CHECK(pairs.size() == reference.size());
      CHECK(pairs == reference);
      CHECK(std::is_sorted(pairs.begin(), pairs.end(), [](const PairIndex& a, const PairIndex& b) {
        return a.i < b.i || (a.i == b.i && a.j < b.j);
      }));
      Rng move(seed * 100 + round);
      for (std::size_t i = 0; i < c.x.size(); ++i) {
        c.x[i] += move.uniform(-5e-5, 5e-5);
        c.y[i] += move.uniform(-5e-5, 5e-5);
      }
    }
  }
}

TEST_CASE("broad phase copes with a far outlier (grid stays O(n))") {
  Cloud c = random_cloud(9, 300, 1e-5, 1e-4, 2e-3);
  c.x.push_back(10.0);  // one disk 10 m away
  c.y.push_back(-5.0);
  c.r.push_back(1e-4);
  NeighborFinder finder;
  std::vector<PairIndex> pairs;
  finder.find_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), 1e-6, 2e-4, pairs);
  CHECK(pairs == brute_force_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), 1e-6));
}
