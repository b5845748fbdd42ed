// The figures are drawn by Python scripts shipped in plot/ (matplotlib, Debian's
// python3-matplotlib); the C++ side checks the arguments and runs them.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace clogmap::cli {

// The interpreter: $CLOGMAP_PYTHON when set, else /usr/bin/python3, the one with Debian's
// h5py/numpy/matplotlib (not whatever `python3` is first on PATH).
std::string python_interpreter();
// Exit status of the scripts when matplotlib, h5py or numpy is missing (after one line saying so).
inline constexpr int kPlottingUnavailable = 3;

// Path of plot/<name>: next to the binary (plot/ or ../share/clogmap/plot/), else in the
// source tree the binary was built from; nullopt when none exists.
std::optional<std::string> find_plot_script(const std::string& name);

// Runs python_interpreter() script args... with the caller's stdout and stderr; returns its exit status
// (127 when the interpreter cannot be started, 128 + signal when killed).
int run_plot_script(const std::string& script, const std::vector<std::string>& args);

// `clogmap plot DIR` as a sweep's last step: never fails the sweep. Prints one line when
// plotting is unavailable or fails, and the script's own summary otherwise.
void plot_after_sweep(const std::string& dir);

}  // namespace clogmap::cli
