// The boundary search through the binary on a test-sized spec, with the grid sweep's checks:
// outputs identical for 1 and 2 threads, after SIGINT + resume and after kill -9 at several
// points + resume, and for shards merged; results.h5 read back with h5py; `clogmap status`.
#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <fstream>
#include <sstream>
#include <doctest/doctest.h>
#include <signal.h>


#include "config/run_config_json.hpp"
#include "tests/sweep_test_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace t = clogmap::sweep_test;

const t::SpecSweep& sweep_under_test() {
  static const t::SpecSweep sweep(std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/boundary_tiny.json",
                                   {"results.h5", "boundary.csv"});
  return sweep;
}

constexpr std::size_t kRunsPerPoint = 6;  // the tiny spec's budget; it stops there (precision out of reach)

std::vector<std::string> sweep_args(const fs::path& out, int threads) { return sweep_under_test().args(out, threads); }
void check_same_as_reference(const fs::path& dir) { sweep_under_test().check_same_as_reference(dir); }
using t::valid_records;

}  // namespace

TEST_CASE("boundary e2e: 1 and 2 threads give bit-identical boundary.csv and results.h5") {
  t::TempDir tmp;
  const t::Result r = t::run(sweep_args(tmp / "out", 2), tmp.path());
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(r.out.find("results.h5, boundary.csv") != std::string::npos);
  check_same_as_reference(tmp / "out");
  const std::string csv = sweep_under_test().reference().at("boundary.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);
  CHECK(csv.rfind("gravity_G,critical,critical_lo,critical_hi,width,runs,rounds,clogged,drained,other,stop_reason,"
                  "p_below_range,p_above_range,wall_stuck\n",
                  0) == 0);
  CHECK_FALSE(fs::exists(tmp / "out" / "phase_diagram.csv"));  // no grid over the axis, no map
  // The sweep drew the search's own figures (and no grid figure: there is no grid).
  CHECK(r.out.find("3 figure(s)") != std::string::npos);
  CHECK(fs::file_size(tmp / "out" / "plots" / "boundary.png") > 20000);
  CHECK(fs::file_size(tmp / "out" / "plots" / "bond_collapse.png") > 20000);
  CHECK(fs::file_size(tmp / "out" / "plots" / "bond_kappa.png") > 20000);
  // The cost ledger sums the search's runs (a grid sweep's aggregate does this for a grid).
  CHECK(r.err.find("clogmap sweep: particle-steps ") != std::string::npos);
  CHECK(r.err.find("clogmap sweep: particle-steps 0:") == std::string::npos);
  // A second run over the finished folder runs nothing and changes nothing.
  const t::Result again = t::run(sweep_args(tmp / "out", 2), tmp.path());
  CHECK(again.status == 0);
  CHECK(again.err.find("(0 ran now, " + std::to_string(2 * kRunsPerPoint) + " already in the journal)") !=
        std::string::npos);
  check_same_as_reference(tmp / "out");
  const t::Result status = t::run({CLOGMAP_BINARY, "status", (tmp / "out").string()}, tmp.path());
  CHECK(status.status == 0);
  CHECK(status.out.find("total: 2/2 points done, 12 runs recorded, 0 pending") != std::string::npos);
  CHECK(status.out.find("summed over 12 recorded run(s)\n") != std::string::npos);
  CHECK(status.out.find("budget left: none, every point's search has stopped\n") != std::string::npos);
  // Derived numbers for reading: at most 4 significant digits (boundary.csv keeps full precision).
  const std::regex decimal("[0-9]*\\.[0-9]+");
  for (auto it = std::sregex_iterator(status.out.begin(), status.out.end(), decimal); it != std::sregex_iterator(); ++it) {
    std::string digits = it->str();
    digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
    digits.erase(0, digits.find_first_not_of('0'));
    CHECK_MESSAGE(digits.size() <= 4, it->str());
  }
  // --runs: a line per recorded run, in point then run order, with its axis value and ledger.
  const t::Result runs = t::run({CLOGMAP_BINARY, "status", (tmp / "out").string(), "--runs"}, tmp.path());
  REQUIRE(runs.status == 0);
  std::istringstream lines(runs.out);
  std::string line;
  std::getline(lines, line);
  CHECK(line == "gravity_G\tmaterial.cohesion_N_per_m\tround\trepetition\tstatus\tdischarged\twall_time_s\t"
                "fill_particle_steps\tdischarge_particle_steps\ttail_particle_steps");
  std::map<std::string, int> per_gravity;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string v; std::getline(fields, v, '\t');) f.push_back(v);
    REQUIRE(f.size() == 10);
    ++per_gravity[f[0]];
    const double value = std::stod(f[1]);
    CHECK((value >= 1e-4 && value <= 1.0));
    CHECK(std::stoi(f[2]) >= 1);
    CHECK((f[4] == "clogged" || f[4] == "drained" || f[4] == "wall_stuck" || f[4] == "timeout"));
    CHECK(std::stod(f[7]) > 0);  // every run fills
  }
  CHECK(per_gravity == std::map<std::string, int>{{"0.16", 6}, {"1", 6}});
}

