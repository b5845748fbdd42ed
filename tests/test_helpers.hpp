// Shared helpers of the test suite: running the clogmap binary and small fast configs.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace clogmap::test {

struct CommandResult {
  int exit_status;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line, capturing stdout+stderr.
inline CommandResult run_command(const std::string& command) {
  CommandResult r{-1, {}};
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = ::pclose(pipe);
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string binary() { return CLOGMAP_BINARY; }

// A scratch directory unique to this test process.
inline std::string scratch_dir(const std::string& name) {
  const std::string dir = "/tmp/clogmap_test_" + std::to_string(::getpid()) + "_" + name;
  std::string cmd = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  (void)std::system(cmd.c_str());
  return dir;
}

}  // namespace clogmap::test
