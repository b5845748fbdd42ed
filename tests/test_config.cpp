// Run config: resolution order, presets, and bad input (one line naming the key, exit 2,
// nothing written).
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "config/json_path.hpp"
#include "config/run_config_json.hpp"
#include "engine/material.hpp"
#include "engine/filled_hopper.hpp"
#include "engine/run.hpp"
#include "test_helpers.hpp"

using namespace clogmap;

TEST_CASE("resolution order: defaults, preset, file keys, then each --set in order") {
  const config::json user = {{"preset", "paper"}, {"material", {{"friction", 0.3}}}, {"gravity_G", 0.16}};
  const config::json r = config::resolve_run_json(user, {"gravity_G=0.38", "material.friction=0.7", "gravity_G=0.5"});
  CHECK(r["preset"] == "paper");
  CHECK(r["particles"]["diameter"]["min_m"].get<double>() == 0.005e-3);  // from the preset
  CHECK(r["material"]["friction"].get<double>() == 0.7);
  CHECK(r["gravity_G"].get<double>() == 0.5);
  CHECK(r["material"]["restitution"].get<double>() == 0.5);  // default

  SUBCASE("a --set preset chooses the preset, and file keys still override it") {
    const config::json f = {{"particles", {{"diameter", {{"max_m", 0.4e-3}}}}}};
    const config::json p = config::resolve_run_json(f, {"preset=paper"});
    CHECK(p["preset"] == "paper");
    CHECK(p["particles"]["diameter"]["min_m"].get<double>() == 0.005e-3);
    CHECK(p["particles"]["diameter"]["max_m"].get<double>() == 0.4e-3);
  }
}

TEST_CASE("auto dt is ~1e-7 s for fast and ~5e-9 s for paper (docs/model.md §3)") {
  const auto fast = config::to_run_config(config::resolve_run_json(config::json::object()));
  const auto paper = config::to_run_config(config::resolve_run_json({{"preset", "paper"}}));
  CHECK(engine::auto_time_step(fast) == doctest::Approx(1.06e-7).epsilon(0.05));
  CHECK(engine::auto_time_step(paper) > 3e-9);
  CHECK(engine::auto_time_step(paper) < 7e-9);
  // The paper's own dt is stable for R_min = 0.05 mm (fast) but not for paper sizes.
  CHECK(1.1359e-7 < engine::stable_time_step(fast));
  CHECK(1.1359e-7 > engine::stable_time_step(paper));
}

TEST_CASE("a dt above the stable bound: the config reader and the engine refuse it in the same words") {
  engine::RunConfig c = config::to_run_config(config::resolve_run_json(config::json{{"dt_s", 1e-6}, {"force_dt", true}}));
  CHECK(engine::dt_refusal(c).empty());  // forced: runs
  c.force_dt = false;
  const std::string refusal = engine::dt_refusal(c);
  REQUIRE(refusal.find("exceeds the stable bound") != std::string::npos);
  CHECK(refusal.rfind("1e-06 s", 0) == 0);
  CHECK_THROWS_WITH(config::to_run_config(config::resolve_run_json(config::json{{"dt_s", 1e-6}})),
                    ("dt_s: " + refusal).c_str());
  CHECK_THROWS_WITH(engine::fill_only(c), ("dt_s: " + refusal).c_str());
  c.dt_s = 0.5 * engine::stable_time_step(c);
  CHECK(engine::dt_refusal(c).empty());
}

TEST_CASE("cohesion given as a LAMMPS surface energy is doubled (phi = 2 gamma)") {
  const auto c = config::to_run_config(config::resolve_run_json(
      {{"material", {{"cohesion_N_per_m", 0.01}, {"cohesion_input", "lammps_surface_energy"}}}}));
  CHECK(c.material.cohesion_N_per_m == doctest::Approx(0.02));
  CHECK(c.material.wall_cohesion_N_per_m == doctest::Approx(0.02));
}