TEST_CASE("boundary e2e: the progress line gives the round, the points' states, the budget and an ETA for all of it") {
  t::TempDir tmp;
  std::vector<std::string> args = sweep_args(tmp / "out", 2);
  args.pop_back();  // without --quiet
  const t::Result r = t::run(args, tmp.path());
  REQUIRE_MESSAGE(r.status == 0, r.err);
  // Runs done of the whole budget (2 points x 6), counted on across rounds, not restarting at
  // each; before a round's first run ends, the ETA from the cost model (~), never "?".
  CHECK(r.err.find("sweep: round 1, points: 2 searching, 0/12 runs of the budget, 0 failed") != std::string::npos);
  CHECK(r.err.find("sweep: round 2, points: 2 searching, 4/12 runs of the budget") != std::string::npos);
  CHECK(r.err.find("sweep: round 3, points: 2 searching, 12/12 runs of the budget, 0 failed") != std::string::npos);
  CHECK(r.err.find("ETA <= ~") != std::string::npos);
  CHECK(r.err.find("ETA ?") == std::string::npos);
}

TEST_CASE("boundary e2e: results.h5 holds every run's value and outcome and the fitted law, units everywhere") {
  t::TempDir tmp;
  t::write_text(tmp / "results.h5", sweep_under_test().reference().at("results.h5"));
  const std::string script = t::kOpenH5WithUnits +
      "spec = json.loads(f.attrs['spec'])\n"
      "assert spec['boundary']['axis'] == 'material.cohesion_N_per_m'\n"
      "b = f['boundary']\n"
      "assert b.attrs['axis'] == 'material.cohesion_N_per_m' and b.attrs['axis_units'] == 'N/m'\n"
      "assert b['critical'].shape == (2,) and b['critical'].attrs['units'] == 'N/m'\n"
      "assert list(b['gravity_G'][:]) == [1.0, 0.16]\n"
      "assert b['run_value'].shape == (12,) and b['run_point'].shape == (12,)\n"
      "st = set(b['run_status'].asstr()[:])\n"
      "assert st <= {'drained', 'clogged', 'wall_stuck', 'timeout', 'unstable', 'failed'}, st\n"
      "assert all(1e-4 <= v <= 1.0 for v in b['run_value'][:])\n"
      "assert list(b['runs'][:]) == [6, 6]\n"
      "assert set(b['stop_reason'].asstr()[:]) <= {'converged', 'outside_range', 'budget'}\n"
      "assert f['tasks/material.cohesion_N_per_m'].shape == (12,)\n"
      "assert (f['tasks/material.cohesion_N_per_m'][:] == b['run_value'][:]).all()\n"
      "assert 'slope' in b['law'] and b['law/slope'].shape == (1,)\n"
      "print('ok')\n";
  t::write_text(tmp / "check.py", script);
  if (!fs::exists("/usr/bin/python3")) {
    MESSAGE("no /usr/bin/python3: skipped the h5py read-back");
    return;
  }
  const t::Result py =
      t::run({"/usr/bin/python3", (tmp / "check.py").string(), (tmp / "results.h5").string()}, tmp.path());
  CHECK_MESSAGE(py.status == 0, py.err);
  CHECK(py.out == "ok\n");
}

