// Sweep spec parsing and validation: the malformed corpus in tests/data/bad_specs is rejected
// through the binary with one line naming the JSON path, exit 2 and no output folder.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "config/run_config_json.hpp"
#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"
#include "tests/sweep_test_support.hpp"

namespace {

using clogmap::config::InputError;
using clogmap::sweep::json;
namespace fs = std::filesystem;
namespace t = clogmap::sweep_test;

const fs::path kBadSpecs = fs::path(CLOGMAP_SOURCE_DIR) / "tests" / "data" / "bad_specs";

std::vector<std::pair<std::string, std::string>> corpus() {
  std::vector<std::pair<std::string, std::string>> cases;
  std::ifstream in(kBadSpecs / "expected.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t tab = line.find('\t');
    cases.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  }
  return cases;
}

std::string error_of(const json& spec) {
  try {
    clogmap::sweep::expand_tasks(clogmap::sweep::parse_spec(spec));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE(
    "sweep spec: every malformed spec of the corpus is rejected by the binary with one line naming the path and exit 2 "
    "and nothing written") {
  const auto cases = corpus();
  REQUIRE(cases.size() >= 25);
  t::TempDir tmp;
  // An existing folder must stay exactly as it was, too (checked on every 4th case).
  fs::create_directories(tmp / "existing");
  t::write_text(tmp / "existing" / "keep.txt", "untouched");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [file, expected] = cases[i];
    CAPTURE(file);
    const t::Result fresh =
        t::run({CLOGMAP_BINARY, "sweep", (kBadSpecs / file).string(), "--out", (tmp / "out").string()}, tmp.path());
    CHECK(fresh.status == 2);
    CHECK(fresh.err.find(expected) != std::string::npos);
    CHECK(fresh.err.find("clogmap sweep: ") == 0);
    CHECK(std::count(fresh.err.begin(), fresh.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(tmp / "out"));
    CHECK_FALSE(fs::exists(tmp / "results"));  // nor the default results/<name>/

    if (i % 4 != 0) continue;  // an existing folder: a sample of the corpus keeps the test fast
    const t::Result existing = t::run(
        {CLOGMAP_BINARY, "sweep", (kBadSpecs / file).string(), "--out", (tmp / "existing").string()}, tmp.path());
    CHECK(existing.status == 2);
    CHECK(std::distance(fs::directory_iterator(tmp / "existing"), fs::directory_iterator{}) == 1);
    CHECK(t::read_file(tmp / "existing" / "keep.txt") == "untouched");
  }
}

TEST_CASE("sweep spec: --validate only checks and a missing spec file is bad input") {
  t::TempDir tmp;
  const fs::path smoke = fs::path(CLOGMAP_SOURCE_DIR) / "examples" / "smoke.json";
  const t::Result ok = t::run({CLOGMAP_BINARY, "sweep", smoke.string(), "--validate"}, tmp.path(), tmp.path());
  CHECK(ok.status == 0);
  CHECK(ok.out.find("4 grid points x 2 repetitions = 8 tasks") != std::string::npos);
  CHECK_FALSE(fs::exists(tmp / "results"));
  const t::Result missing = t::run({CLOGMAP_BINARY, "sweep", (tmp / "nope.json").string()}, tmp.path(), tmp.path());
  CHECK(missing.status == 2);
  CHECK(missing.err.find("nope.json: cannot open file") != std::string::npos);
}

TEST_CASE("sweep spec: defaults and ranges and canonical form") {
  const json doc = json::parse(R"({"name": "r", "grid": {"gravity_G": {"log": [0.01, 1, 3]},
      "material.cohesion_N_per_m": {"linear": [0, 0.1, 5]}}})");
  const clogmap::sweep::SweepSpec spec = clogmap::sweep::parse_spec(doc);
  CHECK(spec.repetitions == 16);
  CHECK(spec.seed == 1);
  REQUIRE(spec.grid.size() == 2);
  CHECK(spec.grid[0].path == "gravity_G");  // canonical (sorted) axis order
  REQUIRE(spec.grid[0].values.size() == 3);
  CHECK(spec.grid[0].values[0].get<double>() == 0.01);  // ends exact
  CHECK(spec.grid[0].values[1].get<double>() == doctest::Approx(0.1).epsilon(1e-12));
  CHECK(spec.grid[0].values[2].get<double>() == 1.0);
  CHECK(spec.grid[1].values.size() == 5);
  CHECK(spec.grid[1].values[4].get<double>() == 0.1);
  CHECK(spec.hash.size() == 16);
  // Neither "$schema" nor the spec_hash a sweep writes into DIR/spec.json changes the identity
  // of a sweep; a spec_hash that does not match the content (an edited DIR/spec.json) is refused.
  json with_schema = doc;
  with_schema["$schema"] = "../schemas/sweep.schema.json";
  with_schema["spec_hash"] = spec.hash;
  CHECK(clogmap::sweep::parse_spec(with_schema).hash == spec.hash);
  with_schema["spec_hash"] = "0000000000000000";
  CHECK(error_of(with_schema).rfind("spec_hash: \"0000000000000000\" is not the hash of this spec", 0) == 0);
  json other = doc;
  other["repetitions"] = 4;
  CHECK(clogmap::sweep::parse_spec(other).hash != spec.hash);
}

TEST_CASE("sweep spec: a preset can be an axis and errors in combinations name the axis value") {
  CHECK(error_of(json::parse(R"({"name": "p", "grid": {"preset": ["fast", "paper"]}})")).empty());
  // A hidden or option-like folder name is refused with the rule that refuses it.
  CHECK(error_of(json::parse(R"({"name": ".hidden", "grid": {}})")).find("not start with . or -") != std::string::npos);
  CHECK(error_of(json::parse(R"({"name": "p", "grid": {"preset": ["fast", "slow"]}})")).find("grid.preset[1]: ") == 0);
}

// Every sweep spec the repository ships: examples/, the validation suite's validate/specs/ and
// the science sweeps' science/specs/.
static std::vector<std::string> shipped_specs() {
  std::vector<std::string> files;
  for (const char* folder : {"/examples", "/validate/specs", "/science/specs"})
    for (const auto& entry : std::filesystem::directory_iterator(std::string(CLOGMAP_SOURCE_DIR) + folder))
      if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST_CASE("sweep spec: the built-in default equals examples/default.json and every shipped spec is valid") {
  const json file = clogmap::config::read_json_file(std::string(CLOGMAP_SOURCE_DIR) + "/examples/default.json");
  CHECK(clogmap::sweep::parse_spec(file).hash == clogmap::sweep::parse_spec(clogmap::sweep::default_spec_json()).hash);
  const auto files = shipped_specs();
  CHECK(files.size() >= 10);
  for (const std::string& path : files) {
    CAPTURE(path);
    const auto spec = clogmap::sweep::load_spec(path);
    CHECK_NOTHROW(clogmap::sweep::expand_tasks(spec));
  }
}

TEST_CASE(
    "sweep spec: schemas/sweep.schema.json documents exactly the keys the parser takes with its defaults and limits") {
  const json schema = clogmap::config::read_json_file(std::string(CLOGMAP_SOURCE_DIR) + "/schemas/sweep.schema.json");
  const json& props = schema["properties"];
  std::set<std::string> keys;
  for (const auto& [key, value] : props.items()) {
    keys.insert(key);
    CAPTURE(key);
    CHECK(value.contains("description"));
  }
  CHECK(keys ==
        std::set<std::string>{"$schema", "spec_hash", "name", "description", "base", "grid", "repetitions", "seed",
                              "boundary"});
  CHECK(schema["required"] == json({"name", "grid"}));
  const clogmap::sweep::SweepSpec defaults = clogmap::sweep::parse_spec(json::parse(R"({"name": "d", "grid": {}})"));
  CHECK(props["repetitions"]["default"] == defaults.repetitions);
  CHECK(props["repetitions"]["maximum"] == clogmap::sweep::kMaxRepetitions);
  CHECK(props["seed"]["default"] == defaults.seed);
  CHECK(props["seed"]["maximum"] == clogmap::sweep::kMaxSeed);
  // The boundary block's keys and defaults, as the parser fills them into the canonical spec.
  const clogmap::sweep::SweepSpec searched = clogmap::sweep::parse_spec(json::parse(
      R"({"name": "b", "grid": {}, "boundary": {"axis": "material.cohesion_N_per_m", "range": [1e-4, 1]}})"));
  const json& block = props["boundary"]["properties"];
  std::set<std::string> block_keys;
  for (const auto& [key, value] : block.items()) {
    block_keys.insert(key);
    CAPTURE(key);
    CHECK(value.contains("description"));
    CHECK(searched.canonical["boundary"].contains(key));
    if (value.contains("default")) CHECK(value["default"] == searched.canonical["boundary"][key]);
  }
  CHECK(block_keys.size() == searched.canonical["boundary"].size());
  CHECK(props["boundary"]["required"] == json({"axis", "range"}));
  CHECK_FALSE(searched.canonical.contains("repetitions"));
  for (const std::string& file : shipped_specs()) {
    const json example = clogmap::config::read_json_file(file);
    for (const auto& [key, value] : example.items()) {
      CAPTURE(file);
      CAPTURE(key);
      CHECK(keys.count(key) == 1);
    }
  }
}

TEST_CASE("sweep spec: a grid spec's hash is unchanged and a boundary search's identity leaves out only its stop keys") {
  // Folders written before a search's identity existed: their spec.json's spec_hash must still
  // be the spec's hash, or they could not be resumed (a grid sweep's identity is that hash).
  const clogmap::sweep::SweepSpec grid =
      clogmap::sweep::load_spec(std::string(CLOGMAP_SOURCE_DIR) + "/docs/gallery/runs/grid-default/spec.json");
  CHECK(grid.hash == "777235f4994e88c1");
  CHECK(grid.identity == grid.hash);
  const std::string search_file = std::string(CLOGMAP_SOURCE_DIR) + "/docs/gallery/runs/default/spec.json";
  const clogmap::sweep::SweepSpec search = clogmap::sweep::load_spec(search_file);
  CHECK(search.hash == "31252784fc9787c6");
  CHECK(search.identity.size() == 16);
  CHECK(search.identity != search.hash);

  json doc = clogmap::config::read_json_file(search_file);
  doc.erase("spec_hash");
  const auto with = [&](const std::string& pointer, const json& value) {
    json changed = doc;
    changed[json::json_pointer(pointer)] = value;
    return clogmap::sweep::parse_spec(changed);
  };
  for (const auto& [pointer, value] :
       std::vector<std::pair<std::string, json>>{{"/boundary/max_runs_per_point", 24},
                                                 {"/boundary/relative_precision", 0.125}}) {
    CAPTURE(pointer);
    const clogmap::sweep::SweepSpec stop = with(pointer, value);
    CHECK(stop.hash != search.hash);
    CHECK(stop.identity == search.identity);
  }
  for (const auto& [pointer, value] : std::vector<std::pair<std::string, json>>{
           {"/boundary/batch", 3},
           {"/boundary/range", {1e-5, 0.1}},
           {"/boundary/probability", 0.4},
           {"/boundary/scale", "linear"},
           {"/boundary/axis", "material.friction"},
           {"/grid/gravity_G", {1.0}},
           {"/base/particles/count", 150},
           {"/seed", 2},
           {"/name", "other"}}) {
    CAPTURE(pointer);
    CHECK(with(pointer, value).identity != search.identity);
  }
  json more = clogmap::config::read_json_file(std::string(CLOGMAP_SOURCE_DIR) + "/docs/gallery/runs/grid-default/spec.json");
  more.erase("spec_hash");
  more["repetitions"] = 8;
  CHECK(clogmap::sweep::parse_spec(more).identity != grid.identity);
}

TEST_CASE("sweep spec: the JKR model over a cohesion axis is judged at each task, not in a base without cohesion") {
  // The base's cohesion is 0, where JKR and DMT are one law; the searched or swept cohesion is not.
  CHECK(error_of(json::parse(R"({"name": "j", "base": {"material": {"cohesion_model": "jkr"}}, "grid": {},
      "boundary": {"axis": "material.cohesion_N_per_m", "range": [1e-4, 1e-2]}})"))
            .empty());
  CHECK(error_of(json::parse(R"({"name": "j", "base": {"material": {"cohesion_model": "jkr"}},
      "grid": {"material.cohesion_N_per_m": [1e-3, 1e-2]}})"))
            .empty());
  t::TempDir tmp;
  t::write_text(tmp / "zero_end.json", R"({"name": "j", "base": {"material": {"cohesion_model": "jkr"}}, "grid": {},
      "boundary": {"axis": "material.cohesion_N_per_m", "range": [0, 1e-2], "scale": "linear"}})");
  const t::Result zero_end =
      t::run({CLOGMAP_BINARY, "sweep", (tmp / "zero_end.json").string(), "--validate", "--out", (tmp / "o").string()},
             tmp.path());
  CHECK(zero_end.status == 2);
  CHECK(zero_end.err.find("boundary.range[0]: material.cohesion_model has no effect under material.cohesion_N_per_m=0") !=
        std::string::npos);
  // Any other inert base key is still the base's error, named under base.
  CHECK(error_of(json::parse(R"({"name": "j", "base": {"particles": {"diameter": {"sigma": 0.5}}}, "grid": {},
      "boundary": {"axis": "material.cohesion_N_per_m", "range": [1e-4, 1e-2]}})"))
            .rfind("base.particles.diameter.sigma: has no effect under", 0) == 0);
  // A point without any cohesion is named with its axis value; without a cohesion axis it is the base's error.
  CHECK(error_of(json::parse(R"({"name": "j", "base": {"material": {"cohesion_model": "jkr"}},
      "grid": {"material.cohesion_N_per_m": [0, 1e-2]}})"))
            .find("material.cohesion_model") != std::string::npos);
  CHECK(error_of(json::parse(R"({"name": "j", "base": {"material": {"cohesion_model": "jkr"}},
      "grid": {"gravity_G": [1, 0.5]}})"))
            .rfind("base.material.cohesion_model: has no effect under", 0) == 0);
}
