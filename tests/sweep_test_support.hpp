// Helpers for the sweep tests that drive the clogmap binary: temporary folders, child
// processes with captured output, whole-file reads, and one spec's reference outputs.
#pragma once

#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sweep/journal.hpp"

namespace clogmap::sweep_test {

namespace fs = std::filesystem;

// A fresh folder under TMPDIR, removed with everything in it at scope exit.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "clogmap-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Starts argv with stdout and stderr sent to files (and cwd changed when given).
inline pid_t spawn(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err,
                   const fs::path& cwd = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, STDOUT_FILENO);
    ::dup2(e, STDERR_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

// Exit status, or 128 + signal number for a child killed by a signal (as the shell reports).
inline int wait_exit(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Result {
  int status;
  std::string out, err;
};

inline Result run(const std::vector<std::string>& argv, const fs::path& scratch, const fs::path& cwd = {}) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const int status = wait_exit(spawn(argv, out, err, cwd));
  return {status, read_file(out), read_file(err)};
}

// Lines in a journal, the header included (a torn last line counts too).
inline std::size_t journal_lines(const fs::path& journal) {
  const std::string text = read_file(journal);
  std::size_t n = 0;
  for (char ch : text) n += ch == '\n' ? 1 : 0;
  return n;
}

// Polls until the journal holds at least `records` task records (returns nullopt) or the
// child exits first (returns its status; it is reaped).
inline std::optional<int> wait_for_records(const fs::path& journal, std::size_t records, pid_t child) {
  while (true) {
    if (journal_lines(journal) >= records + 1) return std::nullopt;
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// One spec swept by the binary and the output files compared between runs: the uninterrupted
// single-thread sweep (run once, on first use) is the reference every interrupted, resumed or
// multi-threaded run of the same spec must equal byte for byte.
class SpecSweep {
 public:
  using Outputs = std::map<std::string, std::string>;

  SpecSweep(std::string spec, std::vector<std::string> outputs) : spec_(std::move(spec)), outputs_(std::move(outputs)) {}

  const std::string& spec() const { return spec_; }
  const std::vector<std::string>& output_names() const { return outputs_; }

  std::vector<std::string> args(const fs::path& out, int threads) const {
    return {CLOGMAP_BINARY, "sweep", spec_, "--out", out.string(), "--threads", std::to_string(threads), "--quiet"};
  }

  Outputs outputs_of(const fs::path& dir) const {
    Outputs o;
    for (const std::string& name : outputs_) o[name] = read_file(dir / name);
    return o;
  }

  const Outputs& reference() const {
    if (!reference_) {
      const Result r = run(args(reference_dir_ / "out", 1), reference_dir_.path());
      REQUIRE_MESSAGE(r.status == 0, r.err);
      reference_ = outputs_of(reference_dir_ / "out");
    }
    return *reference_;
  }

  // The reference sweep's folder (swept on first use), for what the output files do not hold.
  fs::path reference_folder() const {
    reference();
    return reference_dir_ / "out";
  }

  void check_same_as_reference(const fs::path& dir) const {
    const Outputs got = outputs_of(dir);
    for (const std::string& name : outputs_) {
      CAPTURE(name);
      CHECK(!got.at(name).empty());
      CHECK(got.at(name) == reference().at(name));  // bit-identical
    }
  }

 private:
  std::string spec_;
  std::vector<std::string> outputs_;
  TempDir reference_dir_;
  mutable std::optional<Outputs> reference_;
};

// The start of an h5py check script: opens argv[1] as f and asserts that every dataset carries
// a units attribute.
inline const std::string kOpenH5WithUnits =
    "import h5py, json, sys, math\n"
    "f = h5py.File(sys.argv[1], 'r')\n"
    "missing = []\n"
    "f.visititems(lambda n, o: missing.append(n) if isinstance(o, h5py.Dataset) and 'units' not in o.attrs else None)\n"
    "assert not missing, missing\n";

// Records in a journal that a resume would keep.
inline std::size_t valid_records(const fs::path& dir) {
  return clogmap::sweep::read_journal(dir / "journal.log").records.size();
}

}  // namespace clogmap::sweep_test
