// Keys that have no effect under the modes a run config chooses: a lognormal's sigma under a
// uniform distribution, a reference speed when nothing derives gamma_n from it, ... Setting
// one is bad input (the run would silently not do what the config says). A key at its
// default is accepted, so that a result's fully resolved config reruns as it is.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config.hpp"

namespace clogmap::config {

struct InertKey {
  std::string key;   // dotted path
  std::string mode;  // what makes it inert, e.g. "damping.mode=restitution"
  // The plain (non-mode) keys whose values make it inert, where those are not mode keys: a
  // sweep axis over one of them decides per task.
  std::vector<std::string> causes = {};
};

// The keys whose values choose the modes above (a grid axis over one may make a base key matter).
bool is_mode_key(const std::string& dotted);

// The keys of `resolved` (whose typed form is `typed`) that its modes leave without effect.
std::vector<InertKey> inert_keys(const engine::RunConfig& typed, const nlohmann::json& resolved);

// Throws InputError naming the first inert key whose value differs from `defaults` (the
// built-in defaults of the config's preset), and the mode that makes it inert; keys with a
// cause in `set_per_task` are skipped.
void refuse_inert_keys(const engine::RunConfig& typed, const nlohmann::json& resolved, const nlohmann::json& defaults,
                       const std::vector<std::string>& set_per_task = {});

}  // namespace clogmap::config