TEST_CASE("boundary e2e: SIGINT stops the search with 130 and resuming equals uninterrupted") {
  sweep_under_test().reference();
  t::TempDir tmp;
  const fs::path out = tmp / "out";
  const pid_t child = t::spawn(sweep_args(out, 2), tmp / "o.txt", tmp / "e.txt");
  REQUIRE_FALSE(t::wait_for_records(out / "journal.log", 3, child).has_value());
  ::kill(child, SIGINT);
  CHECK(t::wait_exit(child) == 130);
  CHECK(t::read_file(tmp / "e.txt").find("resume with: " + std::string(CLOGMAP_BINARY) + " sweep " +
                                         (out / "spec.json").string()) != std::string::npos);
  CHECK(clogmap::sweep::read_journal(out / "journal.log").clean);
  CHECK_FALSE(fs::exists(out / "boundary.csv"));
  // The interrupted search's budget left: every run not yet recorded (the tiny spec stops only
  // at its budget), costed at each point's mean run time, as --runs lists them.
  const t::Result status = t::run({CLOGMAP_BINARY, "status", out.string()}, tmp.path());
  const t::Result runs = t::run({CLOGMAP_BINARY, "status", out.string(), "--runs"}, tmp.path());
  REQUIRE((status.status == 0 && runs.status == 0));
  std::map<std::string, std::pair<int, double>> per_gravity;  // runs, summed wall time
  std::istringstream lines(runs.out);
  std::string line;
  std::getline(lines, line);
  int recorded = 0;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string v; std::getline(fields, v, '\t');) f.push_back(v);
    REQUIRE(f.size() == 10);
    ++per_gravity[f[0]].first;
    per_gravity[f[0]].second += std::stod(f[6]);
    ++recorded;
  }
  double expected_s = 0;
  int searching = 0;
  for (const auto& [gravity, point] : per_gravity) {
    if (point.first == static_cast<int>(kRunsPerPoint)) continue;
    ++searching;
    expected_s += (static_cast<double>(kRunsPerPoint) - point.first) * point.second / point.first;
  }
  const std::size_t budget_at = status.out.find("budget left: at most ");
  REQUIRE(budget_at != std::string::npos);
  std::istringstream budget(status.out.substr(budget_at + std::string("budget left: at most ").size()));
  int runs_left = 0, points = 0;
  double seconds = -1;
  std::string word;
  budget >> runs_left >> word >> word >> points >> word >> word >> word >> seconds;
  CHECK(runs_left == static_cast<int>(2 * kRunsPerPoint) - recorded);
  if (per_gravity.size() == 2) CHECK(points == searching);  // a point with no run yet is searching but not costed
  CHECK(std::abs(seconds - expected_s) <= 0.5 + 0.01 * expected_s);  // printed to the second
  const t::Result resumed = t::run({CLOGMAP_BINARY, "sweep", "--resume", "--out", out.string(), "--quiet"}, tmp.path());
  REQUIRE_MESSAGE(resumed.status == 0, resumed.err);
  check_same_as_reference(out);
}

TEST_CASE("boundary e2e: kill -9 at several points (first round - later rounds - end) then resume equals uninterrupted") {
  sweep_under_test().reference();
  t::TempDir tmp;
  const fs::path out = tmp / "out";
  for (const std::size_t after : {std::size_t{0}, std::size_t{3}, std::size_t{7}, std::size_t{10}}) {
    CAPTURE(after);
    const pid_t child = t::spawn(sweep_args(out, 2), tmp / "o.txt", tmp / "e.txt");
    if (const auto early = t::wait_for_records(out / "journal.log", after, child))
      FAIL("search ended (status " << *early << ") before the kill point");
    ::kill(child, SIGKILL);
    CHECK(t::wait_exit(child) == 128 + SIGKILL);
    CHECK(valid_records(out) >= after);
  }
  std::ofstream(out / "journal.log", std::ios::app) << "1234abcd {\"id\":\"00";  // a torn record
  const t::Result resumed = t::run(sweep_args(out, 2), tmp.path());
  REQUIRE_MESSAGE(resumed.status == 0, resumed.err);
  CHECK(resumed.err.find("discarded 1 damaged journal line") != std::string::npos);
  check_same_as_reference(out);
  CHECK(valid_records(out) == 2 * kRunsPerPoint);
}

