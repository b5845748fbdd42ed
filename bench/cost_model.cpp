// The sweep's cost model (sweep/cost.hpp) against measured runs: for each finished task of the
// sweep folders given (their journals) and each `clogmap run` result JSON, the measured wall
// time beside the expected and worst-case estimates, their ratio, and the spread.
//
//   build/bench_cost_model results/fig10 moon.json ...
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"
#include "sweep/boundary.hpp"
#include "sweep/cost.hpp"
#include "sweep/folder.hpp"
#include "sweep/journal.hpp"
#include "sweep/tasks.hpp"

using namespace clogmap;

namespace {

std::vector<double> ratios;

void show(const std::string& label, const sweep::json& config, const sweep::json& result) {
  if (!result.is_object() || !result.value("wall_time_s", sweep::json()).is_number()) return;
  const sweep::CostEstimate c = sweep::estimate_cost(config::to_run_config(config));
  const double wall = result["wall_time_s"].get<double>();
  ratios.push_back(wall / c.expected_s);
  std::printf("%-40s %-8s %5d %9.1f %9.1f %9.1f %7.2f\n", label.c_str(), result.value("status", "?").c_str(),
              config["particles"]["count"].get<int>(), wall, c.expected_s, c.worst_s, wall / c.expected_s);
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("%-40s %-8s %5s %9s %9s %9s %7s\n", "task", "status", "N", "wall_s", "expected_s", "worst_s", "ratio");
  for (int a = 1; a < argc; ++a) {
    const std::filesystem::path path = argv[a];
    try {
      if (std::filesystem::is_directory(path)) {
        const sweep::SweepSpec spec = sweep::load_spec((path / sweep::kSpecFile).string());
        const sweep::TaskSet tasks = sweep::expand_tasks(spec);
        const std::vector<sweep::json> journal = sweep::read_journal(path / sweep::kJournalFile).records;
        if (spec.boundary) {
          // A boundary search's runs are planned from its journal, not listed by the grid.
          for (const sweep::PointSearch& point : sweep::plan_boundary(spec, tasks, journal).points)
            for (const sweep::BoundaryRun& run : point.runs)
              if (!run.record.is_null())
                show(path.string() + " #" + std::to_string(run.task.index), run.resolved, run.record["result"]);
        } else {
          const auto records = sweep::records_by_task(tasks, journal);
          for (const sweep::Task& t : tasks.tasks)
            if (!records[t.index].is_null())
              show(path.string() + " #" + std::to_string(t.index), tasks.run_config(t), records[t.index]["result"]);
        }
      } else {
        const sweep::json result = config::read_json_file(path.string());
        show(path.string(), result["config"], result);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_cost_model: %s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  if (ratios.empty()) return 0;
  std::sort(ratios.begin(), ratios.end());
  std::printf("wall / expected over %zu runs: min %.2f, median %.2f, max %.2f (seconds per particle-step assumed: %.0f ns)\n",
              ratios.size(), ratios.front(), ratios[ratios.size() / 2], ratios.back(),
              sweep::kSecondsPerParticleStep * 1e9);
  return 0;
}
