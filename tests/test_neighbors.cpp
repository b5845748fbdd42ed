// Broad phase: the Verlet pair list equals brute force on random polydisperse sets with a
// 100:1 size ratio, before and after motion.
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "engine/material.hpp"
#include "engine/neighbors.hpp"
#include "engine/rng.hpp"
#include "engine/simulation.hpp"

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
      finder.find_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), ContactLaw{}, skin, cell, pairs);
      const auto reference = brute_force_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), ContactLaw{}, skin);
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

TEST_CASE("the broad phase reaches as far as the law: a JKR list holds pairs beyond R_i + R_j + skin") {
  // A strongly cohesive, soft JKR law pulls its contacts' reach well past the radius sum; the
  // list must then be the brute-force list at that reach, and longer than the DMT one.
  Cloud c = random_cloud(3, 800, 2.5e-6, 2.5e-4, 4e-3);
  ContactLaw jkr{.normal_stiffness_Pa = 1e5, .work_of_adhesion_N_per_m = 0.5, .cohesion = CohesionModel::jkr};
  const double skin = 1e-7, cell = 2 * 2.5e-5 + skin;
  CHECK(contact_reach_m(jkr, 2e-4, 5e-5) - 2e-4 > 10 * skin);
  NeighborFinder finder;
  std::vector<PairIndex> dmt_pairs, jkr_pairs;
  finder.find_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), ContactLaw{}, skin, cell, dmt_pairs);
  finder.find_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), jkr, skin, cell, jkr_pairs);
  CHECK(jkr_pairs == brute_force_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), jkr, skin));
  CHECK(jkr_pairs.size() > dmt_pairs.size());
}

TEST_CASE("broad phase copes with a far outlier (grid stays O(n))") {
  Cloud c = random_cloud(9, 300, 1e-5, 1e-4, 2e-3);
  c.x.push_back(10.0);  // one disk 10 m away
  c.y.push_back(-5.0);
  c.r.push_back(1e-4);
  NeighborFinder finder;
  std::vector<PairIndex> pairs;
  finder.find_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), ContactLaw{}, 1e-6, 2e-4, pairs);
  CHECK(pairs == brute_force_pairs(c.x.data(), c.y.data(), c.r.data(), c.x.size(), ContactLaw{}, 1e-6));
}

TEST_CASE("the re-sort puts a disk's partners within about one row across the pile's shorter side") {
  // A 60 x 6 lattice of touching disks, entered in a scrambled order, lying and standing. The
  // first list build sorts the disks by cell; a disk's partners must then lie within a few
  // rows of cells across the short side of it in memory (here <= 24 places), not a row across
  // the long side (>= 60): that window is what the pair loop's gathers keep in cache.
  constexpr int kLong = 60, kShort = 6;
  constexpr double kRadius = 1e-4, kSpacing = 1.99e-4;  // 2 % of R_eff overlap: every neighbour touches
  RunConfig config;
  SimulationSetup setup = default_simulation_setup(config);
  setup.dt_s = 1e-8;
  setup.gravity_m_per_s2 = 0.0;
  setup.skin_m = 1e-5;
  setup.cell_size_m = 2.2e-4;
  setup.capacity = kLong * kShort;
  for (const bool wide : {true, false}) {
    CAPTURE(wide);
    Simulation sim(setup);
    Rng rng(7);
    std::vector<int> order(kLong * kShort);
    for (int k = 0; k < kLong * kShort; ++k) order[k] = k;
    for (std::size_t k = order.size() - 1; k > 0; --k)
      std::swap(order[k], order[static_cast<std::size_t>(rng.uniform() * static_cast<double>(k + 1))]);
    for (const int k : order) {
      const int along = k % kLong, across = k / kLong;
      sim.add_particle(kSpacing * (wide ? along : across), kSpacing * (wide ? across : along), kRadius);
    }
    sim.compute_forces();
    std::size_t touching = 0, widest = 0;
    sim.for_each_touching_pair([&](std::uint32_t i, std::uint32_t j, double) {
      ++touching;
      widest = std::max<std::size_t>(widest, i > j ? i - j : j - i);
    });
    CHECK(touching == static_cast<std::size_t>((kLong - 1) * kShort + kLong * (kShort - 1)));
    CHECK(widest <= 4 * kShort);
  }
}
