#include "config/json_path.hpp"

namespace clogmap::config {

std::vector<std::string> split_path(const std::string& dotted) {
  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    keys.push_back(dotted.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) return keys;
    start = dot + 1;
  }
}

const json* find_path(const json& tree, const std::string& dotted) {
  const json* node = &tree;
  for (const std::string& key : split_path(dotted)) {
    if (key.empty() || !node->is_object()) return nullptr;
    const auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

json* find_path(json& tree, const std::string& dotted) {
  return const_cast<json*>(find_path(static_cast<const json&>(tree), dotted));
}

void set_path(json& tree, const std::string& dotted, json value) {
  json* node = &tree;
  for (const std::string& key : split_path(dotted)) {
    if (!node->is_object()) *node = json::object();
    node = &(*node)[key];
  }
  *node = std::move(value);
}

}  // namespace clogmap::config
