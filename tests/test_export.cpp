// `clogmap export-lammps`: the data file is the filled hopper of fill_only for
// the same config and seed, the script names the right dt and pair style, bad input exits 2
// with nothing written. Runs without LAMMPS; with `lmp` on the PATH the script is also run.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "config/lammps_export.hpp"
#include "config/run_config_json.hpp"
#include "engine/discharge.hpp"
#include "engine/fill.hpp"
#include "engine/filled_hopper.hpp"
#include "engine/hash.hpp"
#include "engine/material.hpp"
#include "engine/run.hpp"
#include "test_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using clogmap::test::run_command;

const std::vector<std::string> kSmall = {"particles.count=60", "hopper.throat_length_m=0.002"};

std::string export_cmd(const std::string& out, const std::vector<std::string>& sets, const std::string& extra = "") {
  std::string cmd = clogmap::test::binary() + " export-lammps --seed 7 --out '" + out + "'";
  for (const auto& s : sets) cmd += " --set " + s;
  return cmd + " " + extra;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Atom {
  double diameter, density, x, y, z;
};

// Atoms of a LAMMPS data file (atom_style sphere: id type diameter density x y z), by id.
std::map<long, Atom> read_atoms(const std::string& text, long& declared) {
  std::istringstream in(text);
  std::map<long, Atom> atoms;
  declared = -1;
  bool in_atoms = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find(" atoms") != std::string::npos && declared < 0) declared = std::stol(line);
    if (line.rfind("Atoms", 0) == 0) {
      in_atoms = true;
      continue;
    }
    if (line.rfind("Velocities", 0) == 0) break;
    if (!in_atoms || line.empty()) continue;
    std::istringstream fields(line);
    long id, type;
    Atom a{};
    REQUIRE(static_cast<bool>(fields >> id >> type >> a.diameter >> a.density >> a.x >> a.y >> a.z));
    atoms[id] = a;
  }
  return atoms;
}

clogmap::engine::RunConfig small_config(std::vector<std::string> sets) {
  sets.push_back("seed=7");
  return clogmap::config::to_run_config(clogmap::config::resolve_run_json(clogmap::config::json::object(), sets));
}

std::string lmp_path() {
  const auto r = run_command("command -v lmp");
  if (r.exit_status != 0 || r.output.empty()) return "";
  return r.output.substr(0, r.output.find('\n'));
}

}  // namespace

TEST_CASE("export-lammps: the data file is fill_only's state, the script has the run's dt and law") {
  const std::string dir = clogmap::test::scratch_dir("export") + "/out";
  const auto r = run_command(export_cmd(dir + "/", kSmall));  // a trailing slash, as a shell completes it
  INFO(r.output);
  REQUIRE(r.exit_status == 0);
  CHECK(r.output.find(dir + "/in.clogmap (run: cd " + dir + "/ && lmp -in in.clogmap)") != std::string::npos);
  CHECK(r.output.find("//") == std::string::npos);

  const clogmap::engine::RunConfig config = small_config(kSmall);
  const clogmap::engine::FilledHopper filled = clogmap::engine::fill_only(config);
  const clogmap::engine::Particles& p = filled.simulation->particles();

  long declared = 0;
  const auto atoms = read_atoms(read_text(dir + "/data.clogmap"), declared);
  CHECK(declared == 60);
  REQUIRE(atoms.size() == p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto it = atoms.find(static_cast<long>(p.id[i]) + 1);
    REQUIRE(it != atoms.end());
    // Numbers are written with enough digits to read back the same double.
    CHECK(it->second.diameter == 2.0 * p.radius[i]);
    CHECK(it->second.x == p.x[i]);
    CHECK(it->second.y == p.y[i]);
    CHECK(it->second.z == 0.0);
    CHECK(it->second.density == config.particles.density_kg_m3);
  }

  const std::string script = read_text(dir + "/in.clogmap");
  const double dt = clogmap::engine::hopper_simulation_setup(config, filled.hopper).dt_s;
  CHECK(clogmap::config::export_lammps(config, filled.hopper, p).dt_s == dt);
  std::istringstream lines(script);
  double written_dt = 0;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("timestep ", 0) == 0) written_dt = std::strtod(line.c_str() + 9, nullptr);
  CHECK(written_dt == dt);  // written with enough digits to be the same double
  // Default config: restitution damping, so the exact law is pair granular with tsuji damping.
  CHECK(script.find("pair_style granular\n") != std::string::npos);
  CHECK(script.find("damping tsuji") != std::string::npos);
  for (const char* needed : {"dimension 2", "atom_style sphere", "read_data data.clogmap", "fix walls all wall/gran/region",
                             "fix gravity all gravity 9.8 vector 0 -1 0", "fix integrate all nve/sphere",
                             "fix twod all enforce2d", "thermo_style", "run ${nsteps}", "# Approximate:"})
    CHECK_MESSAGE(script.find(needed) != std::string::npos, needed);

  // With LAMMPS at hand, the script must run: a few steps, all disks still there.
  const std::string lmp = lmp_path();
  if (lmp.empty()) {
    MESSAGE("lmp not on PATH: LAMMPS run of the exported script skipped");
    return;
  }
  const auto run = run_command("cd '" + dir + "' && OMP_NUM_THREADS=1 '" + lmp +
                               "' -in in.clogmap -var nsteps 200 -log log.lammps -screen none");
  INFO(read_text(dir + "/log.lammps"));
  REQUIRE(run.exit_status == 0);
  const std::string log = read_text(dir + "/log.lammps");
  CHECK(log.find("Loop time of") != std::string::npos);
  CHECK(log.find("for 200 steps with 60 atoms") != std::string::npos);
}