TEST_CASE("bad configs: one line naming the key, exit status 2, nothing written") {
  const std::string dir = test::scratch_dir("bad_config");
  struct Case {
    const char* name;
    const char* json;
    const char* key;
  };
  const Case cases[] = {
      {"unknown key", R"({"material": {"frictoin": 0.5}})", "material.frictoin"},
      {"wrong type", R"({"particles": {"count": "many"}})", "particles.count"},
      {"negative radius", R"({"particles": {"diameter": {"min_m": -1e-4}}})", "particles.diameter.min_m"},
      {"dt above the stable bound", R"({"dt_s": 1e-6})", "dt_s"},
      {"orifice wider than the hopper", R"({"hopper": {"orifice_m": 0.03}})", "hopper.orifice_m"},
      {"unknown preset", R"({"preset": "slow"})", "preset"},
      {"restitution out of range", R"({"material": {"restitution": 1.5}})", "material.restitution"},
      {"gravity zero", R"({"gravity_G": 0})", "gravity_G"},
      {"bad enum", R"({"damping": {"mode": "viscous"}})", "damping.mode"},
      {"truncated JSON", R"({"gravity_G": 1.0)", "bad.json"},
      // Configs the fill could not fill: before, each ran for ever in the fill's insertion.
      {"sizes in mm typed as metres", R"({"particles": {"diameter": {"min_m": 0.1, "max_m": 0.3, "median_m": 0.2}}})",
       "particles.diameter"},
      {"a disk as wide as the orifice", R"({"hopper": {"orifice_m": 0.3e-3}})", "particles.diameter"},
      {"more disks than the hopper holds", R"({"particles": {"count": 1000000}})", "particles.count"},
      {"a key given twice", R"({"material": {"friction": 0.5, "friction": 0.6}})", "duplicate key \"material.friction\""},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const std::string config_path = dir + "/bad.json", out = dir + "/result.json";
    std::ofstream(config_path) << c.json;
    const auto r = test::run_command(test::binary() + " run " + config_path + " --out " + out);
    CHECK(r.exit_status == 2);
    CHECK(r.output.find(c.key) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  SUBCASE("a bad --set names its key too") {
    const auto r = test::run_command(test::binary() + " run --set hopper.widht_m=1 --out " + dir + "/x.json");
    CHECK(r.exit_status == 2);
    CHECK(r.output.find("hopper.widht_m") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir + "/x.json"));
  }
}

namespace {

// Every leaf key path of a config tree, "a.b.c".
void leaf_paths(const config::json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      leaf_paths(value, path, out);
    } else {
      out.push_back(path);
    }
  }
}

void schema_paths(const config::json& schema, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [key, value] : schema["properties"].items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    REQUIRE_MESSAGE(value.contains("description"), path);
    if (value.value("type", "") == "object") {
      schema_paths(value, path, out);
    } else {
      out.push_back(path);
      CHECK_MESSAGE(value.contains("default"), path);
    }
  }
}

}  // namespace

TEST_CASE("schemas/run.schema.json documents exactly the config keys, with their defaults") {
  std::ifstream in(std::string(CLOGMAP_SOURCE_DIR) + "/schemas/run.schema.json");
  const config::json schema = config::json::parse(in);
  std::vector<std::string> documented, actual;
  schema_paths(schema, "", documented);
  leaf_paths(config::default_run_json(), "", actual);
  std::sort(documented.begin(), documented.end());
  std::sort(actual.begin(), actual.end());
  CHECK(documented == actual);
  // Defaults in the schema are the built-in ones (the fast preset).
  const config::json defaults = config::default_run_json();
  for (const std::string& path : actual) {
    config::json node = schema;
    config::json value = defaults;
    for (const std::string& key : config::split_path(path)) {
      node = node["properties"][key];
      value = value[key];
    }
    CAPTURE(path);
    if (value.is_number()) {
      CHECK(node["default"].get<double>() == doctest::Approx(value.get<double>()));
    } else {
      CHECK(node["default"] == value);
    }
  }
}

TEST_CASE("clogmap run: --set takes one value each, so a config file may follow it") {
  const std::string dir = test::scratch_dir("set_then_file");
  std::ofstream(dir + "/c.json") << R"({"particles": {"count": 40}, "hopper": {"throat_length_m": 0.002}})";
  const auto r = test::run_command(test::binary() + " run --set max_time_s=0.0005 " + dir +
                                   "/c.json --set seed=3 --out " + dir + "/r.json");
  REQUIRE(r.exit_status == 0);
  std::ifstream in(dir + "/r.json");
  const config::json result = config::json::parse(in);
  CHECK(result["n_particles"] == 40);
  CHECK(result["seed"] == 3);
  CHECK(result["config"]["max_time_s"].get<double>() == 0.0005);
}