TEST_CASE("boundary e2e: shards by outer point, merged, equal the single-machine search") {
  sweep_under_test().reference();
  t::TempDir tmp;
  std::vector<std::string> merge = {CLOGMAP_BINARY, "merge", "--out", (tmp / "merged").string()};
  for (const char* shard : {"1/2", "2/2"}) {
    const fs::path dir = tmp / (std::string("shard") + shard[0]);
    std::vector<std::string> args = sweep_args(dir, 1);
    args.insert(args.end(), {"--shard", shard});
    const t::Result r = t::run(args, tmp.path());
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK(valid_records(dir) == kRunsPerPoint);  // one outer point's whole search
    CHECK_FALSE(fs::exists(dir / "boundary.csv"));
    merge.push_back(dir.string());
  }
  const t::Result merged = t::run(merge, tmp.path());
  REQUIRE_MESSAGE(merged.status == 0, merged.err);
  CHECK(merged.out.find("boundary.csv") != std::string::npos);
  check_same_as_reference(tmp / "merged");
  // One shard alone is an incomplete merge.
  const t::Result half = t::run({CLOGMAP_BINARY, "merge", "--out", (tmp / "half").string(), (tmp / "shard1").string()},
                                tmp.path());
  CHECK(half.status == 1);
  CHECK(half.err.find("incomplete") != std::string::npos);
}

namespace {

// The dataset paths a section of schemas/results.md lists in its tables' first column: every
// backticked name, a bare one ("`rounds`") in the group of the last full path before it;
// placeholders ("<axis path>") and attribute rows left out.
std::vector<std::string> documented_datasets(const std::string& section_start, const std::string& section_end) {
  std::ifstream in(std::string(CLOGMAP_SOURCE_DIR) + "/schemas/results.md");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::size_t begin = text.find(section_start), end = text.find(section_end, begin + 1);
  REQUIRE(begin != std::string::npos);
  std::istringstream lines(text.substr(begin, end - begin));
  std::vector<std::string> out;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `/", 0) != 0 || line.find("attributes") != std::string::npos) continue;
    const std::string cell = line.substr(2, line.find(" |", 2) - 2);
    std::string group;
    for (std::size_t at = cell.find('`'); at != std::string::npos; at = cell.find('`', at + 1)) {
      const std::size_t close = cell.find('`', at + 1);
      const std::string name = cell.substr(at + 1, close - at - 1);
      at = close;
      if (name.find('<') != std::string::npos || name.find("...") != std::string::npos) continue;
      if (name[0] == '/') group = name.substr(1, name.rfind('/'));
      out.push_back(name[0] == '/' ? name.substr(1) : group + name);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("boundary e2e: a search's results.h5 holds every dataset schemas/results.md lists for it") {
  // Its own table, and the grid sweep's /tasks rows it says it shares ("as for a grid sweep").
  std::vector<std::string> wanted = documented_datasets("### `results.h5` of a boundary search", "```python");
  for (const std::string& name : documented_datasets("## `results.h5`", "## `plots/`"))
    if (name.rfind("tasks/", 0) == 0) wanted.push_back(name);
  REQUIRE(wanted.size() > 30);
  if (!fs::exists("/usr/bin/python3")) {
    MESSAGE("no /usr/bin/python3: skipped the h5py read-back");
    return;
  }
  t::TempDir tmp;
  t::write_text(tmp / "results.h5", sweep_under_test().reference().at("results.h5"));
  t::write_text(tmp / "list.py", "import h5py, sys\nf = h5py.File(sys.argv[1], 'r')\n"
                                 "f.visititems(lambda n, o: print(n) if isinstance(o, h5py.Dataset) else None)\n");
  const t::Result py =
      t::run({"/usr/bin/python3", (tmp / "list.py").string(), (tmp / "results.h5").string()}, tmp.path());
  REQUIRE_MESSAGE(py.status == 0, py.err);
  for (const std::string& name : wanted) {
    CAPTURE(name);
    CHECK(py.out.find(name + "\n") != std::string::npos);
  }
}

namespace {

// The tiny spec with some of its boundary keys changed, written to `file`.
fs::path tiny_spec_with(const fs::path& file, const clogmap::sweep::json& boundary_changes) {
  clogmap::sweep::json spec = clogmap::config::read_json_file(sweep_under_test().spec());
  spec["boundary"].update(boundary_changes);
  t::write_text(file, spec.dump(2));
  return file;
}

// Without the figures: drawing them is most of a tiny search's time, and they are not compared.
std::vector<std::string> sweep_of(const fs::path& spec, const fs::path& out) {
  return {CLOGMAP_BINARY, "sweep", spec.string(), "--out", out.string(), "--threads", "2", "--quiet", "--no-plots"};
}

// `clogmap status DIR` without its line of summed wall times, the one thing two runs of the
// same search never share.
std::string status_without_run_time(const fs::path& dir, const fs::path& scratch) {
  const t::Result r = t::run({CLOGMAP_BINARY, "status", dir.string()}, scratch);
  REQUIRE(r.status == 0);
  std::string out;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("run time: ", 0) != 0) out += line + "\n";
  return out;
}

// The journal's records by id, less what a run measures of its machine (its wall time).
clogmap::sweep::json records_without_timing(const fs::path& dir) {
  clogmap::sweep::json out = clogmap::sweep::json::object();
  for (clogmap::sweep::json r : clogmap::sweep::read_journal(dir / "journal.log").records) {
    r["result"].erase("wall_time_s");
    r["result"].erase("particle_steps_per_s");
    out[r["id"].get<std::string>()] = r;
  }
  return out;
}

// Every file under dir, by relative path, with its bytes.
std::map<std::string, std::string> folder_contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) out[fs::relative(entry.path(), dir).string()] = t::read_file(entry.path());
  return out;
}