TEST_CASE("export-lammps: lammps_hertz_history without cohesion exports pair gran/hertz/history") {
  const std::string dir = clogmap::test::scratch_dir("export_hh") + "/out";
  std::vector<std::string> sets = kSmall;
  sets.push_back("damping.mode=lammps_hertz_history");
  const auto r = run_command(export_cmd(dir, sets, "--steps 1000"));
  INFO(r.output);
  REQUIRE(r.exit_status == 0);
  const std::string script = read_text(dir + "/in.clogmap");
  const clogmap::engine::RunConfig config = small_config(sets);
  const double gamma = clogmap::engine::derive_material(config).gamma_n_per_m_s;
  CHECK(script.find("pair_style gran/hertz/history 43555555.55555556 54444444.44444445 ") != std::string::npos);
  CHECK(script.find("fix walls all wall/gran/region hertz/history") != std::string::npos);
  CHECK(script.find("variable nsteps index 1000") != std::string::npos);
  CHECK(gamma > 0);
}

TEST_CASE("export-lammps: --walls per-segment gives one wall fix per segment the pile can touch") {
  const clogmap::engine::RunConfig config = small_config(kSmall);
  const clogmap::engine::Hopper hopper = clogmap::engine::make_hopper(config.hopper);
  const auto fixes = [&](const clogmap::engine::Particles& p, clogmap::config::LammpsWalls walls) {
    clogmap::config::LammpsExportOptions options;
    options.walls = walls;
    const std::string script = clogmap::config::export_lammps(config, hopper, p, options).input_script;
    std::vector<std::string> names;
    std::istringstream lines(script);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("fix ", 0) == 0 && line.find("wall/gran/region") != std::string::npos)
        names.push_back(line.substr(4, line.find(' ', 4) - 4));
    return names;
  };
  clogmap::engine::Simulation sim(clogmap::engine::hopper_simulation_setup(config, hopper));
  sim.add_particle(0, hopper.y_orifice_m - 1e-3, 1e-4);  // in the throat: the reservoir walls are out of reach
  CHECK(fixes(sim.particles(), clogmap::config::LammpsWalls::intersect) == std::vector<std::string>{"walls"});
  CHECK(fixes(sim.particles(), clogmap::config::LammpsWalls::per_segment) ==
        std::vector<std::string>{"wall_right_cone", "wall_right_throat", "wall_left_cone", "wall_left_throat"});
  sim.add_particle(0, hopper.y_cone_top_m + 1e-3, 1e-4);  // and one above the cone top: all six
  CHECK(fixes(sim.particles(), clogmap::config::LammpsWalls::per_segment).size() == 6);
  CHECK_THROWS_WITH_AS(clogmap::config::parse_lammps_walls("union"),
                       doctest::Contains("--walls: must be intersect or per-segment"), clogmap::config::InputError);
}

