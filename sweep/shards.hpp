// Balanced, deterministic shards: units of work (tasks, or whatever a caller shards by) with
// expected costs are split over N shards, longest first, each to the lightest shard so far.
// The partition is a pure function of the costs, their order and N: every machine computes
// the same one, so shard K of N means the same tasks on every node of a cluster.
#pragma once

#include <cstddef>
#include <vector>

namespace clogmap::sweep {

// shard_of[u] in [0, shards) for each unit u. Units are placed in order of decreasing cost
// (ties: lower unit index first) onto the shard with the smallest total so far (ties: lower
// shard index). Greedy longest-first keeps the heaviest shard within 4/3 of the optimum.
// Throws std::invalid_argument if shards is 0 or a cost is negative or not finite.
std::vector<std::size_t> assign_shards(const std::vector<double>& costs, std::size_t shards);

// Total expected cost per shard of an assignment.
std::vector<double> shard_loads(const std::vector<double>& costs, const std::vector<std::size_t>& shard_of,
                                std::size_t shards);

}  // namespace clogmap::sweep
