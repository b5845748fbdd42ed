#include "sweep/shards.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace clogmap::sweep {

std::vector<std::size_t> assign_shards(const std::vector<double>& costs, std::size_t shards) {
  if (shards == 0) throw std::invalid_argument("assign_shards: no shards");
  for (std::size_t u = 0; u < costs.size(); ++u)
    if (!std::isfinite(costs[u]) || costs[u] < 0)
      throw std::invalid_argument("assign_shards: cost of unit " + std::to_string(u) + " is not a finite number >= 0");
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });

  // Min-heap of (load, shard): the lightest shard on top, the lower index among equals. Loads
  // are sums in one fixed order, so they are the same doubles everywhere.
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> lightest;
  for (std::size_t s = 0; s < shards; ++s) lightest.emplace(0.0, s);
  std::vector<std::size_t> shard_of(costs.size());
  for (const std::size_t u : order) {
    auto [load, shard] = lightest.top();
    lightest.pop();
    shard_of[u] = shard;
    lightest.emplace(load + costs[u], shard);
  }
  return shard_of;
}

std::vector<double> shard_loads(const std::vector<double>& costs, const std::vector<std::size_t>& shard_of,
                                std::size_t shards) {
  std::vector<double> loads(shards, 0.0);
  for (std::size_t u = 0; u < costs.size() && u < shard_of.size(); ++u) loads.at(shard_of[u]) += costs[u];
  return loads;
}

}  // namespace clogmap::sweep
