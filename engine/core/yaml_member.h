// Reading a member of a YAML mapping for a format's reader. yaml-cpp keeps both entries of a key stated
// twice and returns the first: a file could say two things and mean one, so a repeated key is refused,
// naming its path. Header-only; include it only where yaml-cpp is linked.
#pragma once

#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

namespace relume {

// The value of `key` in `map` (an undefined node when absent or when `map` is not a mapping).
template <typename FormatError>
YAML::Node yaml_member(const YAML::Node& map, const std::string& key, const std::filesystem::path& file,
                       const std::string& path) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node found(YAML::NodeType::Undefined);
  bool seen = false;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar() || entry.first.Scalar() != key) continue;
    if (seen) throw FormatError(file, path.empty() ? key : path + "." + key, "appears twice in this mapping");
    seen = true;
    found = entry.second;
  }
  return found;
}

}  // namespace relume
