// Run config as JSON: built-in defaults, presets, --set overrides, validation into the typed
// engine::RunConfig, and the result JSON. Every error names the dotted path of its key.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config.hpp"
#include "engine/result.hpp"

namespace clogmap::config {

using nlohmann::json;

// Bad input: what() is "<dotted.path>: <reason>", one line. CLIs map it to exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string path, const std::string& reason)
      : std::runtime_error((path.empty() ? std::string("(root)") : path) + ": " + reason),
        path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The full config tree with every key at its built-in default (the `fast` preset): the JSON
// form of engine::RunConfig's defaults.
json default_run_json();

// default_run_json() with `preset`'s values (InputError for an unknown preset).
json preset_defaults(const std::string& preset);

// Resolution order: built-in defaults, then the preset (taken from `user` or from a
// `--set preset=...`), then the keys of `user`, then each `sets` entry ("a.b.c=value") in
// order. Unknown keys and wrong types throw InputError. The result is complete and canonical,
// except that a config without a size table leaves out the keys that say how a table is read
// (particles.diameter.table_basis, table_cumulative) at their defaults: added later, they would
// change the text every earlier config resolves to.
// Keys without effect under the chosen modes (config/inert_keys.hpp) are refused too, unless
// `inert` is allow: for a sweep's base alone, whose modes a grid axis may still change. Keys
// made inert by a value in `set_per_task` (a sweep's axes, whose values each task sets) are
// left to each task's resolution.
enum class InertKeys { refuse, allow };
json resolve_run_json(const json& user, const std::vector<std::string>& sets = {}, InertKeys inert = InertKeys::refuse,
                      const std::vector<std::string>& set_per_task = {});

// Overlay `overrides` onto `base` key by key (objects merge, everything else replaces);
// unknown keys or wrong types throw InputError with `path_prefix` + the key's path.
void merge_checked(json& base, const json& overrides, const std::string& path_prefix = "");

// Apply one "a.b.c=value" override; value is parsed as JSON, else taken as a string.
void apply_set(json& tree, const std::string& assignment);

// Validate ranges and build the typed config. Throws InputError naming the key.
engine::RunConfig to_run_config(const json& resolved);

// `resolved` with the values a run used where it says "auto" (dt_s, max_time_s), so that the
// config in a result reruns the same run bit for bit.
json with_values_used(json resolved, const engine::RunResult& result);

// Canonical text of a JSON value: sorted keys, shortest round-trip doubles, no spaces.
std::string canonical_dump(const json& value);

// The result JSON of `clogmap run`, with the resolved config embedded.
json result_to_json(const engine::RunResult& result, const json& resolved_config);

// Read a JSON file; a missing file or a syntax error throws InputError naming the file.
json read_json_file(const std::string& path);

// The resolved config of a command line: `path` (empty: built-in defaults) and its --set list.
json resolve_run_file(const std::string& path, const std::vector<std::string>& sets);

// "a number", "an object", ...: for error messages.
const char* json_type_name(const json& value);

}  // namespace clogmap::config
