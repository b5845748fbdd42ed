// Shards: longest expected cost first, each to the lightest shard; deterministic; the shard's
// folder says which shard it is, and `status` counts the other shards' tasks apart.
#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "sweep/driver.hpp"
#include "sweep/hash.hpp"
#include "sweep/shards.hpp"
#include "sweep/status_text.hpp"
#include "sweep/tasks.hpp"

namespace {

namespace sw = clogmap::sweep;
using sw::json;

double max_over_mean(const std::vector<double>& loads) {
  const double total = std::accumulate(loads.begin(), loads.end(), 0.0);
  return *std::max_element(loads.begin(), loads.end()) / (total / static_cast<double>(loads.size()));
}

}  // namespace

TEST_CASE("shards: longest first, each to the lightest shard, ties to the lower index") {
  // 5 -> A, 4 -> B, 3 -> B (4 < 5), 3 -> A (5 < 7), 2 -> B (7 < 8), 2 -> A (8 < 9).
  const std::vector<double> costs = {3, 5, 2, 4, 3, 2};
  const std::vector<std::size_t> shard_of = sw::assign_shards(costs, 2);
  CHECK(shard_of == std::vector<std::size_t>{1, 0, 1, 1, 0, 0});
  CHECK(sw::shard_loads(costs, shard_of, 2) == std::vector<double>{10, 9});
  // Equal costs deal out round robin.
  CHECK(sw::assign_shards({1, 1, 1, 1, 1}, 3) == std::vector<std::size_t>{0, 1, 2, 0, 1});
  CHECK_THROWS(sw::assign_shards({1.0}, 0));
  CHECK_THROWS(sw::assign_shards({-1.0}, 2));
}

TEST_CASE("shards: the heaviest shard stays within mean + the largest unit (random costs)") {
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> cost(0.0, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    const std::size_t units = 20 + rng() % 200, shards = 1 + rng() % 32;
    std::vector<double> costs(units);
    for (double& c : costs) c = cost(rng);
    const std::vector<double> loads = sw::shard_loads(costs, sw::assign_shards(costs, shards), shards);
    const double total = std::accumulate(costs.begin(), costs.end(), 0.0);
    const double largest = *std::max_element(costs.begin(), costs.end());
    CHECK(*std::max_element(loads.begin(), loads.end()) <= total / static_cast<double>(shards) + largest);
    CHECK(std::accumulate(loads.begin(), loads.end(), 0.0) == doctest::Approx(total));
  }
}

TEST_CASE("shards: a sweep whose cost varies along the fastest axis is balanced where index % N was not") {
  // particles.count is the last axis: index % 2 would put every 3000-disk run on one shard.
  const sw::TaskSet tasks = sw::expand_tasks(sw::parse_spec(json::parse(R"({"name": "skew", "base": {},
    "grid": {"gravity_G": [1.0, 0.64, 0.36, 0.25], "particles.count": [300, 3000]}, "repetitions": 1})")));
  std::vector<double> costs;
  std::vector<std::size_t> modulo;
  for (const sw::Task& t : tasks.tasks) {
    costs.push_back(t.expected_cost_s);
    modulo.push_back(t.index % 2);
  }
  const std::vector<std::size_t> shard_of = sw::task_shards(tasks, 2);
  CHECK(max_over_mean(sw::shard_loads(costs, modulo, 2)) > 1.5);
  CHECK(max_over_mean(sw::shard_loads(costs, shard_of, 2)) < 1.05);
  CHECK(sw::task_shards(tasks, 2) == shard_of);  // the same partition every time
}

TEST_CASE("status of a shard's folder: the other shards' tasks are theirs, not pending") {
  const sw::SweepSpec spec = sw::parse_spec(json::parse(R"({"name": "two", "base": {"particles": {"count": 100}},
    "grid": {"gravity_G": [1.0, 0.16]}, "repetitions": 2})"));
  const sw::TaskSet tasks = sw::expand_tasks(spec);
  const std::vector<std::size_t> shard_of = sw::task_shards(tasks, 2);
  sw::JournalScan journal;
  journal.header = {{"clogmap_journal", 1}, {"spec_hash", spec.hash}, {"shard", {{"index", 2}, {"count", 2}}}};
  // One of shard 2's tasks is recorded.
  for (const sw::Task& t : tasks.tasks)
    if (shard_of[t.index] == 1) {
      journal.records.push_back(
          {{"id", sw::hex64(t.id)}, {"status", "drained"}, {"result", {{"wall_time_s", 5400.0}}}});
      break;
    }
  const std::string text = sw::status_text(spec, tasks, journal);
  CAPTURE(text);
  CHECK(text.find("this folder runs shard 2 of 2") != std::string::npos);
  CHECK(text.find("other_shards") != std::string::npos);
  CHECK(text.find("total: 1/4 done, 1 pending, 0 failed, 2 of other shards (not run here)") != std::string::npos);
  // The recorded runs' own wall times, summed: what the folder cost whatever ran it.
  CHECK(text.find("run time: 5400 s (1.50 core-hours) summed over 1 recorded run(s)\n") != std::string::npos);

  // Without the shard in the header every unrecorded task is pending.
  journal.header.erase("shard");
  CHECK(sw::status_text(spec, tasks, journal).find("total: 1/4 done, 3 pending, 0 failed\n") != std::string::npos);
}
