// `clogmap export-lammps`: the filled hopper of a config and seed as a LAMMPS data file and an
// input script that runs its discharge with the same walls, law and dt (config/lammps_export).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/run_config_options.hpp"
#include "config/lammps_export.hpp"
#include "config/output_paths.hpp"
#include "config/run_config_json.hpp"
#include "engine/filled_hopper.hpp"
#include "sweep/journal.hpp"

namespace clogmap::cli {
namespace {

struct ExportArgs {
  std::unique_ptr<RunConfigOptions> config;
  std::string out_dir;
  std::string pair_style = "auto";
  std::string walls = "intersect";
  std::string stop = "steps";
  std::string fill = "clogmap";
  std::int64_t steps = 0;
};

int export_command(const ExportArgs& args) {
  // Everything that can be bad input is checked before the (long) fill and before any write.
  const config::json resolved = args.config->resolve();
  const engine::RunConfig run_config = config::to_run_config(resolved);
  config::LammpsExportOptions options;
  options.pair_style = config::parse_lammps_pair_style(args.pair_style);
  options.walls = config::parse_lammps_walls(args.walls);
  options.stop = config::parse_lammps_stop(args.stop);
  if (args.steps < 0) throw config::InputError("--steps", "must be >= 0 (0: max_time_s / dt)");
  if (args.steps > 0 && options.stop == config::LammpsStop::clog_rules)
    throw config::InputError("--steps", "sets the run length of --stop steps only; clog-rules stops by itself");
  options.steps = args.steps;
  if (args.fill != "clogmap" && args.fill != "lammps")
    throw config::InputError("--fill", "must be clogmap or lammps, not '" + args.fill + "'");
  const bool lammps_pours = args.fill == "lammps";
  if (lammps_pours && options.stop != config::LammpsStop::clog_rules)
    throw config::InputError("--fill", "lammps needs --stop clog-rules (the pour ends by its own rules)");
  options.provenance = "config " + args.config->source() +
                       ", preset " + run_config.preset + ", seed " + std::to_string(run_config.seed) +
                       ", clogmap " CLOGMAP_VERSION;
  // A dry export of the empty hopper rejects configs LAMMPS cannot express before the fill.
  const engine::Hopper empty_hopper = engine::make_hopper(run_config.hopper);
  config::export_lammps(run_config, empty_hopper, engine::Particles{}, options);
  config::prepare_output_directory("--out", args.out_dir);

  engine::FillRecord record;
  const engine::FilledHopper filled = engine::fill_only(run_config, lammps_pours ? &record : nullptr);
  if (filled.simulation->unstable())
    throw std::runtime_error("fill unstable: " + filled.simulation->instability());
  if (lammps_pours) options.fill_record = &record;
  const config::LammpsExport ex =
      config::export_lammps(run_config, filled.hopper, filled.simulation->particles(), options);

  const std::filesystem::path out_dir(args.out_dir);
  sweep::write_file_atomic(out_dir / options.data_file_name, ex.data_file);
  for (std::size_t b = 0; b < ex.batch_files.size(); ++b) {
    char name[32];
    std::snprintf(name, sizeof name, "batch_%02zu.data", b + 1);
    sweep::write_file_atomic(out_dir / name, ex.batch_files[b]);
  }
  sweep::write_file_atomic(out_dir / "in.clogmap", ex.input_script);
  std::cerr << "clogmap export-lammps: " << filled.simulation->particles().size() << " disks ("
            << (filled.fill.settled ? "settled" : "NOT settled") << " after " << filled.fill.time_s
            << " s of fill), pair style " << ex.pair_style << ", dt " << ex.dt_s << " s, " << ex.steps
            << " steps -> " << (out_dir / "in.clogmap").string() << " (run: cd " << out_dir.string()
            << " && lmp -in in.clogmap)\n";
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export-lammps", "Write the filled hopper as a LAMMPS data file and an input script that runs it");
  args->config = std::make_unique<RunConfigOptions>(cmd, RunConfigOptions::File::positional, /*with_seed=*/true);
  cmd->add_option("--out", args->out_dir, "Directory for data.clogmap and in.clogmap")->required();
  cmd->add_option("--pair-style", args->pair_style,
                  "auto (gran/hertz/history where exact, else granular) | gran/hertz/history | granular");
  cmd->add_option("--walls", args->walls,
                  "intersect (one wall fix on the intersection of the segments' solids: one contact at a corner, "
                  "as clogmap) | per-segment (one fix per segment the pile can touch)");
  cmd->add_option("--stop", args->stop,
                  "steps (run the script's nsteps) | clog-rules (stop by clogmap's discharge rules: drained, at rest "
                  "for tau, or the time cap; writes outcome.txt, exits.clogmap and final.dump)");
  cmd->add_option("--fill", args->fill,
                  "clogmap (export the pile clogmap filled) | lammps (LAMMPS pours clogmap's fill batches itself, "
                  "by the fill's rules, then removes the plug; needs --stop clog-rules)");
  cmd->add_option("--steps", args->steps, "Default run length of the script [steps] (0: max_time_s / dt)");
  cmd->callback([args, &exit_status] {
    exit_status = guarded("export-lammps", [&] { return export_command(*args); });
  });
}

}  // namespace clogmap::cli
