// The run-config part of a command line, registered once for run, export-lammps and contact:
// the config file, the --set overrides and --seed, applied in command-line order.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "config/run_config_json.hpp"

namespace clogmap::cli {

class RunConfigOptions {
 public:
  enum class File { positional, option };  // `clogmap run CONFIG` | `clogmap contact --config CONFIG`

  // Registers the options on `command`; the object must outlive the parse (hold it in a shared_ptr).
  RunConfigOptions(CLI::App* command, File file, bool with_seed);
  RunConfigOptions(const RunConfigOptions&) = delete;
  RunConfigOptions& operator=(const RunConfigOptions&) = delete;

  // The --set assignments and each --seed N as "seed=N", in the order of the command line.
  std::vector<std::string> assignments() const;

  // Built-in defaults, the preset, the file's keys, then assignments() (config::resolve_run_json).
  config::json resolve() const;

  // The config file as given, or "(built-in defaults)".
  std::string source() const;

 private:
  CLI::App* command_;
  std::string config_path_;
  std::vector<std::string> sets_, seeds_;
  CLI::Option* set_option_ = nullptr;
  CLI::Option* seed_option_ = nullptr;
};

}  // namespace clogmap::cli
