// Task expansion: Cartesian product order, stable unique ids, seeds derived from base seed + id.
#include <doctest/doctest.h>

#include <set>

#include "sweep/hash.hpp"
#include "sweep/tasks.hpp"

namespace {

using clogmap::sweep::json;
namespace sw = clogmap::sweep;

sw::SweepSpec spec_of(const char* text) { return sw::parse_spec(json::parse(text)); }

constexpr const char* kSpec = R"({"name": "t", "base": {"particles": {"count": 100}},
  "grid": {"gravity_G": [1.0, 0.16], "material.cohesion_N_per_m": [0, 0.01, 0.1]},
  "repetitions": 3, "seed": 7})";

}  // namespace

TEST_CASE("sweep hash: FNV-1a 64 and CRC-32 match their published test vectors") {
  CHECK(sw::fnv1a64("") == 0xcbf29ce484222325ull);
  CHECK(sw::fnv1a64("a") == 0xaf63dc4c8601ec8cull);
  CHECK(sw::fnv1a64("foobar") == 0x85944171f73967e8ull);
  CHECK(sw::crc32("123456789") == 0xCBF43926u);
  CHECK(sw::hex64(0xabcull) == "0000000000000abc");
  std::uint64_t v = 0;
  CHECK(sw::parse_hex64("0000000000000abc", v));
  CHECK(v == 0xabc);
  CHECK_FALSE(sw::parse_hex64("0000000000000ABC", v));
  CHECK_FALSE(sw::parse_hex64("abc", v));
}

TEST_CASE("sweep tasks: Cartesian product in point-major order with every task resolved and seeded") {
  const sw::SweepSpec spec = spec_of(kSpec);
  const sw::TaskSet set = sw::expand_tasks(spec);
  REQUIRE(set.points.size() == 6);
  REQUIRE(set.tasks.size() == 18);
  // Last axis fastest: (g=1, phi=0), (g=1, phi=0.01), ...
  CHECK(set.points[1].axis_index == std::vector<std::size_t>{0, 1});
  CHECK(set.points[3].axis_index == std::vector<std::size_t>{1, 0});
  CHECK(set.points[4].resolved["gravity_G"].get<double>() == 0.16);
  CHECK(set.points[4].resolved["material"]["cohesion_N_per_m"].get<double>() == 0.01);
  CHECK(set.points[4].resolved["particles"]["count"] == 100);
  for (std::size_t i = 0; i < set.tasks.size(); ++i) {
    const sw::Task& t = set.tasks[i];
    CHECK(t.index == i);
    CHECK(t.point == i / 3);
    CHECK(t.repetition == static_cast<int>(i % 3));
    CHECK(set.run_config(t)["seed"].get<std::uint64_t>() == t.seed);
    CHECK(t.seed <= sw::kMaxSeed);
  }
  // Low gravity runs longer: expected cost ~ g^-1/2.
  CHECK(set.tasks[9].expected_cost == doctest::Approx(set.tasks[0].expected_cost / std::sqrt(0.16)));
}

TEST_CASE("sweep tasks: ids are stable and unique and seeds follow the base seed and the id") {
  const sw::TaskSet a = sw::expand_tasks(spec_of(kSpec));
  const sw::TaskSet b = sw::expand_tasks(spec_of(kSpec));
  std::set<std::uint64_t> ids, seeds;
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    CHECK(a.tasks[i].id == b.tasks[i].id);
    CHECK(a.tasks[i].seed == b.tasks[i].seed);
    ids.insert(a.tasks[i].id);
    seeds.insert(a.tasks[i].seed);
    // The id is the documented hash of the config without its seed, the repetition and the model.
    CHECK(a.tasks[i].id == sw::task_id(a.points[a.tasks[i].point].resolved, a.tasks[i].repetition));
    CHECK(a.tasks[i].seed == sw::task_seed(7, a.tasks[i].id));
  }
  CHECK(ids.size() == a.tasks.size());
  CHECK(seeds.size() == a.tasks.size());

  // Same grid point in a reordered or extended grid: same id (ids depend on the config, not on
  // the position), so it is the same task.
  const sw::TaskSet wider = sw::expand_tasks(spec_of(R"({"name": "t", "base": {"particles": {"count": 100}},
    "grid": {"gravity_G": [0.16, 0.38, 1.0], "material.cohesion_N_per_m": [0.1, 0.01, 0]},
    "repetitions": 3, "seed": 7})"));
  std::set<std::uint64_t> wider_ids;
  for (const sw::Task& t : wider.tasks) wider_ids.insert(t.id);
  for (std::uint64_t id : ids) CHECK(wider_ids.count(id) == 1);

  // Another base seed: same ids, other seeds.
  const sw::TaskSet reseeded = sw::expand_tasks(spec_of(R"({"name": "t", "base": {"particles": {"count": 100}},
    "grid": {"gravity_G": [1.0, 0.16], "material.cohesion_N_per_m": [0, 0.01, 0.1]},
    "repetitions": 3, "seed": 8})"));
  CHECK(reseeded.tasks[0].id == a.tasks[0].id);
  CHECK(reseeded.tasks[0].seed != a.tasks[0].seed);

  // Any config change, or another repetition, changes the id; the seed key never does.
  json changed = a.points[0].resolved;
  changed["material"]["friction"] = 0.51;
  CHECK(sw::task_id(changed, 0) != sw::task_id(a.points[0].resolved, 0));
  CHECK(sw::task_id(a.points[0].resolved, 1) != sw::task_id(a.points[0].resolved, 0));
  json reseeded_config = a.points[0].resolved;
  reseeded_config["seed"] = 12345;
  CHECK(sw::task_id(reseeded_config, 0) == sw::task_id(a.points[0].resolved, 0));
}
