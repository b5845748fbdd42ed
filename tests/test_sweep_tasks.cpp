// Task expansion: Cartesian product order, stable unique ids, seeds derived from base seed + id.
#include <doctest/doctest.h>

#include <fstream>
#include <iterator>
#include <set>

#include "config/json_path.hpp"
#include "config/run_config_json.hpp"
#include "engine/hash.hpp"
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
  // SplitMix64's first outputs from state 0 (Vigna's reference), and the engine's generator
  // seeds itself with the same function.
  CHECK(sw::splitmix64(0) == 0xe220a8397b1dcdafull);
  CHECK(sw::splitmix64(0x9e3779b97f4a7c15ull) == 0x6e789e6aa1b965f4ull);
  CHECK(clogmap::engine::splitmix64(0) == sw::splitmix64(0));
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
  // Low gravity runs longer: fill and drain times, so the expected cost, scale as g^-1/2; the
  // worst case (a run to its time cap) costs more than the expected run.
  CHECK(set.tasks[9].expected_cost_s == doctest::Approx(set.tasks[0].expected_cost_s / std::sqrt(0.16)));
  CHECK(set.tasks[0].worst_cost_s > set.tasks[0].expected_cost_s);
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

namespace {

void erase_path(json& tree, const std::string& dotted) {
  const std::size_t dot = dotted.rfind('.');
  json* parent = dot == std::string::npos ? &tree : clogmap::config::find_path(tree, dotted.substr(0, dot));
  REQUIRE(parent != nullptr);
  parent->erase(dot == std::string::npos ? dotted : dotted.substr(dot + 1));
}

// Every leaf of `node` (dotted path -> a changed copy of the whole config), the seed excepted.
void each_changed_leaf(const json& root, const json& node, const std::string& path,
                       std::vector<std::pair<std::string, json>>& out) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items())
      if (!(path.empty() && key == "seed")) each_changed_leaf(root, value, path.empty() ? key : path + "." + key, out);
    return;
  }
  json changed = root;
  json* leaf = &changed;
  std::size_t start = 0;
  for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1)
    leaf = &(*leaf)[path.substr(start, dot - start)];
  json& value = (*leaf)[path.substr(start)];
  if (value.is_boolean()) value = !value.get<bool>();
  else if (value.is_number_integer()) value = value.get<std::int64_t>() + 1;
  else if (value.is_number()) value = value.get<double>() * 1.5 + 1.0;
  else if (value.is_string()) value = value.get<std::string>() + "_other";
  else if (value.is_array()) value.push_back(value.empty() ? json(1) : value.back());
  else value = 1;
  out.emplace_back(path, std::move(changed));
}

}  // namespace

TEST_CASE("sweep tasks: every key of the resolved config that can change a run changes the task id") {
  // A key erased from the identity (as neutral keys are at their default) must still count
  // once it is set: two sweeps that differ in it must never share ids or journal answers.
  const sw::TaskSet a = sw::expand_tasks(spec_of(kSpec));
  const json& resolved = a.points[0].resolved;
  std::vector<std::pair<std::string, json>> changes;
  each_changed_leaf(resolved, resolved, "", changes);
  REQUIRE(changes.size() > 30);
  const std::uint64_t id = sw::task_id(resolved, 0);
  std::size_t neutral_changed = 0;
  for (const auto& [path, changed] : changes) {
    CAPTURE(path);
    CHECK(sw::task_id(changed, 0) != id);
    for (const sw::NeutralKey& key : sw::neutral_keys()) neutral_changed += path == key.path ? 1 : 0;
  }
  CHECK(neutral_changed == sw::neutral_keys().size());
}

