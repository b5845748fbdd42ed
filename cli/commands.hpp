// Subcommands of the one `clogmap` binary. Each registers itself on the app; its callback
// stores the process exit status (0 ok, 1 runtime failure, 2 bad input, 130/143 signals).
#pragma once

#include <CLI/CLI.hpp>

namespace clogmap::cli {

void add_run_command(CLI::App& app, int& exit_status);      // cli/run_cmd.cpp
void add_contact_command(CLI::App& app, int& exit_status);  // cli/contact_cmd.cpp
void add_export_command(CLI::App& app, int& exit_status);   // cli/export_cmd.cpp
void add_sweep_commands(CLI::App& app, int& exit_status);   // cli/sweep_cmd.cpp: sweep, status
void add_plot_command(CLI::App& app, int& exit_status);     // cli/plot_cmd.cpp
void add_render_command(CLI::App& app, int& exit_status);   // cli/render_cmd.cpp
void add_slurm_command(CLI::App& app, int& exit_status);    // cli/slurm_cmd.cpp

}  // namespace clogmap::cli
