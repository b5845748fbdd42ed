#include "sweep/spec.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <cstdint>

#include "config/inert_keys.hpp"
#include "config/json_path.hpp"
#include "config/number_text.hpp"
#include "config/run_config_json.hpp"
#include "sweep/hash.hpp"

namespace clogmap::sweep {
namespace {

using config::InputError;

// The built-in spec: a boundary search small enough for minutes on 2 cores, over a cohesion
// range wide enough to hold the boundary from Earth to asteroid gravity.
// examples/default.json is the same text (a test keeps them equal).
constexpr const char* kDefaultSpec = R"({
  "name": "default",
  "description": "Built-in boundary search: the critical cohesion phi_c (P_clog = 0.5) at Earth (1 G), Mars (0.38 G), Moon (0.16 G) and asteroid (0.03 G, as Ceres) gravity, with its 95% interval and the fitted law log10 phi_c = a + s log10 g. 200 disks of 0.2-0.3 mm (fast-preset material) above a 2 mm throat; rounds of 4 runs per gravity, at most 12 (48 runs, minutes on 2 cores). The same hopper as a grid sweep: examples/grid_default.json.",
  "base": {"preset": "fast", "particles": {"count": 200, "diameter": {"min_m": 0.0002, "max_m": 0.0003}},
           "hopper": {"throat_length_m": 0.002}},
  "grid": {"gravity_G": [1.0, 0.38, 0.16, 0.03]},
  "boundary": {"axis": "material.cohesion_N_per_m", "range": [1e-05, 0.03], "scale": "log", "probability": 0.5,
               "relative_precision": 0.5, "batch": 4, "max_runs_per_point": 12},
  "seed": 1
})";

const char* type_name(const json& v) { return config::json_type_name(v); }

std::string format_number(double x) { return value_text(json(x)); }

// An integer's value, saturated at the int64 range (a huge unsigned reads as INT64_MAX).
std::int64_t integer_of(const json& v) {
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) return INT64_MAX;
  return v.get<std::int64_t>();
}

std::string index_path(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string axis_path(const std::string& key) {
  // JSON keys with dots are still one key: write them as grid.<key>, as users do.
  return "grid." + key;
}

bool is_valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.' || name[0] == '-') return false;
  for (char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return true;
}

double range_number(const json& range, const std::string& path, std::size_t i) {
  const json& v = range[i];
  if (!v.is_number()) throw InputError(index_path(path, i), std::string("expected a number, got ") + type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(index_path(path, i), "must be finite");
  return x;
}

// {"log": [min, max, n]} or {"linear": [min, max, n]}: n values, ends included.
std::vector<json> expand_range(const json& axis, const std::string& path) {
  if (axis.size() != 1 || !(axis.contains("log") || axis.contains("linear")))
    throw InputError(path, "expected a list of values, {\"log\": [min, max, n]} or {\"linear\": [min, max, n]}");
  const bool log = axis.contains("log");
  const std::string rpath = path + (log ? ".log" : ".linear");
  const json& range = axis.begin().value();
  if (!range.is_array() || range.size() != 3) throw InputError(rpath, "expected [min, max, n]");
  const double lo = range_number(range, rpath, 0);
  const double hi = range_number(range, rpath, 1);
  const json& count = range[2];
  if (!count.is_number_integer())
    throw InputError(index_path(rpath, 2), std::string("expected an integer count, got ") + type_name(count));
  const std::int64_t n = integer_of(count);
  if (n > static_cast<std::int64_t>(kMaxAxisValues))
    throw InputError(index_path(rpath, 2), "at most " + std::to_string(kMaxAxisValues) + " values per axis");
  if (n < 1) throw InputError(index_path(rpath, 2), "must be >= 1");
  if (n == 1 && lo != hi) throw InputError(index_path(rpath, 2), "a range with min != max needs n >= 2");
  if (hi < lo) throw InputError(index_path(rpath, 1), "must be >= min (" + format_number(lo) + ")");
  if (log && !(lo > 0)) throw InputError(index_path(rpath, 0), "must be > 0 on a log range");
  std::vector<json> values;
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
    double x = log ? std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo))) : lo + t * (hi - lo);
    if (k == 0) x = lo;  // ends exact, whatever the rounding of the formula
    if (k == n - 1) x = hi;
    values.emplace_back(x);
  }
  return values;
}