// An extended folder against the reference search swept with the extended spec from the start.
void check_same_as_reference_search(const fs::path& dir, const fs::path& scratch) {
  check_same_as_reference(dir);
  const fs::path reference = sweep_under_test().reference_folder();
  CHECK(t::read_file(dir / "spec.json") == t::read_file(reference / "spec.json"));
  CHECK(status_without_run_time(dir, scratch) == status_without_run_time(reference, scratch));
  // As a patch, so that a difference reads as the fields that differ, not two whole journals.
  const clogmap::sweep::json patch =
      clogmap::sweep::json::diff(records_without_timing(reference), records_without_timing(dir));
  CHECK_MESSAGE(patch.empty(), patch.dump());
  CHECK(clogmap::sweep::read_journal(dir / "journal.log").header ==
        clogmap::sweep::read_journal(reference / "journal.log").header);
}

}  // namespace

TEST_CASE("boundary e2e: a search stopped at its budget and extended to a larger one equals that budget from the start") {
  sweep_under_test().reference();
  t::TempDir tmp;
  const fs::path out = tmp / "out";
  const fs::path small = tiny_spec_with(tmp / "small.json", {{"max_runs_per_point", 4}});
  const t::Result first = t::run(sweep_of(small, out), tmp.path());
  REQUIRE_MESSAGE(first.status == 0, first.err);
  REQUIRE(valid_records(out) == 2 * 4);
  CHECK(t::read_file(out / "boundary.csv").find(",budget,") != std::string::npos);
  CHECK(t::read_file(out / "boundary.csv") != sweep_under_test().reference().at("boundary.csv"));
  // A journal written before extensions existed names the spec's own hash in its header: make
  // this one so, to extend such a folder.
  const std::string small_hash = clogmap::config::read_json_file((out / "spec.json").string())["spec_hash"];
  clogmap::sweep::JournalScan old = clogmap::sweep::read_journal(out / "journal.log");
  REQUIRE(old.header["spec_hash"] != small_hash);  // the identity, free of the budget
  old.header["spec_hash"] = small_hash;
  std::string text = clogmap::sweep::encode_record(old.header);
  for (const auto& r : old.records) text += clogmap::sweep::encode_record(r);
  t::write_text(out / "journal.log", text);

  const t::Result extended = t::run(sweep_of(sweep_under_test().spec(), out), tmp.path());
  REQUIRE_MESSAGE(extended.status == 0, extended.err);
  CHECK(extended.err.find("; extending: max_runs_per_point 4 -> 6\n") != std::string::npos);
  CHECK(extended.err.find("(4 ran now, 8 already in the journal)") != std::string::npos);
  check_same_as_reference_search(out, tmp.path());
  // The folder now holds the extended search: its own spec.json resumes it, running nothing.
  const t::Result again =
      t::run({CLOGMAP_BINARY, "sweep", (out / "spec.json").string(), "--quiet", "--no-plots"}, tmp.path());
  CHECK(again.status == 0);
  CHECK(again.err.find("(0 ran now, 12 already in the journal)") != std::string::npos);
  CHECK(again.err.find("extending") == std::string::npos);
}

