// Dotted key paths ("material.cohesion_N_per_m") into nested JSON objects: the one way the
// run config, --set, the sweep's grid axes and the tests address a key.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace clogmap::config {

using nlohmann::json;

// "a.b.c" -> {"a", "b", "c"}; an empty key (as in "a..b" or ".a") is kept, and finds nothing.
std::vector<std::string> split_path(const std::string& dotted);

// The node at a dotted path, or nullptr where a key is missing or a node on the way is no object.
const json* find_path(const json& tree, const std::string& dotted);
json* find_path(json& tree, const std::string& dotted);

// Sets the node at a dotted path, creating (or replacing non-objects by) objects on the way.
void set_path(json& tree, const std::string& dotted, json value);

}  // namespace clogmap::config