Axis parse_axis(const std::string& key, const json& axis, const json& defaults) {
  const std::string path = axis_path(key);
  if (key == "seed")
    throw InputError(path, "tasks derive their seeds from the spec's top-level \"seed\"; it cannot be an axis");
  const json* leaf = config::find_path(defaults, key);
  if (leaf == nullptr) throw InputError(path, "no such run-config key");
  if (leaf->is_object())
    throw InputError(path, "names a group of keys; give a single key such as " + key + "." + leaf->begin().key());
  Axis out{key, {}};
  if (axis.is_array()) {
    if (axis.empty()) throw InputError(path, "empty axis: give at least one value");
    if (axis.size() > kMaxAxisValues)
      throw InputError(path, "at most " + std::to_string(kMaxAxisValues) + " values per axis");
    for (std::size_t i = 0; i < axis.size(); ++i) {
      if (axis[i].is_object()) throw InputError(index_path(path, i), "expected a value, got an object");
      if (axis[i].is_number_float() && !std::isfinite(axis[i].get<double>()))
        throw InputError(index_path(path, i), "must be finite");
      for (std::size_t j = 0; j < i; ++j)
        if (axis[j] == axis[i]) throw InputError(index_path(path, i), "repeats value " + value_text(axis[i]));
      out.values.push_back(axis[i]);
    }
  } else if (axis.is_object()) {
    out.values = expand_range(axis, path);
  } else {
    throw InputError(path, std::string("expected a list of values or a range, got ") + type_name(axis));
  }
  return out;
}

// --- the boundary block -------------------------------------------------------------------

