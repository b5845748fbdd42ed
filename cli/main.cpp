// clogmap: cohesive hopper DEM (run, contact, export-lammps) and phase-diagram sweeps.
#include "cli/commands.hpp"
#include "source_revision.hpp"

int main(int argc, char** argv) {
  CLI::App app{"clogmap: will cohesive regolith flow or clog in a hopper under low gravity?"};
  app.require_subcommand(1);
  app.set_version_flag("--version", CLOGMAP_VERSION " (source " CLOGMAP_SOURCE_REVISION ")");
  app.failure_message(clogmap::cli::parse_error_line);
  int exit_status = 0;
  clogmap::cli::add_run_command(app, exit_status);
  clogmap::cli::add_contact_command(app, exit_status);
  clogmap::cli::add_export_command(app, exit_status);
  clogmap::cli::add_sweep_commands(app, exit_status);
  clogmap::cli::add_plot_command(app, exit_status);
  clogmap::cli::add_render_command(app, exit_status);
  clogmap::cli::add_slurm_command(app, exit_status);
  clogmap::cli::add_predict_command(app, exit_status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;  // bad command line is bad input
  }
  return exit_status;
}
