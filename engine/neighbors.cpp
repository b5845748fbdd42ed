#include "engine/neighbors.hpp"

#include <algorithm>
#include <cmath>

namespace clogmap::engine {

void NeighborFinder::find_pairs(const double* x, const double* y, const double* radius, std::size_t n,
                                const ContactLaw& law, double skin_m, double cell_size_m, std::vector<PairIndex>& out) {
  out.clear();
  if (n < 2) return;
  double xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
  for (std::size_t i = 1; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  // Keep the grid O(n) even if a few disks stray far from the pile.
  double cell = cell_size_m;
  auto dims = [&](double c) {
    return std::pair<std::size_t, std::size_t>{static_cast<std::size_t>((xmax - xmin) / c) + 1,
                                               static_cast<std::size_t>((ymax - ymin) / c) + 1};
  };
  while (dims(cell).first * dims(cell).second > 4 * n + 64) cell *= 1.5;
  const auto [nx, ny] = dims(cell);
  const double inv_cell = 1.0 / cell;

  cell_start_.assign(nx * ny + 1, 0);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = static_cast<std::size_t>((x[i] - xmin) * inv_cell);
    const auto cy = static_cast<std::size_t>((y[i] - ymin) * inv_cell);
    cell_of_[i] = static_cast<std::uint32_t>(cy * nx + cx);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < nx * ny; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    // Counting sort; fill positions from a copy of the starts.
    keys_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[keys_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  keys_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = radius[i];
    // The farthest partner no larger than i: radius sum up to 2 R_i, R_eff up to R_i / 2 (the
    // reach grows with both).
    const double reach = contact_reach_m(law, 2.0 * ri, 0.5 * ri) + skin_m;
    const auto cx0 = static_cast<long>(std::floor((x[i] - reach - xmin) * inv_cell));
    const auto cx1 = static_cast<long>(std::floor((x[i] + reach - xmin) * inv_cell));
    const auto cy0 = static_cast<long>(std::floor((y[i] - reach - ymin) * inv_cell));
    const auto cy1 = static_cast<long>(std::floor((y[i] + reach - ymin) * inv_cell));
    for (long cy = std::max(cy0, 0L); cy <= std::min(cy1, static_cast<long>(ny) - 1); ++cy) {
      for (long cx = std::max(cx0, 0L); cx <= std::min(cx1, static_cast<long>(nx) - 1); ++cx) {
        const std::size_t c = static_cast<std::size_t>(cy) * nx + static_cast<std::size_t>(cx);
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const std::uint32_t j = cell_items_[k];
          const double rj = radius[j];
          if (rj > ri || (rj == ri && j <= i)) continue;  // the larger one (or lower index) searches
          const double dx = x[i] - x[j], dy = y[i] - y[j];
          const double cut = contact_reach_m(law, ri + rj, ri * rj / (ri + rj)) + skin_m;
          if (dx * dx + dy * dy < cut * cut) {
            const std::uint64_t lo = std::min<std::uint64_t>(i, j), hi = std::max<std::uint64_t>(i, j);
            keys_.push_back(lo << 32 | hi);
          }
        }
      }
    }
  }
  std::sort(keys_.begin(), keys_.end());
  out.reserve(keys_.size());
  for (const std::uint64_t key : keys_)
    out.push_back({static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key & 0xffffffffu)});
}

std::vector<PairIndex> brute_force_pairs(const double* x, const double* y, const double* radius, std::size_t n,
                                         const ContactLaw& law, double skin_m) {
  std::vector<PairIndex> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double rs = radius[i] + radius[j];
      const double dx = x[i] - x[j], dy = y[i] - y[j], cut = contact_reach_m(law, rs, radius[i] * radius[j] / rs) + skin_m;
      if (dx * dx + dy * dy < cut * cut) pairs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
    }
  return pairs;
}

}  // namespace clogmap::engine
