// The golden run: a small complete run (fill, plug removal, discharge; 300 cohesive disks,
// ~76000 steps) whose final state fingerprint and result JSON (wall-clock fields and the
// embedded config aside) are pinned in tests/data/, on every instruction-set path this CPU has.
// Any change that alters results fails here; it is then a model change, and the pinned data may
// follow it only under a new kModelVersion (engine/config.hpp):
//   CLOGMAP_REPIN_GOLDEN=1 build/clogmap_tests -tc='golden*'
// rewrites tests/data/golden_run.txt and golden_run_result.json, and refuses to while
// kModelVersion is still the version the old data was pinned under.
// The run's resolved config is pinned on its own (golden_run_config.json): a new key neutral at
// its default changes the config and nothing else, and is re-pinned without a model change by
//   CLOGMAP_REPIN_GOLDEN_CONFIG=1 build/clogmap_tests -tc='golden*'
// which still refuses while the state or the result differ.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>
#include <stdlib.h>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"
#include "engine/hash.hpp"
#include "engine/instruction_set.hpp"
#include "engine/run.hpp"

using namespace clogmap;

namespace {

const std::string kVersion = engine::kModelVersion;
const std::string kPinnedState = std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/golden_run.txt";
const std::string kPinnedResult = std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/golden_run_result.json";
const std::string kPinnedConfig = std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/golden_run_config.json";

// Strong gravity and capped fill times keep the run short while it still goes through every
// part of a step: a cohesive pile against the plug and the walls, springs at the friction cap,
// list rebuilds and re-sorts, disks removed below the throat.
config::json golden_config() {
  return config::resolve_run_json(config::json::object(),
                                  {"particles.count=300", "hopper.throat_length_m=0.002",
                                   "material.cohesion_N_per_m=0.02", "gravity_G=40", "fill.batch_fraction=1",
                                   "fill.max_time_s=0.004", "max_time_s=0.004", "seed=3"});
}

struct GoldenOutcome {
  std::string state_hex;  // fingerprint of the final state
  std::string result;     // result JSON without wall-clock fields and config, dump(1)
  std::string config;     // the config the result embeds, dump(1)
};

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string hex(std::uint64_t v) {
  std::ostringstream out;
  out << std::hex;
  out.width(16);
  out.fill('0');
  out << v;
  return out.str();
}

// The golden run on instruction-set path `path` (CLOGMAP_ISA, read when the simulation is set up).
GoldenOutcome golden_run(engine::InstructionSet path) {
  const config::json resolved = golden_config();
  engine::RunHooks hooks;
  hooks.capture_snapshots = true;
  const char* before = std::getenv("CLOGMAP_ISA");
  const std::string saved = before ? before : "";
  ::setenv("CLOGMAP_ISA", engine::to_string(path), 1);
  const engine::RunResult r = engine::run(config::to_run_config(resolved), hooks);
  before ? ::setenv("CLOGMAP_ISA", saved.c_str(), 1) : ::unsetenv("CLOGMAP_ISA");
  REQUIRE(r.snapshots.size() == 2);
  const engine::Snapshot& end = r.snapshots.back();
  // FNV-1a of the bits of every disk's x, then y, vx, vy, omega, in index order.
  std::uint64_t h = engine::kFnv1aOffsetBasis;
  for (const auto member : {&engine::SnapshotParticle::x_m, &engine::SnapshotParticle::y_m,
                            &engine::SnapshotParticle::vx_m_per_s, &engine::SnapshotParticle::vy_m_per_s,
                            &engine::SnapshotParticle::omega_rad_per_s})
    for (const engine::SnapshotParticle& p : end.particles) h = engine::fnv1a64(&(p.*member), sizeof(double), h);
  config::json j = config::result_to_json(r, resolved);
  j.erase("wall_time_s");
  j.erase("particle_steps_per_s");
  const config::json embedded = j.at("config");
  j.erase("config");
  return {hex(h) + " (" + std::to_string(end.particles.size()) + " disks, step " + std::to_string(end.step) + ")",
          j.dump(1) + "\n", embedded.dump(1) + "\n"};
}

struct Pinned {
  std::string model_version;
  std::map<std::string, std::string> state;  // path -> fingerprint line
  std::string result;
};

Pinned read_pinned() {
  Pinned p;
  std::ifstream in(kPinnedState);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    std::string rest;
    std::getline(words >> std::ws, rest);
    if (key == "model_version") p.model_version = rest;
    else if (key == "state") {
      const auto space = rest.find(' ');
      p.state[rest.substr(0, space)] = rest.substr(space + 1);
    }
  }
  p.result = file_text(kPinnedResult);
  return p;
}

