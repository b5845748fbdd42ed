// What the benchmarks share: `--name value` options with --json, CPU timers, the cached filled
// states (one line of text, then x y r vx vy omega per disk), the state fingerprint, and one
// JSON line of figures per benchmark row (--json), for scripts.
#pragma once

#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "engine/hash.hpp"
#include "engine/simulation.hpp"

namespace clogmap::bench {

// CPU seconds of the calling thread: the machine may be shared, so its wall clock would count
// the time the benchmark waited for a core.
inline double thread_cpu_s() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU seconds of the whole process (all threads, user + system).
inline double process_cpu_s() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// `--name value` options and the flag --json. Unknown names, a missing value or a value that
// does not parse end the program with a one-line error and status 2 (check_all_used).
class Options {
 public:
  Options(int argc, char** argv, std::string usage) : usage_(std::move(usage)) {
    for (int a = 1; a < argc; ++a) {
      const std::string name = argv[a];
      if (name == "--json") {
        json_ = true;
      } else if (name == "--help") {
        std::printf("%s\n", usage_.c_str());
        std::exit(0);
      } else if (name.rfind("--", 0) == 0 && a + 1 < argc) {
        values_[name] = argv[++a];
      } else {
        fail(name + ": not an option with a value (usage: " + usage_ + ")");
      }
    }
  }
  bool json() const { return json_; }
  std::string text(const std::string& name, const std::string& fallback) { return take(name).value_or(fallback); }
  long long integer(const std::string& name, long long fallback) {
    const auto v = take(name);
    return v ? parse<long long>(name, *v) : fallback;
  }
  double number(const std::string& name, double fallback) {
    const auto v = take(name);
    return v ? parse<double>(name, *v) : fallback;
  }
  // A comma-separated list ("" gives an empty one).
  std::vector<std::string> list(const std::string& name, const std::vector<std::string>& fallback) {
    const auto v = take(name);
    if (!v) return fallback;
    std::vector<std::string> items;
    std::stringstream in(*v);
    for (std::string item; std::getline(in, item, ',');) items.push_back(item);
    return items;
  }
  std::vector<long long> integers(const std::string& name, const std::vector<long long>& fallback) {
    const auto v = take(name);
    if (!v) return fallback;
    std::vector<long long> items;
    std::stringstream in(*v);
    for (std::string item; std::getline(in, item, ',');) items.push_back(parse<long long>(name, item));
    return items;
  }
  // After every option has been read: any left over is unknown.
  void check_all_used() const {
    if (!values_.empty()) fail(values_.begin()->first + ": unknown option (usage: " + usage_ + ")");
  }
  [[noreturn]] static void fail(const std::string& message) {
    std::fprintf(stderr, "%s\n", message.c_str());
    std::exit(2);
  }

 private:
  std::optional<std::string> take(const std::string& name) {
    const auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    std::string v = it->second;
    values_.erase(it);
    return v;
  }
  template <typename T>
  static T parse(const std::string& name, const std::string& text) {
    std::istringstream in(text);
    T v{};
    if (!(in >> v) || !in.eof()) fail(name + ": '" + text + "' is not a number");
    return v;
  }
  std::string usage_;
  std::map<std::string, std::string> values_;
  bool json_ = false;
};

// The fingerprint of a state: FNV-1a 64 of the bits of every disk's x, then y, vx, vy and
// omega, in index order (equal fingerprints: bit-identical states).
inline std::uint64_t state_fingerprint(const engine::Particles& p) {
  std::uint64_t h = engine::kFnv1aOffsetBasis;
  for (const auto* column : {&p.x, &p.y, &p.vx, &p.vy, &p.omega})
    h = engine::fnv1a64(column->data(), column->size() * sizeof(double), h);
  return h;
}

inline std::string hex(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

// A filled state as the cache keeps it.
struct CachedState {
  std::string header;  // how it was made
  std::vector<double> x, y, r, vx, vy, omega;
  std::size_t size() const { return x.size(); }
};

// Reads a cache file; false when it does not exist or holds no disk.
inline bool read_state(const std::string& path, CachedState& s) {
  std::ifstream in(path);
  if (!in || !std::getline(in, s.header)) return false;
  double v[6];
  while (in >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]) {
    s.x.push_back(v[0]), s.y.push_back(v[1]), s.r.push_back(v[2]);
    s.vx.push_back(v[3]), s.vy.push_back(v[4]), s.omega.push_back(v[5]);
  }
  return !s.x.empty();
}

// Writes a cache file under a temporary name and renames it: never half-written.
inline void write_state(const std::string& path, const CachedState& s) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out.precision(17);
    out << s.header << '\n';
    for (std::size_t i = 0; i < s.size(); ++i)
      out << s.x[i] << ' ' << s.y[i] << ' ' << s.r[i] << ' ' << s.vx[i] << ' ' << s.vy[i] << ' ' << s.omega[i] << '\n';
  }
  std::filesystem::rename(tmp, path);
}

// The default folder of the cached states.
inline std::string state_cache_dir() { return (std::filesystem::temp_directory_path() / "clogmap_bench_cache").string(); }

// One row of figures as a JSON line on stdout: {"bench": name, ...fields}.
inline void print_json_row(const std::string& bench, nlohmann::json fields) {
  fields["bench"] = bench;
  std::printf("%s\n", fields.dump().c_str());
  std::fflush(stdout);
}

}  // namespace clogmap::bench
