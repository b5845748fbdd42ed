#include "cli/plot_script.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

extern char** environ;

namespace clogmap::cli {

namespace fs = std::filesystem;

std::string python_interpreter() {
  const char* chosen = std::getenv("CLOGMAP_PYTHON");
  return chosen != nullptr && *chosen != '\0' ? chosen : "/usr/bin/python3";
}

std::optional<std::string> find_plot_script(const std::string& name) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / "plot" / name);
    candidates.push_back(exe.parent_path().parent_path() / "share" / "clogmap" / "plot" / name);
  }
  candidates.push_back(fs::path(CLOGMAP_SOURCE_DIR) / "plot" / name);
  for (const fs::path& p : candidates)
    if (fs::is_regular_file(p, ec)) return p.string();
  return std::nullopt;
}

int run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const std::string python = python_interpreter();
  std::vector<std::string> argv{python, "-B", script};  // -B: no __pycache__ beside the script
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> pointers;
  for (std::string& a : argv) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, python.c_str(), nullptr, nullptr, pointers.data(), environ) != 0) return 127;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

void plot_after_sweep(const std::string& dir) {
  const auto script = find_plot_script("clogmap_plot.py");
  const std::string python = python_interpreter();
  if (!script || ::access(python.c_str(), X_OK) != 0) {
    std::fprintf(stderr, "clogmap sweep: no plots: %s not found (results are complete; `clogmap plot %s` later)\n",
                 script ? python.c_str() : "plot/clogmap_plot.py", dir.c_str());
    return;
  }
  const int status = run_plot_script(*script, {dir});
  if (status != 0 && status != kPlottingUnavailable)  // the script has said why it cannot plot
    std::fprintf(stderr, "clogmap sweep: no plots (plotter exit %d; results are complete; `clogmap plot %s` later)\n",
                 status, dir.c_str());
}

}  // namespace clogmap::cli
