// The sweep spec (schemas/sweep.schema.json): a base run config, grid axes over run-config keys
// by dotted path, repetitions and a seed. Parsing validates everything; errors name JSON paths.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"
#include "sweep/boundary_stats.hpp"

namespace clogmap::sweep {

using nlohmann::json;

// Limits that keep a typo from asking for a sweep no machine finishes.
inline constexpr std::size_t kMaxAxisValues = 10'000;
inline constexpr std::size_t kMaxGridPoints = 10'000;
inline constexpr std::size_t kMaxTasks = 100'000;
inline constexpr int kMaxRepetitions = 10'000;
inline constexpr std::uint64_t kMaxSeed = (std::uint64_t{1} << 53) - 1;  // exact in any JSON reader

struct Axis {
  std::string path;          // dotted run-config key, e.g. "material.cohesion_N_per_m"
  std::vector<json> values;  // explicit list, ranges already expanded
};

// The optional `boundary` block: instead of a grid over the axis, an adaptive search at every
// point of the outer grid for the axis value where the clog probability equals `probability`.
// independent: each outer point searched alone (sweep/boundary_stats.hpp); joint: rounds
// planned from every point's runs with one smooth model across the outer axis
// (sweep/joint_search.hpp).
enum class BoundaryStrategy { independent, joint };

struct BoundarySpec {
  std::string axis;         // dotted run-config key with a continuous value
  SearchSettings settings;  // range, scale, probability, precision, batch, budget
  BoundaryStrategy strategy = BoundaryStrategy::independent;
};

struct SweepSpec {
  std::string name;        // also the default output folder results/<name>/
  json base;               // user run config (preset + overrides) as given
  std::vector<Axis> grid;  // sorted by path (the canonical JSON key order)
  int repetitions = 16;  // grid sweeps only; a boundary search sizes its own rounds
  std::uint64_t seed = 1;
  std::optional<BoundarySpec> boundary;
  json canonical;    // normalised spec (defaults filled in); hashed and saved
  std::string hash;  // 16 hex digits of FNV-1a 64 over canonical text
  // What a sweep folder holds, compared to let a spec continue it (and named by its journal's
  // header): a grid sweep's hash; a boundary search's leaves out boundary.max_runs_per_point and
  // boundary.relative_precision, which only say when the search stops, so that a search can be
  // extended in its folder by raising the one or tightening the other (sweep/folder.hpp).
  std::string identity;
};

// Structure and ranges of the spec itself; grid points are checked by expand_tasks.
// Throws config::InputError naming the JSON path ("grid.gravity_G[2]: must be > 0").
SweepSpec parse_spec(const json& document);

// read_json_file + parse_spec.
SweepSpec load_spec(const std::string& path);

// Built-in spec used when `clogmap sweep` is given none (also examples/default.json).
json default_spec_json();

// The value of an axis (or a base key) at a grid point: a number prints in shortest
// round-trip form, a string as itself. Used for column names, status and plots.
std::string value_text(const json& value);

// A derived number for people to read (status, --runs): `digits` significant digits. Tables
// that are data (boundary.csv, phase_diagram.csv, results.h5) keep value_text's full precision.
std::string readable_number(double value, int digits = 4);

// The reason part of an InputError's "path: reason", for re-raising it under a spec path.
std::string error_reason(const config::InputError& error);

}  // namespace clogmap::sweep