double boundary_number(const json& block, const char* key, double fallback) {
  const std::string path = std::string("boundary.") + key;
  if (!block.contains(key)) return fallback;
  const json& v = block[key];
  if (!v.is_number()) throw InputError(path, std::string("expected a number, got ") + type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(path, "must be finite");
  return x;
}

int boundary_count(const json& block, const char* key, int fallback, int max) {
  const std::string path = std::string("boundary.") + key;
  if (!block.contains(key)) return fallback;
  const json& v = block[key];
  if (!v.is_number_integer()) throw InputError(path, std::string("expected an integer, got ") + type_name(v));
  const std::int64_t n = integer_of(v);
  if (n < 1) throw InputError(path, "must be >= 1");
  if (n > max) throw InputError(path, "must be <= " + std::to_string(max));
  return static_cast<int>(n);
}

// The axis must be a single run-config key with a continuous value (a float, or a key whose
// default is null / "auto" and that takes numbers), and not also set by the grid or the base:
// there the search would silently override it.
void check_boundary_axis(const std::string& axis, const json& defaults, const SweepSpec& spec) {
  if (axis == "seed") throw InputError("boundary.axis", "tasks derive their seeds from the spec's top-level \"seed\"");
  const json* leaf = config::find_path(defaults, axis);
  if (leaf == nullptr) throw InputError("boundary.axis", "no such run-config key: " + axis);
  if (leaf->is_object())
    throw InputError("boundary.axis", "names a group of keys; give a single key such as " + axis + "." +
                                          leaf->begin().key());
  const bool continuous = leaf->is_number_float() || leaf->is_null() || (leaf->is_string() && *leaf == "auto");
  if (!continuous)
    throw InputError("boundary.axis", axis + " does not take a continuous number (its default is " +
                                          value_text(*leaf) + "); search a key such as material.cohesion_N_per_m");
  for (const Axis& a : spec.grid)
    if (a.path == axis)
      throw InputError(axis_path(axis), "is also boundary.axis: the search sets it in every run; remove it from grid");
  if (config::find_path(spec.base, axis) != nullptr)
    throw InputError("base." + axis, "has no effect: boundary.axis sets it in every run; remove it from base");
}

// The joint model runs along one outer axis in its logarithm, through a quadratic centre.
BoundaryStrategy parse_strategy(const json& value, const SweepSpec& spec) {
  const std::string text = value.is_string() ? value.get<std::string>() : "";
  if (text == "independent") return BoundaryStrategy::independent;
  if (text != "joint")
    throw InputError("boundary.strategy", std::string("expected \"independent\" or \"joint\", got ") +
                                              (value.is_string() ? "\"" + text + "\"" : type_name(value)));
  if (spec.grid.size() != 1)
    throw InputError("boundary.strategy", "joint needs exactly one grid axis (the model runs along it), got " +
                                              std::to_string(spec.grid.size()));
  const Axis& axis = spec.grid[0];
  std::vector<double> seen;
  for (const json& v : axis.values) {
    if (!v.is_number() || !(v.get<double>() > 0))
      throw InputError("boundary.strategy", "joint needs grid." + axis.path + " to hold numbers > 0 (the model runs along its logarithm)");
    if (std::find(seen.begin(), seen.end(), v.get<double>()) == seen.end()) seen.push_back(v.get<double>());
  }
  if (seen.size() < 3)
    throw InputError("boundary.strategy", "joint needs >= 3 distinct values of grid." + axis.path +
                                              " (its centre is quadratic along the axis), got " + std::to_string(seen.size()));
  return BoundaryStrategy::joint;
}

// Parses the block into spec.boundary and returns its canonical form (defaults filled in).
json parse_boundary(const json& block, const json& defaults, SweepSpec& spec) {
  if (!block.is_object()) throw InputError("boundary", std::string("expected an object, got ") + type_name(block));
  static const char* const kBoundaryKeys[] = {"axis",  "range", "scale", "probability", "relative_precision",
                                              "batch", "max_runs_per_point", "strategy"};
  for (const auto& [key, value] : block.items()) {
    bool known = false;
    for (const char* k : kBoundaryKeys) known = known || key == k;
    if (!known)
      throw InputError("boundary." + key,
                       "unknown key (expected axis, range, scale, probability, relative_precision, batch, "
                       "max_runs_per_point, strategy)");
  }
  BoundarySpec b;
  if (!block.contains("axis")) throw InputError("boundary.axis", "required (the run-config key to search)");
  if (!block["axis"].is_string())
    throw InputError("boundary.axis", std::string("expected a string, got ") + type_name(block["axis"]));
  b.axis = block["axis"].get<std::string>();
  check_boundary_axis(b.axis, defaults, spec);

  std::string scale = "log";
  if (block.contains("scale")) {
    if (!block["scale"].is_string())
      throw InputError("boundary.scale", std::string("expected \"log\" or \"linear\", got ") + type_name(block["scale"]));
    scale = block["scale"].get<std::string>();
  }
  if (scale != "log" && scale != "linear")
    throw InputError("boundary.scale", "expected \"log\" or \"linear\", got \"" + scale + "\"");
  SearchSettings& s = b.settings;
  s.scale = scale == "log" ? AxisScale::log : AxisScale::linear;

  if (!block.contains("range")) throw InputError("boundary.range", "required ([min, max] of the axis)");
  const json& range = block["range"];
  if (!range.is_array() || range.size() != 2) throw InputError("boundary.range", "expected [min, max]");
  s.range_lo = range_number(range, "boundary.range", 0);
  s.range_hi = range_number(range, "boundary.range", 1);
  if (!(s.range_hi > s.range_lo))
    throw InputError("boundary.range[1]", "must be > min (" + format_number(s.range_lo) + ")");
  if (s.scale == AxisScale::log && !(s.range_lo > 0))
    throw InputError("boundary.range[0]", "must be > 0 with scale log (got " + format_number(s.range_lo) +
                                              "); use scale linear or a positive minimum");

  s.probability = boundary_number(block, "probability", 0.5);
  if (!(s.probability > 0 && s.probability < 1)) throw InputError("boundary.probability", "must be in (0, 1)");
  s.relative_precision = boundary_number(block, "relative_precision", 0.25);
  if (!(s.relative_precision > 0)) throw InputError("boundary.relative_precision", "must be > 0");
  s.batch = boundary_count(block, "batch", 4, 1000);
  s.max_runs = boundary_count(block, "max_runs_per_point", 64, kMaxRepetitions);
  if (s.max_runs < s.batch)
    throw InputError("boundary.max_runs_per_point", "must be >= batch (" + std::to_string(s.batch) + ")");
  if (block.contains("strategy")) b.strategy = parse_strategy(block["strategy"], spec);
  spec.boundary = b;
  json canonical = {{"axis", b.axis},
          {"range", {s.range_lo, s.range_hi}},
          {"scale", scale},
          {"probability", s.probability},
          {"relative_precision", s.relative_precision},
          {"batch", s.batch},
          {"max_runs_per_point", s.max_runs}};
  // Only a spec that names the joint strategy carries the key: the default leaves the
  // canonical text, and so the hash of every existing spec, as it was.
  if (b.strategy == BoundaryStrategy::joint) canonical["strategy"] = "joint";
  return canonical;
}

}  // namespace