TEST_CASE("boundary e2e: a lowered budget, a looser precision or any other change is refused in the folder, nothing written") {
  t::TempDir tmp;
  const fs::path out = tmp / "out";
  fs::copy(sweep_under_test().reference_folder(), out, fs::copy_options::recursive);
  const std::map<std::string, std::string> before = folder_contents(out);
  const auto refused = [&](const clogmap::sweep::json& changes, const std::string& expected) {
    CAPTURE(changes.dump());
    const fs::path spec = tiny_spec_with(tmp / "changed.json", changes);
    for (const std::vector<std::string>& args :
         {sweep_of(spec, out), std::vector<std::string>{CLOGMAP_BINARY, "sweep", spec.string(), "--out", out.string(),
                                                        "--resume", "--validate"},
          std::vector<std::string>{CLOGMAP_BINARY, "slurm", spec.string(), "--out", out.string(), "--shards", "2"}}) {
      CAPTURE(args[1]);
      const t::Result r = t::run(args, tmp.path());
      CHECK(r.status == 2);
      CHECK(r.err.find(expected) != std::string::npos);
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
      CHECK(folder_contents(out) == before);
    }
  };
  refused({{"max_runs_per_point", 4}},
          "boundary.max_runs_per_point: " + out.string() +
              " holds a search of up to 6 runs per point and this spec has 4: a search can be extended to a larger "
              "budget, never cut back");
  refused({{"relative_precision", 2.0}},
          "boundary.relative_precision: " + out.string() +
              " holds a search to relative_precision 1 and this spec has 2: a search can be extended to a tighter "
              "precision, never loosened");
  // A raised budget does not excuse a lowered precision in the same spec.
  refused({{"max_runs_per_point", 8}, {"relative_precision", 1.5}}, "boundary.relative_precision: ");
  for (const clogmap::sweep::json& other :
       {clogmap::sweep::json{{"batch", 3}}, clogmap::sweep::json{{"range", {0.001, 1.0}}},
        clogmap::sweep::json{{"probability", 0.4}}, clogmap::sweep::json{{"batch", 3}, {"max_runs_per_point", 12}}})
    refused(other, "--out: " + out.string() + " holds a different sweep (spec hash ");
}

TEST_CASE("boundary e2e: a search extended to a tighter precision equals that precision from the start") {
  sweep_under_test().reference();
  t::TempDir tmp;
  const fs::path out = tmp / "out";
  // So loose that the search at 1 G stops converged after two rounds (the tiny spec's 1 is
  // out of its reach within the budget).
  const fs::path loose = tiny_spec_with(tmp / "loose.json", {{"relative_precision", 5000}});
  const t::Result first = t::run(sweep_of(loose, out), tmp.path());
  REQUIRE_MESSAGE(first.status == 0, first.err);
  const std::string csv = t::read_file(out / "boundary.csv");
  const std::size_t row = csv.find("\n1,");
  REQUIRE(row != std::string::npos);
  const std::string earth = csv.substr(row + 1, csv.find('\n', row + 1) - row - 1);
  REQUIRE(earth.find(",4,2,") != std::string::npos);  // 4 runs in 2 rounds
  REQUIRE(earth.find(",converged,") != std::string::npos);
  REQUIRE(valid_records(out) == 4 + kRunsPerPoint);

  const t::Result extended = t::run(sweep_of(sweep_under_test().spec(), out), tmp.path());
  REQUIRE_MESSAGE(extended.status == 0, extended.err);
  CHECK(extended.err.find("; extending: relative_precision 5000 -> 1\n") != std::string::npos);
  CHECK(extended.err.find("(2 ran now, 10 already in the journal)") != std::string::npos);
  check_same_as_reference_search(out, tmp.path());
}