TEST_CASE("neutral keys: at their default no part of the id, named in docs/sweep.md") {
  const sw::TaskSet a = sw::expand_tasks(spec_of(kSpec));
  const json& resolved = a.points[0].resolved;
  std::ifstream in(std::string(CLOGMAP_SOURCE_DIR) + "/docs/sweep.md");
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE_FALSE(sw::neutral_keys().empty());
  for (const sw::NeutralKey& key : sw::neutral_keys()) {
    CAPTURE(key.path);
    const json* value = clogmap::config::find_path(resolved, key.path);
    REQUIRE(value != nullptr);
    CHECK(*value == key.default_value);  // every resolved config carries it, at its default here
    json without = resolved;
    erase_path(without, key.path);
    CHECK(sw::task_id(without, 0) == sw::task_id(resolved, 0));
    std::string quoted = "`";
    quoted.append(key.path).push_back('`');
    CHECK(docs.find(quoted) != std::string::npos);
  }
}

TEST_CASE("canonical text: sorted keys, no spaces, shortest round-trip doubles in a fixed layout") {
  using clogmap::config::canonical_dump;
  const json value = json::parse(R"({"b": [1, -2, 18446744073709551615, true, null], "a": {"z": "q\"\\\n\u0001", "y": 0.5}})");
  CHECK(canonical_dump(value) == R"({"a":{"y":0.5,"z":"q\"\\\n\u0001"},"b":[1,-2,18446744073709551615,true,null]})");
  const std::pair<double, const char*> doubles[] = {
      {1.0, "1.0"},         {0.16, "0.16"},       {1e-4, "0.0001"},        {1e-5, "1e-05"},
      {1.5e20, "1.5e+20"},  {-0.0, "-0.0"},       {0.0, "0.0"},            {123456.0, "123456.0"},
      {1e14, "100000000000000.0"}, {1e15, "1e+15"}, {0.1 + 0.2, "0.30000000000000004"},
      {5.284e-9, "5.284e-09"}, {1.7976931348623157e308, "1.7976931348623157e+308"}, {5e-324, "5e-324"}};
  for (const auto& [number, text] : doubles) {
    CAPTURE(text);
    CHECK(canonical_dump(json(number)) == text);
    CHECK(json::parse(canonical_dump(json(number))).get<double>() == number);  // round trip
    CHECK(canonical_dump(json(number)) == json(number).dump());  // as the definition ids used before
  }
}

TEST_CASE("canonical text: ids of journals written before it existed are unchanged") {
  // tests/data/task_ids_v1.json: resolved configs (smoke and fig11 grid points, and one with
  // exponents, 17-digit and integral doubles) with the ids the nlohmann::json dump() gave.
  std::ifstream in(std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/task_ids_v1.json");
  const json cases = json::parse(in);
  REQUIRE(cases.size() == 3);
  for (const json& c : cases) {
    std::uint64_t id = 0;
    REQUIRE(sw::parse_hex64(c["id"].get<std::string>(), id));
    // The pinned ids were written under model version 4; a version bump changes every id on
    // purpose, so the canonical text is checked under the version they were made with.
    json identity = c["config"];
    identity.erase("seed");
    CHECK(sw::fnv1a64(clogmap::config::canonical_dump(identity) + "\nrepetition=" +
                      std::to_string(c["repetition"].get<int>()) + "\nmodel=4") == id);
  }
  // Every task of the shipped examples, against the old definition computed here.
  for (const char* name : {"default", "fig10", "fig11", "earth-moon", "smoke"}) {
    const sw::TaskSet set = sw::expand_tasks(sw::load_spec(std::string(CLOGMAP_SOURCE_DIR) + "/examples/" + name + ".json"));
    for (const sw::Task& t : set.tasks) {
      json identity = set.points[t.point].resolved;
      identity.erase("seed");
      // Added since and neutral at their defaults: not part of the old identity.
      for (const sw::NeutralKey& key : sw::neutral_keys()) {
        REQUIRE(clogmap::config::find_path(identity, key.path) != nullptr);
        REQUIRE(*clogmap::config::find_path(identity, key.path) == key.default_value);
        erase_path(identity, key.path);
      }
      const std::uint64_t old_id = sw::fnv1a64(identity.dump() + "\nrepetition=" + std::to_string(t.repetition) +
                                               "\nmodel=" + clogmap::engine::kModelVersion);
      CHECK(t.id == old_id);
    }
  }
}
