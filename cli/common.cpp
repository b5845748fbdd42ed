// What the subcommands share: error reporting, the one-line parse error, pasteable commands.
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "cli/commands.hpp"
#include "config/run_config_json.hpp"

namespace clogmap::cli {

int guarded(const char* command, const std::function<int()>& body) {
  const auto report = [command](const char* kind, const std::string& what) {
    std::cerr << "clogmap " << command << ": " << kind << ": " << what << '\n';
  };
  try {
    return body();
  } catch (const config::InputError& e) {
    report("error", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    report("error", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // Output paths are checked before any work, so this is a failure on the way (disk full, ...).
    report("failed", e.code().message() + ": " + e.path1().string());
    return 1;
  } catch (const std::exception& e) {
    report("failed", e.what());
    return 1;
  }
}

std::string parse_error_line(const CLI::App* app, const CLI::Error& error) {
  std::string command = "clogmap";
  for (const CLI::App* sub = app; sub != nullptr;) {
    const auto parsed = sub->get_subcommands();
    if (parsed.empty()) break;
    sub = parsed.front();
    command += " " + sub->get_name();
  }
  return command + ": error: " + error.what() + " (see " + command + " --help)\n";
}

std::string binary_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("clogmap") : self.string();
}

}  // namespace clogmap::cli