void write_pinned(const std::map<std::string, GoldenOutcome>& outcomes) {
  std::ofstream out(kPinnedState);
  out << "# Pinned results of the golden run (tests/test_golden.cpp): the final state's fingerprint\n"
         "# per instruction-set path. Rewritten only together with a new kModelVersion.\n";
  out << "model_version " << kVersion << "\n";
  for (const auto& [path, outcome] : outcomes) out << "state " << path << " " << outcome.state_hex << "\n";
  std::ofstream(kPinnedResult) << outcomes.begin()->second.result;
  std::ofstream(kPinnedConfig) << outcomes.begin()->second.config;
}

}  // namespace

TEST_CASE("golden run: final state and result are the pinned ones, on every instruction-set path") {
  std::map<std::string, GoldenOutcome> outcomes;
  for (const engine::InstructionSet path : engine::available_instruction_sets())
    outcomes[engine::to_string(path)] = golden_run(path);
  for (const char* path : {"scalar", "avx2", "avx512"})
    if (!outcomes.count(path)) MESSAGE("skipped: this CPU cannot run the " << path << " path");
  const Pinned pinned = read_pinned();
  const bool repin = std::getenv("CLOGMAP_REPIN_GOLDEN") != nullptr;
  bool same = pinned.result == outcomes.begin()->second.result;
  for (const auto& [path, outcome] : outcomes) same = same && pinned.state.count(path) && pinned.state.at(path) == outcome.state_hex;
  if (repin) {
    if (!same && pinned.model_version == kVersion)
      FAIL("results differ from those pinned under model version " << pinned.model_version
                                                                   << ": bump kModelVersion (engine/config.hpp) first");
    if (!same || pinned.model_version != kVersion) write_pinned(outcomes);
    MESSAGE("golden data pinned under model version " << kVersion);
    return;
  }
  INFO("re-pin with CLOGMAP_REPIN_GOLDEN=1 only for a deliberate model change, under a new kModelVersion");
  REQUIRE_MESSAGE(pinned.model_version == engine::kModelVersion,
                  "kModelVersion is " << kVersion << " but the golden data is pinned under "
                                      << pinned.model_version);
  for (const auto& [path, outcome] : outcomes) {
    INFO("instruction-set path " << path);
    REQUIRE_MESSAGE(pinned.state.count(path) == 1, "no pinned state for this path");
    CHECK_MESSAGE(outcome.state_hex == pinned.state.at(path),
                  "final state changed under the same kModelVersion " << kVersion);
    CHECK_MESSAGE(outcome.result == pinned.result,
                  "result JSON changed under the same kModelVersion " << kVersion);
  }
}

TEST_CASE("golden run: the config it runs is the pinned one") {
  const GoldenOutcome outcome = golden_run(engine::available_instruction_sets().front());
  const Pinned pinned = read_pinned();
  // Only a config whose run is unchanged may be re-pinned on its own.
  const bool results_same = pinned.model_version == kVersion && outcome.result == pinned.result &&
                            pinned.state.count(engine::to_string(engine::available_instruction_sets().front())) &&
                            pinned.state.at(engine::to_string(engine::available_instruction_sets().front())) == outcome.state_hex;
  if (std::getenv("CLOGMAP_REPIN_GOLDEN_CONFIG") != nullptr) {
    REQUIRE_MESSAGE(results_same, "the run itself changed: that is a model change (CLOGMAP_REPIN_GOLDEN, new kModelVersion)");
    std::ofstream(kPinnedConfig) << outcome.config;
    MESSAGE("golden config re-pinned; the state and the result are unchanged");
    return;
  }
  INFO("a key added or a default moved: if the golden state and result are unchanged, re-pin the config alone with "
       "CLOGMAP_REPIN_GOLDEN_CONFIG=1");
  CHECK(outcome.config == file_text(kPinnedConfig));
}
