// The adaptive boundary search against a dense grid on the same base config: for each of two
// gravities, a grid of 10 cohesions x 16 repetitions (160 runs), its critical cohesion and 95 %
// interval from the same model the search uses (all 160 outcomes at once), then the adaptive
// search asked for an interval no wider than the grid's. Prints both side by side: estimates,
// intervals, whether they agree, runs and particle-steps, and the ratios.
//
//   build/bench_boundary_efficiency [--threads 2] [--dir build/bench_boundary]
//   build/bench_boundary_efficiency --oracle [seeds]
//
// Both sweeps journal into --dir, so an interrupted benchmark resumes where it stopped.
// --oracle compares the two designs on a synthetic logistic instead of the hopper (no DEM,
// a minute): the same analysis, the truth known, for three transition widths.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <random>

#include "sweep/boundary.hpp"
#include "sweep/driver.hpp"
#include "sweep/journal.hpp"

namespace {

using namespace clogmap::sweep;

// A small real hopper: 100 disks of the fast preset's material, coarse sizes (0.2-0.3 mm) and a 2 mm
// throat (5-7 s per run at 1 G on one core).
const char* const kBase =
    R"({"preset": "fast", "particles": {"count": 100, "diameter": {"min_m": 0.0002, "max_m": 0.0003}},
        "hopper": {"throat_length_m": 0.002}})";
constexpr double kRangeLo = 1e-4, kRangeHi = 0.03;
constexpr int kGridValues = 10, kRepetitions = 16, kBatch = 4;
const double kGravities[] = {1.0, 0.38};

struct Totals {
  std::size_t runs = 0, clogged = 0, drained = 0, other = 0;
  double particle_steps = 0;
};

void add(Totals& t, const json& record) {
  ++t.runs;
  const std::string status = record.value("status", std::string());
  if (status == "clogged")
    ++t.clogged;
  else if (status == "drained")
    ++t.drained;
  else
    ++t.other;
  if (record["result"].is_object()) t.particle_steps += record["result"].value("particle_steps", 0.0);
}

void run(const SweepSpec& spec, const std::filesystem::path& dir, int threads) {
  SweepOptions options;
  options.dir = dir;
  options.threads = threads;
  options.show_progress = true;
  TaskSet tasks = expand_tasks(spec);
  if (spec.boundary) check_boundary_range(spec, tasks);
  const SweepOutcome outcome = run_sweep(spec, tasks, options);
  if (!outcome.complete) {
    std::fprintf(stderr, "bench_boundary_efficiency: %s incomplete\n", dir.c_str());
    std::exit(1);
  }
}

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The grid and the search against a known logistic: per width, the grid's interval factor and
// coverage, then the search asked for that factor: its runs, factor and coverage.
int oracle(int seeds) {
  std::printf("synthetic oracle: critical log-uniform in [3e-4, 1e-2] N/m, range [%g, %g], grid %d x %d, %d seeds\n",
              kRangeLo, kRangeHi, kGridValues, kRepetitions, seeds);
  std::printf("%-12s | %-24s | %-34s | %s\n", "width ln(phi)", "grid: factor, coverage",
              "adaptive: runs, factor, coverage", "runs grid/adaptive");
  for (const double width : {0.1, 0.3, 0.6}) {
    double grid_factor = 0, search_factor = 0, search_runs = 0;
    int grid_covered = 0, search_covered = 0, search_converged = 0;
    for (int seed = 0; seed < seeds; ++seed) {
      std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
      const double truth = std::exp(std::log(3e-4) + uniform(rng) * (std::log(1e-2) - std::log(3e-4)));
      SearchSettings s;
      s.range_lo = kRangeLo;
      s.range_hi = kRangeHi;
      s.max_runs = kGridValues * kRepetitions;
      std::vector<Observation> seen;
      for (int v = 0; v < kGridValues; ++v) {
        const double x = std::exp(std::log(kRangeLo) + v * (std::log(kRangeHi) - std::log(kRangeLo)) / (kGridValues - 1));
        for (int r = 0; r < kRepetitions; ++r)
          seen.push_back({x, uniform(rng) < model_clog_probability(s, x, truth, width, 1)});
      }
      const Assessment g = assess(s, seen, 0);
      const double factor = g.critical_lo && g.critical_hi ? *g.critical_hi / *g.critical_lo : kRangeHi / kRangeLo;
      grid_factor += std::log(factor);
      grid_covered += g.critical_lo && g.critical_hi && *g.critical_lo <= truth && truth <= *g.critical_hi ? 1 : 0;
      s.relative_precision = factor - 1.0;
      s.batch = kBatch;
      std::vector<Observation> searched;
      std::size_t runs = 0;
      Assessment a;
      while ((a = assess(s, searched, runs)).stop == StopReason::searching)
        for (double x : a.next_values) {
          searched.push_back({x, uniform(rng) < model_clog_probability(s, x, truth, width, 1)});
          ++runs;
        }
      search_runs += static_cast<double>(runs);
      search_converged += a.stop == StopReason::converged ? 1 : 0;
      search_factor += a.critical_lo && a.critical_hi ? std::log(*a.critical_hi / *a.critical_lo) : std::log(kRangeHi / kRangeLo);
      search_covered += a.critical_lo && a.critical_hi && *a.critical_lo <= truth && truth <= *a.critical_hi ? 1 : 0;
    }
    const double n = seeds;
    char grid_cell[64], search_cell[64];
    std::snprintf(grid_cell, sizeof grid_cell, "%.2f, %d/%d", std::exp(grid_factor / n), grid_covered, seeds);
    std::snprintf(search_cell, sizeof search_cell, "%.1f, %.2f, %d/%d (%d converged)", search_runs / n,
                  std::exp(search_factor / n), search_covered, seeds, search_converged);
    std::printf("%-12g | %-24s | %-34s | %.1fx\n", width, grid_cell, search_cell,
                kGridValues * kRepetitions / (search_runs / n));
  }
  std::printf("(factors: geometric means of critical_hi / critical_lo; the search stops at the grid's factor)\n");
  return 0;
}

