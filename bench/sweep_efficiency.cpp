// Sweep farm efficiency on 2 cores: tasks/s with 2 threads vs 1 on a sweep of equal tasks
// (same config, same seed: identical work), and the journal + output overhead as a fraction
// of the sweep's wall time. Target: efficiency >= 95%, overhead < 1%.
// Other processes on the cores distort the ratio: the CPU share each run got is printed so a
// loaded machine shows as such.
//   usage: bench_sweep_efficiency [--tasks 12] [--particles 60] [--json]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bench/support.hpp"
#include "sweep/driver.hpp"

namespace {

namespace fs = std::filesystem;
namespace sw = clogmap::sweep;

struct Timing {
  double elapsed_s = 0, journal_s = 0, output_s = 0, cpu_s = 0, busy_s = 0;
  std::uint64_t particle_steps = 0;
};

using clogmap::bench::process_cpu_s;

double load_average() {
  double load = 0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = 0;
    std::fclose(f);
  }
  return load;
}

Timing run_with(const sw::SweepSpec& spec, const sw::TaskSet& tasks, int threads, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  Timing t;
  const double cpu0 = process_cpu_s();
  {
    sw::Journal journal(dir / sw::kJournalFile, spec.hash);
    std::vector<const sw::Task*> pending;
    for (const sw::Task& task : tasks.tasks) pending.push_back(&task);
    sw::SchedulerOptions options;
    options.threads = threads;
    options.show_progress = false;
    options.total_tasks = tasks.tasks.size();
    const sw::SchedulerReport report = sw::run_tasks(tasks, pending, journal, options);
    t.elapsed_s = report.elapsed_s;
    t.journal_s = report.journal_s;
    t.busy_s = report.busy_s;
    t.particle_steps = report.particle_steps;
  }
  t.cpu_s = process_cpu_s() - cpu0;
  const auto t0 = std::chrono::steady_clock::now();
  sw::write_sweep_outputs(spec, tasks, dir);
  t.output_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  clogmap::bench::Options o(argc, argv, "bench_sweep_efficiency [--tasks 12] [--particles 60] [--json]");
  const int n_tasks = static_cast<int>(o.integer("--tasks", 12));
  const int particles = static_cast<int>(o.integer("--particles", 60));
  o.check_all_used();
  const std::string text = R"({"name": "bench", "base": {"particles": {"count": )" + std::to_string(particles) +
                           R"(, "diameter": {"min_m": 0.4e-3, "max_m": 0.6e-3}}, "fill": {"max_time_s": 0.1},
      "max_time_s": 0.3}, "grid": {}, "repetitions": )" +
                           std::to_string(n_tasks) + "}";
  const sw::SweepSpec spec = sw::parse_spec(sw::json::parse(text));
  sw::TaskSet tasks = sw::expand_tasks(spec);
  for (sw::Task& task : tasks.tasks) {  // equal tasks: one seed for all (ids stay distinct)
    task.seed = tasks.tasks[0].seed;
  }
  const fs::path dir = fs::temp_directory_path() / ("clogmap-bench-" + std::to_string(::getpid()));
  std::printf("sweep efficiency: %d equal tasks of %d particles (load average before: %.2f on %d cores)\n", n_tasks,
              particles, load_average(), sw::default_threads());
  const Timing one = run_with(spec, tasks, 1, dir);
  const Timing two = run_with(spec, tasks, 2, dir);
  fs::remove_all(dir);
  const double tps1 = n_tasks / one.elapsed_s, tps2 = n_tasks / two.elapsed_s;
  std::printf("  1 thread : %.3f tasks/s (%.2f s wall, CPU share %.0f%% of 1 core, %.3g particle-steps/s)\n", tps1,
              one.elapsed_s, 100 * one.cpu_s / one.elapsed_s, static_cast<double>(one.particle_steps) / one.elapsed_s);
  std::printf("  2 threads: %.3f tasks/s (%.2f s wall, CPU share %.0f%% of 2 cores, %.3g particle-steps/s)\n", tps2,
              two.elapsed_s, 100 * two.cpu_s / (2 * two.elapsed_s),
              static_cast<double>(two.particle_steps) / two.elapsed_s);
  std::printf("  2-thread efficiency (tasks/s ratio / 2): %.1f%% (target >= 95%%)\n", 100.0 * tps2 / (2 * tps1));
  // Per CPU-second of the process: what the farm itself costs, whatever else runs.
  std::printf("  tasks per CPU-second, 2 threads vs 1: %.1f%%\n",
              100.0 * (n_tasks / two.cpu_s) / (n_tasks / one.cpu_s));
  // The farm's own loss: time a worker spends outside engine runs (scheduling, journal,
  // waiting at the end); on a busy machine this is the part of efficiency the farm controls.
  std::printf("  farm utilisation, 2 threads: time in engine runs / (2 x wall) = %.2f%%\n",
              100.0 * two.busy_s / (2 * two.elapsed_s));
  // Journal time is summed over threads, so per-thread wall share is journal_s / threads.
  const double overhead = (two.journal_s / 2 + two.output_s) / (two.elapsed_s + two.output_s);
  std::printf("  journal %.4f s (summed over threads) + outputs %.4f s = %.3f%% of the 2-thread sweep (target < 1%%)\n",
              two.journal_s, two.output_s, 100.0 * overhead);
  if (o.json())
    clogmap::bench::print_json_row("sweep_efficiency", {{"tasks", n_tasks},
                                                        {"particles", particles},
                                                        {"efficiency", tps2 / (2 * tps1)},
                                                        {"farm_utilisation", two.busy_s / (2 * two.elapsed_s)},
                                                        {"overhead_fraction", overhead}});
  return 0;
}