std::string value_text(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) {
    // Shortest text that reads back to the same double: stable names for files and columns.
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, value.get<double>());
    return std::string(buffer, r.ptr);
  }
  return value.dump();
}

std::string readable_number(double value, int digits) { return config::significant_text(value, digits); }

SweepSpec parse_spec(const json& document) {
  if (!document.is_object()) throw InputError("", std::string("expected a JSON object, got ") + type_name(document));
  // "$schema" is for editors; "spec_hash" (written into DIR/spec.json) must match the content.
  static const char* const kKeys[] = {"$schema", "spec_hash",   "name", "description", "base",
                                      "grid",    "repetitions", "seed", "boundary"};
  for (const auto& [key, value] : document.items()) {
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known) throw InputError(key, "unknown key (expected name, description, base, grid, repetitions, seed, boundary)");
  }
  SweepSpec spec;
  json canonical = json::object();

  if (!document.contains("name")) throw InputError("name", "required");
  if (!document["name"].is_string())
    throw InputError("name", std::string("expected a string, got ") + type_name(document["name"]));
  spec.name = document["name"].get<std::string>();
  if (!is_valid_name(spec.name))
    throw InputError("name", "must be 1-64 characters of A-Z a-z 0-9 _ - . and not start with . or - (it names the "
                             "output folder, which must not be hidden or read as an option)");
  canonical["name"] = spec.name;

  if (document.contains("description")) {
    if (!document["description"].is_string()) throw InputError("description", "expected a string");
    canonical["description"] = document["description"];
  }

  spec.base = document.value("base", json::object());
  if (!spec.base.is_object())
    throw InputError("base", std::string("expected an object (a run config), got ") + type_name(spec.base));
  if (spec.base.contains("seed"))
    throw InputError("base.seed", "tasks derive their seeds from the spec's top-level \"seed\"; set that instead");
  if (!document.contains("grid")) throw InputError("grid", "required (an object of axes)");
  const json& grid = document["grid"];
  if (!grid.is_object()) throw InputError("grid", std::string("expected an object of axes, got ") + type_name(grid));
  // A base key without effect under the base's modes is the base's error, unless an axis
  // changes a mode: then it is judged at each grid point (expand_tasks). A key made inert by
  // an axis's plain value (JKR at the base's zero cohesion) is judged at each task.
  bool mode_axis = false;
  std::vector<std::string> axes;
  for (const auto& [key, axis] : grid.items()) {
    mode_axis = mode_axis || config::is_mode_key(key);
    axes.push_back(key);
  }
  if (document.contains("boundary") && document["boundary"].is_object() && document["boundary"].contains("axis") &&
      document["boundary"]["axis"].is_string())
    axes.push_back(document["boundary"]["axis"].get<std::string>());
  try {
    (void)config::resolve_run_json(spec.base, {}, mode_axis ? config::InertKeys::allow : config::InertKeys::refuse, axes);
  } catch (const InputError& e) {
    throw InputError(e.path().empty() ? "base" : "base." + e.path(), error_reason(e));
  }
  canonical["base"] = spec.base;

  const json defaults = config::default_run_json();
  std::size_t points = 1;
  for (const auto& [key, axis] : grid.items()) {
    spec.grid.push_back(parse_axis(key, axis, defaults));
    points *= spec.grid.back().values.size();
    if (points > kMaxGridPoints)
      throw InputError("grid", "more than " + std::to_string(kMaxGridPoints) + " grid points");
  }
  canonical["grid"] = grid;

  if (document.contains("boundary")) {
    canonical["boundary"] = parse_boundary(document["boundary"], defaults, spec);
    if (document.contains("repetitions"))
      throw InputError("repetitions",
                       "has no effect with a boundary block: runs per point are set by boundary.batch and "
                       "boundary.max_runs_per_point");
    spec.repetitions = 1;
    if (points * static_cast<std::size_t>(spec.boundary->settings.max_runs) > kMaxTasks)
      throw InputError("boundary.max_runs_per_point",
                       std::to_string(points) + " grid points x " + std::to_string(spec.boundary->settings.max_runs) +
                           " runs exceed the limit of " + std::to_string(kMaxTasks) + " tasks");
  } else if (document.contains("repetitions")) {
    const json& r = document["repetitions"];
    if (!r.is_number_integer())
      throw InputError("repetitions", std::string("expected an integer, got ") + type_name(r));
    const std::int64_t n = integer_of(r);
    if (n > kMaxRepetitions) throw InputError("repetitions", "must be <= " + std::to_string(kMaxRepetitions));
    if (n < 1) throw InputError("repetitions", "must be >= 1");
    spec.repetitions = static_cast<int>(n);
  }
  if (!spec.boundary) canonical["repetitions"] = spec.repetitions;
  if (points * static_cast<std::size_t>(spec.repetitions) > kMaxTasks)
    throw InputError("repetitions", std::to_string(points) + " grid points x " + std::to_string(spec.repetitions) +
                                        " repetitions exceed the limit of " + std::to_string(kMaxTasks) + " tasks");

  if (document.contains("seed")) {
    const json& s = document["seed"];
    if (!s.is_number_integer()) throw InputError("seed", std::string("expected an integer, got ") + type_name(s));
    const std::int64_t seed = integer_of(s);
    if (seed < 0 || static_cast<std::uint64_t>(seed) > kMaxSeed) throw InputError("seed", "must be in [0, 2^53 - 1]");
    spec.seed = static_cast<std::uint64_t>(seed);
  }
  canonical["seed"] = spec.seed;

  spec.canonical = std::move(canonical);
  spec.hash = hex64(fnv1a64(config::canonical_dump(spec.canonical)));
  spec.identity = spec.hash;
  if (spec.boundary) {
    json held = spec.canonical;
    held["boundary"].erase("max_runs_per_point");
    held["boundary"].erase("relative_precision");
    spec.identity = hex64(fnv1a64(config::canonical_dump(held)));
  }
  if (document.contains("spec_hash") && document["spec_hash"] != spec.hash)
    throw InputError("spec_hash", document["spec_hash"].dump() + " is not the hash of this spec (" + spec.hash +
                                      "): it was edited after a sweep wrote it; remove spec_hash to use it as a new spec");
  return spec;
}

std::string error_reason(const InputError& e) {
  return std::string(e.what()).substr(e.path().empty() ? 8 : e.path().size() + 2);  // "(root): " is 8
}

SweepSpec load_spec(const std::string& path) { return parse_spec(config::read_json_file(path)); }

json default_spec_json() { return json::parse(kDefaultSpec); }

}  // namespace clogmap::sweep