TEST_CASE("export-lammps: bad input exits 2 with one line naming the field, nothing written") {
  const std::string root = clogmap::test::scratch_dir("export_bad");
  struct Bad {
    std::vector<std::string> sets;
    std::string extra, field;
  };
  std::vector<std::string> cohesive = kSmall;
  cohesive.push_back("material.cohesion_N_per_m=0.01");
  cohesive.push_back("damping.mode=lammps_hertz_history");
  const std::vector<Bad> cases = {
      {kSmall, "--pair-style lj/cut", "--pair-style"},
      {cohesive, "--pair-style gran/hertz/history", "material.cohesion_N_per_m"},
      {kSmall, "--pair-style gran/hertz/history", "damping.mode"},
      {{"particles.count=-5"}, "", "particles.count"},
      {{"no.such_key=1"}, "", "no.such_key"},
      {kSmall, "--steps -3", "--steps"},
      {kSmall, "--stop never", "--stop"},
      {kSmall, "--stop clog-rules --steps 100", "--steps"},
      {kSmall, "--fill pour", "--fill"},
      {kSmall, "--fill lammps", "--fill"},
      {[] { auto s = kSmall; s.push_back("unclog_taps=2"); return s; }(), "--stop clog-rules", "unclog_taps"},
  };
  int k = 0;
  for (const Bad& bad : cases) {
    const std::string dir = root + "/out" + std::to_string(k++);
    const auto r = run_command(export_cmd(dir, bad.sets, bad.extra));
    INFO(r.output);
    CHECK(r.exit_status == 2);
    CHECK(r.output.find(bad.field) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK(!fs::exists(dir));
  }
  // --out naming a file is refused before anything is written.
  std::ofstream(root + "/a_file") << "x";
  const auto r = run_command(export_cmd(root + "/a_file", kSmall));
  CHECK(r.exit_status == 2);
  CHECK(r.output.find("--out") != std::string::npos);
  CHECK(read_text(root + "/a_file") == "x");
}

TEST_CASE("export-lammps: the tsuji coefficient reproduces clogmap's exact alpha(e) in LAMMPS's polynomial") {
  for (const double e : {0.3, 0.5, 0.7, 0.9}) {
    clogmap::engine::RunConfig config;
    config.material.restitution = e;
    const double alpha = clogmap::engine::derive_material(config).tsuji_alpha;
    const double c = clogmap::config::lammps_tsuji_coefficient_for_alpha(alpha);
    CHECK(clogmap::config::lammps_tsuji_alpha(c) == doctest::Approx(alpha).epsilon(1e-12));
  }
  // LAMMPS's polynomial at e = 0.5 is not clogmap's alpha(0.5) (docs/model.md §2: it realises e = 0.62).
  CHECK(clogmap::config::lammps_tsuji_alpha(0.5) == doctest::Approx(0.3407).epsilon(1e-3));
}

TEST_CASE("export-lammps: --stop clog-rules writes the discharge stop rules; LAMMPS runs them to an outcome") {
  const std::string dir = clogmap::test::scratch_dir("export_clog") + "/out";
  const auto r = run_command(export_cmd(dir, kSmall, "--stop clog-rules --walls per-segment"));
  INFO(r.output);
  REQUIRE(r.exit_status == 0);
  const std::string script = read_text(dir + "/in.clogmap");
  const clogmap::engine::RunConfig config = small_config(kSmall);
  const clogmap::engine::FilledHopper filled = clogmap::engine::fill_only(config);
  const clogmap::engine::DrainEstimate drain = clogmap::engine::estimate_drain(
      filled.simulation->particles(), filled.hopper, config.hopper.orifice_m,
      config.gravity_G * clogmap::engine::kStandardGravity, config.max_time_s);
  std::map<std::string, double> constants;
  std::istringstream lines(script);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string command, name, style, value;
    if (words >> command >> name >> style >> value && command == "variable" && style == "equal")
      constants[name] = std::strtod(value.c_str(), nullptr);
  }
  CHECK(constants["n_total"] == 60);
  CHECK(constants["drained_count"] == 57);  // ceil(0.95 N)
  CHECK(constants["t_drain"] == drain.t_drain_s);
  CHECK(constants["t_max"] == drain.max_time_s);
  for (const char* needed : {"label check", "jump SELF check", "jump SELF done", "file outcome.txt", "write_dump all custom final.dump"})
    CHECK_MESSAGE(script.find(needed) != std::string::npos, needed);
  CHECK(script.find("run ${nsteps}") == std::string::npos);

  const std::string lmp = lmp_path();
  if (lmp.empty()) {
    MESSAGE("lmp not on PATH: LAMMPS run of the stop rules skipped");
    return;
  }
  const auto run = run_command("cd '" + dir + "' && OMP_NUM_THREADS=1 '" + lmp +
                               "' -in in.clogmap -log log.lammps -screen none");
  REQUIRE(run.exit_status == 0);
  const std::string outcome = read_text(dir + "/outcome.txt");
  INFO(outcome);
  CHECK((outcome.rfind("stop drained\n", 0) == 0 || outcome.rfind("stop at_rest\n", 0) == 0 ||
         outcome.rfind("stop timeout\n", 0) == 0));
  CHECK(fs::exists(dir + "/final.dump"));
  CHECK(fs::exists(dir + "/exits.clogmap"));
}

