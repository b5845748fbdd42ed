#include "config/output_paths.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "config/run_config_json.hpp"

namespace clogmap::config {
namespace {

namespace fs = std::filesystem;

void probe_write(const std::string& option, const fs::path& probe, const fs::path& target) {
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(option, "cannot write " + target.string() + ": " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

void prepare_output_directory(const std::string& option, const fs::path& dir) {
  if (dir.empty()) throw InputError(option, "an output folder is required");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(option, dir.string() + " exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(option, "cannot create " + dir.string() + ": " + ec.message());
  probe_write(option, dir / (".clogmap-write-test." + std::to_string(::getpid())), dir);
}

void prepare_output_file(const std::string& option, const fs::path& path) {
  std::error_code ec;
  if (path.empty() || fs::is_directory(path, ec) || !path.has_filename())
    throw InputError(option, "'" + path.string() + "' is a directory; give a file name");
  const fs::path parent = path.parent_path();
  if (!parent.empty()) {
    if (fs::exists(parent, ec) && !fs::is_directory(parent, ec))
      throw InputError(option, parent.string() + " exists and is not a directory");
    fs::create_directories(parent, ec);
    if (ec) throw InputError(option, "cannot create " + parent.string() + ": " + ec.message());
  }
  probe_write(option, path.string() + ".tmp", path);
}

}  // namespace clogmap::config