TEST_CASE("boundary e2e: shards extended one at a time and merged again equal the extended search") {
  sweep_under_test().reference();
  t::TempDir tmp;
  const fs::path small = tiny_spec_with(tmp / "small.json", {{"max_runs_per_point", 4}});
  const fs::path merged = tmp / "merged";
  const auto shard = [&](const fs::path& spec, const char* k) {
    std::vector<std::string> args = sweep_of(spec, tmp / (std::string("shard") + k[0]));
    args.insert(args.end(), {"--shard", k});
    const t::Result r = t::run(args, tmp.path());
    REQUIRE_MESSAGE(r.status == 0, r.err);
    return r;
  };
  const auto merge = [&] {
    return t::run({CLOGMAP_BINARY, "merge", "--out", merged.string(), (tmp / "shard1").string(),
                   (tmp / "shard2").string()},
                  tmp.path());
  };
  shard(small, "1/2");
  shard(small, "2/2");
  const t::Result small_merge = merge();
  REQUIRE_MESSAGE(small_merge.status == 0, small_merge.err);
  // One shard extended: the merge takes the larger budget (into the folder that held the
  // smaller one), and the other shard's point, stopped at the smaller, is not done under it.
  CHECK(shard(fs::path(sweep_under_test().spec()), "1/2").err.find("extending: max_runs_per_point 4 -> 6") !=
        std::string::npos);
  const t::Result half = merge();
  CHECK(half.status == 1);
  CHECK(half.err.find("clogmap merge: 10/12 tasks recorded") != std::string::npos);
  shard(fs::path(sweep_under_test().spec()), "2/2");
  const t::Result whole = merge();
  REQUIRE_MESSAGE(whole.status == 0, whole.err);
  check_same_as_reference_search(merged, tmp.path());
}

TEST_CASE("boundary e2e: a joint search gives the same bits on 1 and 2 threads and writes every dataset schemas/results.md lists for it") {
  t::TempDir tmp;
  clogmap::sweep::json spec = clogmap::config::read_json_file(sweep_under_test().spec());
  spec["grid"]["gravity_G"] = {1.0, 0.38, 0.16};  // the joint model's quadratic centre needs three points
  spec["boundary"]["strategy"] = "joint";
  t::write_text(tmp / "joint.json", spec.dump(2));
  for (const char* threads : {"1", "2"}) {
    const t::Result r = t::run({CLOGMAP_BINARY, "sweep", (tmp / "joint.json").string(), "--out",
                                (tmp / (std::string("out") + threads)).string(), "--threads", threads, "--quiet",
                                "--no-plots"},
                               tmp.path());
    REQUIRE_MESSAGE(r.status == 0, r.err);
  }
  for (const char* file : {"results.h5", "boundary.csv"}) {
    CAPTURE(file);
    CHECK(t::read_file(tmp / "out1" / file) == t::read_file(tmp / "out2" / file));
  }
  const std::vector<std::string> wanted = documented_datasets("### `results.h5` of a joint search", "\n## ");
  REQUIRE(wanted.size() >= 15);
  if (!fs::exists("/usr/bin/python3")) {
    MESSAGE("no /usr/bin/python3: skipped the h5py read-back");
    return;
  }
  t::write_text(tmp / "list.py", "import h5py, sys\nf = h5py.File(sys.argv[1], 'r')\n"
                                 "f.visititems(lambda n, o: print(n) if isinstance(o, h5py.Dataset) else None)\n");
  const t::Result py =
      t::run({"/usr/bin/python3", (tmp / "list.py").string(), (tmp / "out1" / "results.h5").string()}, tmp.path());
  REQUIRE_MESSAGE(py.status == 0, py.err);
  for (const std::string& name : wanted) {
    CAPTURE(name);
    CHECK(py.out.find(name + "\n") != std::string::npos);
  }
}