TEST_CASE("export-lammps: --fill lammps writes the empty hopper and clogmap's fill batches, at rest where they went in") {
  const std::string dir = clogmap::test::scratch_dir("export_pour") + "/out";
  const auto r = run_command(export_cmd(dir, kSmall, "--stop clog-rules --fill lammps"));
  INFO(r.output);
  REQUIRE(r.exit_status == 0);
  long declared = 0;
  CHECK(read_atoms(read_text(dir + "/data.clogmap"), declared).empty());
  CHECK(declared == 0);
  clogmap::engine::FillRecord record;
  const clogmap::engine::RunConfig config = small_config(kSmall);
  clogmap::engine::fill_only(config, &record);
  REQUIRE(record.batches.size() == 10);  // fill.batch_fraction 0.1
  CHECK(record.settle_speed_m_s > 0);
  std::size_t disks = 0;
  for (std::size_t b = 0; b < record.batches.size(); ++b) {
    const clogmap::engine::FillBatch& batch = record.batches[b];
    char name[40];
    std::snprintf(name, sizeof name, "/batch_%02zu.data", b + 1);
    const auto atoms = read_atoms(read_text(dir + name), declared);
    REQUIRE(atoms.size() == batch.x.size());
    for (std::size_t k = 0; k < batch.x.size(); ++k) {
      const Atom& a = atoms.at(static_cast<long>(batch.id[k]) + 1);
      CHECK(a.x == batch.x[k]);
      CHECK(a.y == batch.y[k]);
      CHECK(a.diameter == 2.0 * batch.radius[k]);
      CHECK(a.y - batch.radius[k] >= batch.band_bottom_m);  // placed in its band
    }
    disks += atoms.size();
  }
  CHECK(disks == 60);
  const std::string script = read_text(dir + "/in.clogmap");
  for (const char* needed : {"fix plug all wall/gran/region", "read_data batch_01.data add merge", "label settle",
                             "unfix plug", "label check"})
    CHECK_MESSAGE(script.find(needed) != std::string::npos, needed);
}

