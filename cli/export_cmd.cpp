// `clogmap export-lammps`: the filled hopper of a config and seed as a LAMMPS data file and an
// input script that runs its discharge with the same walls, law and dt (config/lammps_export).
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/output_files.hpp"
#include "config/lammps_export.hpp"
#include "config/run_config_json.hpp"
#include "engine/run.hpp"

namespace clogmap::cli {
namespace {

struct ExportArgs {
  std::string config_path;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  std::string out_dir;
  std::string pair_style = "auto";
  std::int64_t steps = 0;
};

int export_command(const ExportArgs& args) {
  // Everything that can be bad input is checked before the (long) fill and before any write.
  std::vector<std::string> sets = args.sets;
  if (args.seed) sets.push_back("seed=" + std::to_string(*args.seed));
  const config::json resolved = config::resolve_run_file(args.config_path, sets);
  const engine::RunConfig run_config = config::to_run_config(resolved);
  config::LammpsExportOptions options;
  options.pair_style = config::parse_lammps_pair_style(args.pair_style);
  if (args.steps < 0) throw config::InputError("--steps", "must be >= 0 (0: max_time_s / dt)");
  options.steps = args.steps;
  if (args.out_dir.empty()) throw config::InputError("--out", "an output directory is required");
  if (std::filesystem::exists(args.out_dir) && !std::filesystem::is_directory(args.out_dir))
    throw config::InputError("--out", args.out_dir + " exists and is not a directory");
  options.provenance = "config " + (args.config_path.empty() ? std::string("(built-in defaults)") : args.config_path) +
                       ", preset " + run_config.preset + ", seed " + std::to_string(run_config.seed) +
                       ", clogmap " CLOGMAP_VERSION;
  // A dry export of the empty hopper rejects configs LAMMPS cannot express before the fill.
  const engine::Hopper empty_hopper = engine::make_hopper(run_config.hopper);
  config::export_lammps(run_config, empty_hopper, engine::Particles{}, options);

  const engine::FilledHopper filled = engine::fill_only(run_config);
  if (filled.simulation->unstable())
    throw std::runtime_error("fill unstable: " + filled.simulation->instability());
  const config::LammpsExport ex =
      config::export_lammps(run_config, filled.hopper, filled.simulation->particles(), options);

  std::filesystem::create_directories(args.out_dir);
  write_file_atomic(args.out_dir + "/" + options.data_file_name, ex.data_file);
  write_file_atomic(args.out_dir + "/in.clogmap", ex.input_script);
  std::cerr << "clogmap export-lammps: " << filled.simulation->particles().size() << " disks ("
            << (filled.fill.settled ? "settled" : "NOT settled") << " after " << filled.fill.time_s
            << " s of fill), pair style " << ex.pair_style << ", dt " << ex.dt_s << " s, " << ex.steps
            << " steps -> " << args.out_dir << "/in.clogmap (run: cd " << args.out_dir << " && lmp -in in.clogmap)\n";
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export-lammps", "Write the filled hopper as a LAMMPS data file and an input script that runs it");
  cmd->add_option("config", args->config_path, "Run config JSON (default: the built-in defaults)");
  cmd->add_option("--set", args->sets, "Override a key by dotted path, e.g. material.cohesion_N_per_m=0.01")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  cmd->add_option("--seed", args->seed, "Random seed (same as --set seed=N)");
  cmd->add_option("--out", args->out_dir, "Directory for data.clogmap and in.clogmap")->required();
  cmd->add_option("--pair-style", args->pair_style,
                  "auto (gran/hertz/history where exact, else granular) | gran/hertz/history | granular");
  cmd->add_option("--steps", args->steps, "Default run length of the script [steps] (0: max_time_s / dt)");
  cmd->callback([args, &exit_status] {
    exit_status = guarded("export-lammps", [&] { return export_command(*args); });
  });
}

}  // namespace clogmap::cli
