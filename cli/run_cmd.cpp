// `clogmap run`: one simulation from the built-in defaults, a config file and --set overrides.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/output_files.hpp"
#include "cli/run_config_options.hpp"
#include "config/output_paths.hpp"
#include "config/run_config_json.hpp"
#include "engine/hopper.hpp"
#include "engine/run.hpp"
#include "sweep/journal.hpp"

namespace clogmap::cli {
namespace {

struct RunArgs {
  std::unique_ptr<RunConfigOptions> config;
  std::string out_path;
  std::string snapshot_dir;
};

// Prints a progress line on stderr at most every 2 s of wall time, from the first 2 s on.
class ProgressPrinter {
 public:
  void operator()(const engine::RunProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(2)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "[%6.0f s] %-9s t = %.4f s%s  particles %d  discharged %d  %.2e particle-steps/s\n",
                 elapsed, p.phase, p.sim_time_s,
                 p.phase_time_limit_s > 0 ? (" / " + std::to_string(p.phase_time_limit_s).substr(0, 6)).c_str() : "",
                 p.present, p.discharged, static_cast<double>(p.particle_steps) / elapsed);
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
};

int run_command(const RunArgs& args) {
  // Everything that can be bad input, output paths included, is checked before the first step.
  const config::json resolved = args.config->resolve();
  const engine::RunConfig run_config = config::to_run_config(resolved);
  if (!args.snapshot_dir.empty()) config::prepare_output_directory("--snapshot-dir", args.snapshot_dir);
  if (!args.out_path.empty()) config::prepare_output_file("--out", args.out_path);

  ProgressPrinter progress;
  engine::RunHooks hooks;
  hooks.on_progress = std::ref(progress);
  hooks.capture_snapshots = !args.snapshot_dir.empty();
  const engine::RunResult result = engine::run(run_config, hooks);

  if (!args.snapshot_dir.empty()) {
    const engine::Hopper hopper = engine::make_hopper(run_config.hopper);
    const double half = 0.5 * run_config.hopper.top_width_m;
    for (const auto& snapshot : result.snapshots)
      sweep::write_file_atomic(std::filesystem::path(args.snapshot_dir) / (snapshot.label + ".lammpstrj"),
                        lammps_dump(snapshot, -half, half, hopper.y_removal_m, hopper.y_top_m));
  }
  const std::string text = config::result_to_json(result, config::with_values_used(resolved, result)).dump(1) + "\n";
  if (args.out_path.empty()) {
    std::cout << text;
  } else {
    sweep::write_file_atomic(args.out_path, text);
  }
  std::fprintf(stderr, "clogmap run: %s, %d of %d discharged, %.3g s simulated + %.3g s fill, %.1f s wall, %.3g particle-steps/s\n",
               engine::to_string(result.status), result.discharged, result.n_particles, result.sim_time_s,
               result.fill_time_s, result.wall_time_s, result.particle_steps_per_s);
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one hopper simulation and write its result JSON");
  args->config = std::make_unique<RunConfigOptions>(cmd, RunConfigOptions::File::positional, /*with_seed=*/true);
  cmd->add_option("--out", args->out_path, "Write the result JSON here (default: stdout)");
  cmd->add_option("--snapshot-dir", args->snapshot_dir,
                  "Write LAMMPS text dumps at plug removal and at the end into this directory");
  cmd->callback([args, &exit_status] { exit_status = guarded("run", [&] { return run_command(*args); }); });
}

}  // namespace clogmap::cli
