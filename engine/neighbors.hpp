// Broad phase for strongly polydisperse disks: every pair (i < j) with
// |r_i - r_j| < reach + skin (the law's contact_reach_m: R_i + R_j, or beyond), found through a cell grid sized for the mean particle and
// searched from the larger disk of each pair, so a 100:1 size ratio costs no more than its
// few large disks' wider searches. Reuses its buffers: no allocation once warmed up.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/contact.hpp"

namespace clogmap::engine {

struct PairIndex {
  std::uint32_t i, j;  // i < j
  friend bool operator==(const PairIndex&, const PairIndex&) = default;
};

class NeighborFinder {
 public:
  // `cell_size_m` ~ mean diameter + skin. Output sorted by (i, j).
  void find_pairs(const double* x, const double* y, const double* radius, std::size_t n, const ContactLaw& law,
                  double skin_m, double cell_size_m, std::vector<PairIndex>& out);

 private:
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
  std::vector<std::uint64_t> keys_;
};

// O(n^2) reference, for tests.
std::vector<PairIndex> brute_force_pairs(const double* x, const double* y, const double* radius, std::size_t n,
                                         const ContactLaw& law, double skin_m);

}  // namespace clogmap::engine