namespace {

// The InputError of resolving `user` with `sets`, or "" when it resolves.
std::string resolve_error(const config::json& user, const std::vector<std::string>& sets = {}) {
  try {
    config::resolve_run_json(user, sets);
  } catch (const config::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("no key silently ignored: a key without effect under the chosen mode is refused, naming key and mode") {
  struct Case {
    std::vector<std::string> sets;
    const char* key;
    const char* mode;
  };
  const Case cases[] = {
      {{"damping.gamma_n_from=paper_formula"}, "damping.gamma_n_from", "damping.mode=restitution"},
      {{"damping.reference_speed_m_per_s=0.3"}, "damping.reference_speed_m_per_s", "damping.mode=restitution"},
      {{"damping.reference_radius_m=1e-4"}, "damping.reference_radius_m", "damping.mode=restitution"},
      {{"damping.gamma_n_per_m_s=1e9"}, "damping.gamma_n_per_m_s", "damping.mode=restitution"},
      {{"particles.diameter.sigma=0.5"}, "particles.diameter.sigma", "distribution=uniform_diameter"},
      {{"particles.diameter.median_m=2.5e-4"}, "particles.diameter.median_m", "distribution=uniform_diameter"},
      {{"particles.diameter.table=[[2e-4, 1]]"}, "particles.diameter.table", "distribution=uniform_diameter"},
      {{"particles.diameter.distribution=monodisperse", "particles.diameter.min_m=5e-5"},
       "particles.diameter.min_m", "distribution=monodisperse"},
      {{"particles.diameter.distribution=table", "particles.diameter.table=[[2e-4, 1]]",
        "particles.diameter.table_basis=number", "particles.diameter.max_m=5e-4"},
       "particles.diameter.max_m", "distribution=table"},
      {{"particles.diameter.distribution=lognormal", "particles.diameter.table=[[2e-4, 1]]"},
       "particles.diameter.table", "distribution=lognormal"},
      {{"damping.mode=lammps_hertz_history", "damping.gamma_n_per_m_s=1e9", "damping.reference_speed_m_per_s=1"},
       "damping.reference_speed_m_per_s", "damping.gamma_n_per_m_s given"},
      {{"damping.mode=lammps_hertz_history", "damping.gamma_n_per_m_s=1e9", "material.restitution=0.7"},
       "material.restitution", "damping.gamma_n_per_m_s given"},
      {{"damping.mode=lammps_hertz_history", "damping.gamma_n_from=paper_formula",
        "damping.reference_speed_m_per_s=1"},
       "damping.reference_speed_m_per_s", "damping.gamma_n_from=paper_formula"},
      {{"force_dt=true"}, "force_dt", "dt_s=auto"},
      {{"material.rolling_friction=0.1"}, "material.rolling_friction", "material.rolling_resistance=\"none\""},
      {{"material.rolling_stiffness_N_per_m=10"}, "material.rolling_stiffness_N_per_m",
       "material.rolling_resistance=\"none\""},
      {{"material.cohesion_model=jkr"}, "material.cohesion_model", "material.cohesion_N_per_m=0"},
      {{"material.cohesion_model=jkr", "material.wall_cohesion_N_per_m=0"}, "material.cohesion_model",
       "material.cohesion_N_per_m=0"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.key);
    const std::string error = resolve_error(config::json::object(), c.sets);
    CHECK(error.rfind(std::string(c.key) + ": has no effect under ", 0) == 0);
    CHECK(error.find(c.mode) != std::string::npos);
    CHECK(error.find('\n') == std::string::npos);
  }
  // A config file is held to the same rule as --set.
  CHECK(resolve_error({{"particles", {{"diameter", {{"sigma", 0.5}}}}}}).rfind("particles.diameter.sigma:", 0) == 0);
  // Where the mode uses them they are fine, and so is any key at its default under any mode.
  CHECK(resolve_error(config::json::object(), {"particles.diameter.distribution=lognormal", "particles.diameter.sigma=0.5"}).empty());
  CHECK(resolve_error(config::json::object(), {"damping.mode=lammps_hertz_history", "damping.reference_speed_m_per_s=0.3"}).empty());
  CHECK(resolve_error(config::json::object(), {"particles.diameter.sigma=0.3", "damping.gamma_n_from=auto", "force_dt=false",
                           "damping.reference_speed_m_per_s=0.1"})
            .empty());
  // The preset's value is the default: paper's min_m under monodisperse is not the user's.
  CHECK(resolve_error({{"preset", "paper"}}, {"particles.diameter.distribution=monodisperse"}).empty());
  CHECK(resolve_error(config::json::object(), {"dt_s=1e-8", "force_dt=true"}).empty());
  // JKR acts wherever there is a work of adhesion: between disks, or only at the walls.
  CHECK(resolve_error(config::json::object(), {"material.cohesion_model=jkr", "material.cohesion_N_per_m=1e-3"}).empty());
  CHECK(resolve_error(config::json::object(), {"material.cohesion_model=jkr", "material.wall_cohesion_N_per_m=1e-3"})
            .empty());
}

TEST_CASE("--seed and --set seed= apply in command-line order, like every --set") {
  const std::string dir = test::scratch_dir("seed_order");
  const std::string run = test::binary() + " run --set particles.count=20 --set hopper.throat_length_m=0.002 "
                                           "--set max_time_s=0.0001 --set fill.max_time_s=0.01";
  for (const auto& [args, seed] : {std::pair<std::string, int>{"--seed 5 --set seed=7", 7},
                                   {"--set seed=7 --seed 5", 5},
                                   {"--seed 5 --set seed=7 --seed 9", 9}}) {
    CAPTURE(args);
    const auto r = test::run_command(run + " " + args + " --out " + dir + "/r.json");
    REQUIRE_MESSAGE(r.exit_status == 0, r.output);
    std::ifstream in(dir + "/r.json");
    CHECK(config::json::parse(in)["seed"] == seed);
  }
}

TEST_CASE("a result's config holds the dt_s and max_time_s used and reruns the same run bit for bit") {
  const std::string dir = test::scratch_dir("rerun_config");
  const auto first = test::run_command(test::binary() +
                                       " run --set particles.count=40 --set hopper.throat_length_m=0.002 "
                                       "--set material.cohesion_N_per_m=0.002 --seed 4 --out " + dir + "/a.json");
  REQUIRE_MESSAGE(first.exit_status == 0, first.output);
  config::json a = config::json::parse(std::ifstream(dir + "/a.json"));
  CHECK(a["config"]["dt_s"].is_number());
  CHECK(a["config"]["dt_s"] == a["dt_s"]);
  CHECK(a["config"]["max_time_s"].is_number());
  CHECK(a["config"]["max_time_s"] == a["max_time_s"]);
  std::ofstream(dir + "/config.json") << a["config"].dump();
  const auto second = test::run_command(test::binary() + " run " + dir + "/config.json --out " + dir + "/b.json");
  REQUIRE_MESSAGE(second.exit_status == 0, second.output);
  config::json b = config::json::parse(std::ifstream(dir + "/b.json"));
  for (config::json* r : {&a, &b}) {
    r->erase("wall_time_s");
    r->erase("particle_steps_per_s");
  }
  CHECK(config::canonical_dump(a) == config::canonical_dump(b));
}

TEST_CASE("the contact law's choices: JKR and rolling sds read, checked, and left out of a resolved config at their defaults") {
  // At their defaults (DMT, no rolling resistance) the keys stay out: every earlier config
  // resolves to the same text, so task ids and the golden run's result do not move.
  const config::json plain = config::resolve_run_json(config::json::object());
  CHECK_FALSE(plain["material"].contains("cohesion_model"));
  CHECK_FALSE(plain["material"].contains("rolling_resistance"));
  CHECK_FALSE(plain["material"].contains("rolling_friction"));
  CHECK(config::resolve_run_json(config::json::object(), {"material.cohesion_model=dmt", "material.rolling_resistance=none"}) ==
        plain);
  CHECK(config::to_run_config(plain).material.cohesion_model == engine::CohesionModel::dmt);
  // JKR and rolling sds stay in, and reach the engine's law.
  const config::json jkr = config::resolve_run_json(
      config::json::object(), {"material.cohesion_N_per_m=0.002", "material.cohesion_model=jkr",
                               "material.rolling_resistance=sds",
                               "material.rolling_stiffness_N_per_m=20", "material.rolling_damping_N_s_per_m=1e-5",
                               "material.rolling_friction=0.3"});
  CHECK(jkr["material"]["cohesion_model"] == "jkr");
  const engine::ContactLaw law = engine::derive_material(config::to_run_config(jkr)).law;
  CHECK(law.cohesion == engine::CohesionModel::jkr);
  CHECK(law.rolling == engine::RollingModel::sds);
  CHECK(law.rolling_stiffness_N_per_m == 20);
  CHECK(law.rolling_damping_N_s_per_m == 1e-5);
  CHECK(law.rolling_friction == 0.3);
  CHECK(config::resolve_run_json(jkr) == jkr);  // a resolved config resolves to itself
  // Bad values name the key, on one line.
  CHECK(resolve_error(config::json::object(), {"material.cohesion_model=hertz"}) ==
        "material.cohesion_model: expected one of dmt|jkr, got \"hertz\"");
  CHECK(resolve_error(config::json::object(), {"material.rolling_resistance=sds", "material.rolling_stiffness_N_per_m=20",
                                               "material.rolling_friction=0.3"}) ==
        "material.rolling_damping_N_s_per_m: required when material.rolling_resistance is \"sds\"");
  CHECK(resolve_error(config::json::object(), {"material.rolling_resistance=sds", "material.rolling_stiffness_N_per_m=0",
                                               "material.rolling_damping_N_s_per_m=0", "material.rolling_friction=0.3"})
            .rfind("material.rolling_stiffness_N_per_m: must be > 0", 0) == 0);
}