std::string text(const std::optional<double>& v) {
  char buffer[32];
  if (!v) return "-";
  std::snprintf(buffer, sizeof buffer, "%.3g", *v);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--oracle") == 0) return oracle(argc >= 3 ? std::atoi(argv[2]) : 100);
  int threads = 2;
  std::filesystem::path dir = "build/bench_boundary";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--threads") == 0) threads = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
  }
  const json base = json::parse(kBase);

  json grid_spec = {{"name", "grid"},
                    {"base", base},
                    {"grid",
                     {{"gravity_G", json::array({kGravities[0], kGravities[1]})},
                      {"material.cohesion_N_per_m", {{"log", {kRangeLo, kRangeHi, kGridValues}}}}}},
                    {"repetitions", kRepetitions},
                    {"seed", 11}};
  const SweepSpec grid = parse_spec(grid_spec);
  run(grid, dir / "grid", threads);
  const TaskSet grid_tasks = expand_tasks(grid);
  const std::vector<json> grid_records = records_by_task(grid_tasks, read_journal(dir / "grid" / kJournalFile).records);

  std::printf("boundary efficiency: %s\n", base.dump().c_str());
  std::printf("cohesion range [%g, %g] N/m; grid %d values x %d repetitions; adaptive rounds of %d\n\n", kRangeLo,
              kRangeHi, kGridValues, kRepetitions, kBatch);
  std::printf("%-6s | %-34s | %-34s | %-7s | %-15s | %-15s\n", "g [G]", "grid: phi_c [95% interval] N/m",
              "adaptive: phi_c [95% interval] N/m", "agree", "runs grid/adapt", "steps grid/adapt");
  bool all_agree = true;
  double worst_runs_ratio = 1e300, worst_steps_ratio = 1e300;
  for (std::size_t gi = 0; gi < 2; ++gi) {
    const double g = kGravities[gi];
    // The grid's estimate: every drained / clogged outcome at this gravity, one assessment.
    SearchSettings settings;
    settings.range_lo = kRangeLo;
    settings.range_hi = kRangeHi;
    settings.max_runs = kGridValues * kRepetitions;
    std::vector<Observation> seen;
    Totals grid_totals;
    for (const Task& t : grid_tasks.tasks) {
      const GridPoint& p = grid_tasks.points[t.point];
      if (grid.grid[0].values[p.axis_index[0]].get<double>() != g) continue;
      const json& r = grid_records[t.index];
      add(grid_totals, r);
      const std::string status = r.value("status", std::string());
      if (status == "clogged" || status == "drained")
        seen.push_back({grid.grid[1].values[p.axis_index[1]].get<double>(), status == "clogged"});
    }
    const Assessment from_grid = assess(settings, seen, 0);
    if (!from_grid.critical_lo || !from_grid.critical_hi) {
      std::printf("g = %g: the grid's interval reaches beyond the range; widen kRangeLo / kRangeHi\n", g);
      return 1;
    }
    const double grid_factor = *from_grid.critical_hi / *from_grid.critical_lo;

    // The search, asked for an interval no wider than the grid's, with the grid's run count as budget.
    json boundary_spec = {{"name", "adaptive-" + std::to_string(gi)},
                          {"base", base},
                          {"grid", {{"gravity_G", json::array({g})}}},
                          {"boundary",
                           {{"axis", "material.cohesion_N_per_m"},
                            {"range", {kRangeLo, kRangeHi}},
                            {"relative_precision", grid_factor - 1.0},
                            {"batch", kBatch},
                            {"max_runs_per_point", kGridValues * kRepetitions}}},
                          {"seed", 12}};
    const SweepSpec search = parse_spec(boundary_spec);
    const std::filesystem::path search_dir = dir / ("adaptive-" + std::to_string(gi));
    run(search, search_dir, threads);
    const TaskSet outer = expand_tasks(search);
    const BoundaryPlan plan = plan_boundary(search, outer, read_journal(search_dir / kJournalFile).records);
    const PointSearch& ps = plan.points[0];
    Totals adaptive_totals;
    for (const BoundaryRun& r : ps.runs) add(adaptive_totals, r.record);
    const Assessment& a = ps.assessment;
    const bool agree = a.critical_lo && a.critical_hi && *a.critical_lo <= *from_grid.critical_hi &&
                       *from_grid.critical_lo <= *a.critical_hi;
    all_agree = all_agree && agree;
    const double runs_ratio = static_cast<double>(grid_totals.runs) / static_cast<double>(adaptive_totals.runs);
    const double steps_ratio = grid_totals.particle_steps / adaptive_totals.particle_steps;
    worst_runs_ratio = std::min(worst_runs_ratio, runs_ratio);
    worst_steps_ratio = std::min(worst_steps_ratio, steps_ratio);
    const std::string grid_cell =
        text(from_grid.critical) + " [" + text(from_grid.critical_lo) + ", " + text(from_grid.critical_hi) + "]";
    const std::string adaptive_cell = text(a.critical) + " [" + text(a.critical_lo) + ", " + text(a.critical_hi) + "]";
    char runs_cell[40], steps_cell[40];
    std::snprintf(runs_cell, sizeof runs_cell, "%zu/%zu = %.1fx", grid_totals.runs, adaptive_totals.runs, runs_ratio);
    std::snprintf(steps_cell, sizeof steps_cell, "%.2g/%.2g = %.1fx", grid_totals.particle_steps,
                  adaptive_totals.particle_steps, steps_ratio);
    std::printf("%-6g | %-34s | %-34s | %-7s | %-15s | %-15s\n", g, grid_cell.c_str(), adaptive_cell.c_str(),
                agree ? "yes" : "NO", runs_cell, steps_cell);
    std::printf("       | interval factor %-18.3f | interval factor %-18s | stop: %s; grid %zu clogged %zu drained %zu "
                "other, adaptive %zu / %zu / %zu\n",
                grid_factor,
                a.critical_lo && a.critical_hi ? std::to_string(*a.critical_hi / *a.critical_lo).substr(0, 5).c_str()
                                               : "-",
                to_string(a.stop), grid_totals.clogged, grid_totals.drained, grid_totals.other, adaptive_totals.clogged,
                adaptive_totals.drained, adaptive_totals.other);
  }
  std::printf("\nintervals agree at both gravities: %s; fewest-runs ratio %.1fx, fewest-particle-steps ratio %.1fx "
              "(claim: >= 5x)\n",
              all_agree ? "yes" : "NO", worst_runs_ratio, worst_steps_ratio);
  return 0;
}