namespace {

// The exported files of `config` under `options`, in one text: what export_lammps writes, so a
// change to any byte of it changes the text's hash.
std::string exported_text(const clogmap::engine::RunConfig& config, clogmap::config::LammpsExportOptions options,
                          bool pour) {
  clogmap::engine::FillRecord record;
  const clogmap::engine::FilledHopper filled = clogmap::engine::fill_only(config, pour ? &record : nullptr);
  if (pour) options.fill_record = &record;
  options.provenance = "pinned";
  const clogmap::config::LammpsExport ex =
      clogmap::config::export_lammps(config, filled.hopper, filled.simulation->particles(), options);
  std::string text = ex.data_file + "\n--script--\n" + ex.input_script + "\n--pair--\n" + ex.pair_style + "\n";
  for (const std::string& b : ex.batch_files) text += "--batch--\n" + b;
  for (const std::string& a : ex.approximations) text += "--approx--\n" + a + "\n";
  return text + "--steps-- " + std::to_string(ex.steps) + "\n";
}

}  // namespace

// The exported text pinned byte for byte: the default config's whole script against a stored
// copy, and each branch of the script (pair styles, wall fixes, stop rules, LAMMPS's own pour,
// JKR, rolling resistance, the total-normal cap) by the FNV-1a hash of everything written.
TEST_CASE("export-lammps: the exported files are pinned byte for byte") {
  using clogmap::config::LammpsExportOptions;
  using clogmap::config::LammpsPairStyle;
  using clogmap::config::LammpsStop;
  using clogmap::config::LammpsWalls;
  {
    const clogmap::engine::RunConfig config = small_config(kSmall);
    const clogmap::engine::FilledHopper filled = clogmap::engine::fill_only(config);
    LammpsExportOptions options;
    options.provenance = "pinned";
    const std::string script =
        clogmap::config::export_lammps(config, filled.hopper, filled.simulation->particles(), options).input_script;
    const std::string pinned = std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/lammps_export_default.in";
    if (script != read_text(pinned)) {
      // The script as it now is, to diff against the stored copy.
      const std::string now = clogmap::test::scratch_dir("export_pinned") + "/in.clogmap";
      std::ofstream(now) << script;
      FAIL_CHECK("the exported script differs from " << pinned << ": it is now " << now);
    }
  }
  struct Case {
    const char* what;
    std::vector<std::string> sets;
    LammpsPairStyle style;
    LammpsWalls walls;
    LammpsStop stop;
    bool pour;
    const char* hash;
  };
  const std::vector<std::string> hertz = {"damping.mode=lammps_hertz_history", "material.friction_cap=total_normal"};
  const std::vector<std::string> sticky = {"material.cohesion_N_per_m=0.01", "material.cohesion_model=jkr",
                                           "material.rolling_resistance=sds", "material.rolling_stiffness_N_per_m=20",
                                           "material.rolling_damping_N_s_per_m=1e-5", "material.rolling_friction=0.3",
                                           "material.friction_cap=total_normal"};
  const std::vector<Case> cases = {
      {"default", {}, LammpsPairStyle::automatic, LammpsWalls::intersect, LammpsStop::steps, false, "8034772c7b4f208e"},
      {"hertz/history per segment", hertz, LammpsPairStyle::automatic, LammpsWalls::per_segment, LammpsStop::steps,
       false, "144afd0815427e3e"},
      {"hertz/material clog rules", {"material.friction_cap=total_normal"}, LammpsPairStyle::granular,
       LammpsWalls::intersect, LammpsStop::clog_rules, false, "da1ca0b376819ee6"},
      {"viscoelastic granular", {"damping.mode=lammps_hertz_history"}, LammpsPairStyle::granular,
       LammpsWalls::per_segment, LammpsStop::steps, false, "9e1ce583bd3e380e"},
      {"jkr rolling, LAMMPS pours", sticky, LammpsPairStyle::automatic, LammpsWalls::per_segment,
       LammpsStop::clog_rules, true, "3f2dd388199e111d"},
      {"pour, intersect", {}, LammpsPairStyle::automatic, LammpsWalls::intersect, LammpsStop::clog_rules, true,
       "3b88942eeba2a236"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> sets = kSmall;
    sets.insert(sets.end(), c.sets.begin(), c.sets.end());
    LammpsExportOptions options;
    options.pair_style = c.style;
    options.walls = c.walls;
    options.stop = c.stop;
    const std::string text = exported_text(small_config(sets), options, c.pour);
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(clogmap::engine::fnv1a64(text)));
    INFO(c.what);
    CHECK(std::string(hash) == c.hash);
  }
}
