// Reading a JSON document field by field, where every failure names the file and the JSON path of what
// is missing or malformed (`scene.json: objects[3].position[1]: expected a number`). One reader for
// every Relume JSON format (the scene, sprite.json); `FormatError` is the format's error type, built
// from (file, path, problem).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace relume {

template <typename FormatError>
struct JsonReader {
  using Json = nlohmann::ordered_json;
  const std::filesystem::path& file;

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw FormatError(file, path, problem);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string item(const std::string& path, size_t index) { return path + "[" + std::to_string(index) + "]"; }

  // An object whose keys are all in `allowed` (a typo is an error, not a silently ignored field).
  void object(const Json& j, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!j.is_object()) fail(path, "expected an object");
    for (const auto& entry : j.items())
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return entry.key() == a; }) ==
          allowed.end())
        fail(join(path, entry.key()), "unknown key");
  }
  const Json& at(const Json& j, const char* key, const std::string& path) const {
    if (!j.is_object()) fail(path.empty() ? "(document)" : path, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) fail(join(path, key), "missing");
    return *it;
  }
  const Json* optional(const Json& j, const char* key) const {
    auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
  const Json& array(const Json& j, const char* key, const std::string& path) const {
    const Json& a = at(j, key, path);
    if (!a.is_array()) fail(join(path, key), "expected an array");
    return a;
  }

  double number(const Json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number");
    double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "not a finite number");
    return v;
  }
  double positive(const Json& j, const std::string& path) const {
    double v = number(j, path);
    if (!(v > 0.0)) fail(path, "expected a number > 0");
    return v;
  }
  double non_negative(const Json& j, const std::string& path) const {
    double v = number(j, path);
    if (v < 0.0) fail(path, "expected a number >= 0");
    return v;
  }
  // A whole number in [0, 2^32).
  uint32_t whole(const Json& j, const std::string& path) const {
    if (!j.is_number_unsigned() || j.get<uint64_t>() > std::numeric_limits<uint32_t>::max())
      fail(path, "expected a whole number >= 0");
    return uint32_t(j.get<uint64_t>());
  }
  // An image or window side.
  uint32_t size(const Json& j, const std::string& path) const {
    if (!j.is_number_unsigned() || j.get<uint64_t>() < 1 || j.get<uint64_t>() > 65536)
      fail(path, "expected a whole number in [1, 65536]");
    return uint32_t(j.get<uint64_t>());
  }
  bool boolean(const Json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "expected true or false");
    return j.get<bool>();
  }
  std::string string(const Json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string");
    return j.get<std::string>();
  }
  std::string text(const Json& j, const std::string& path) const {
    if (!j.is_string() || j.get<std::string>().empty()) fail(path, "expected a non-empty string");
    return j.get<std::string>();
  }
  template <size_t N>
  std::array<double, N> numbers(const Json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != N) fail(path, "expected " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = number(j[i], item(path, i));
    return out;
  }
  template <size_t N>
  std::array<uint32_t, N> wholes(const Json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != N) fail(path, "expected " + std::to_string(N) + " whole numbers");
    std::array<uint32_t, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = whole(j[i], item(path, i));
    return out;
  }
  glm::dvec3 vec3(const Json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3) fail(path, "expected [x, y, z]");
    return {number(j[0], item(path, 0)), number(j[1], item(path, 1)), number(j[2], item(path, 2))};
  }
  glm::dvec3 color(const Json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3) fail(path, "expected [r, g, b]");
    glm::dvec3 c{number(j[0], item(path, 0)), number(j[1], item(path, 1)), number(j[2], item(path, 2))};
    if (c.r < 0.0 || c.g < 0.0 || c.b < 0.0) fail(path, "colours are not negative");
    return c;
  }
  glm::dvec3 direction(const Json& j, const std::string& path) const {
    glm::dvec3 d = vec3(j, path);
    if (d.x == 0.0 && d.y == 0.0 && d.z == 0.0) fail(path, "a direction cannot be zero");
    return d;
  }
  // One of `values`, spelled as `name_of(value)` spells it.
  template <typename E, typename NameOf>
  E choice(const Json& j, const std::string& path, std::initializer_list<E> values, NameOf name_of) const {
    std::string name = j.is_string() ? j.get<std::string>() : std::string();
    std::string names;
    for (E v : values) {
      if (name == name_of(v)) return v;
      names += std::string(names.empty() ? "" : ", ") + "\"" + name_of(v) + "\"";
    }
    fail(path, "expected one of " + names);
  }

  // Shorthands for a field of an object: `number(j, "zoom", "view")` reads view.zoom.
  double number(const Json& j, const char* key, const std::string& path) const {
    return number(at(j, key, path), join(path, key));
  }
  uint32_t whole(const Json& j, const char* key, const std::string& path) const {
    return whole(at(j, key, path), join(path, key));
  }
  std::string string(const Json& j, const char* key, const std::string& path) const {
    return string(at(j, key, path), join(path, key));
  }
};

// Nesting no Relume format needs (the deepest, a scene's light keys, is 6 levels): refused before the
// parser builds anything deeper, so a hostile file of 100,000 nested arrays cannot exhaust the stack.
inline constexpr int kMaxJsonDepth = 64;

// Parses a whole document for a format's reader. Everything wrong is the format's error, naming the file
// and where: a syntax error or a number out of double range by the member or element being read and
// the byte offset ("objects[2].position[0]: not JSON: a number outside the range of a double",
// "view.zoom: not JSON: syntax error at byte 118"), nesting deeper than kMaxJsonDepth, and a key that appears twice in one
// object by its JSON path ("objects[2].sprite: appears twice in this object"); the library itself would
// keep the last of two silently, so a file could say two things and mean one.
template <typename FormatError>
nlohmann::ordered_json parse_json_document(const std::string& text, const std::filesystem::path& file) {
  using Json = nlohmann::ordered_json;
  struct Level {
    bool object = false;
    std::string key;  // the member being read (objects)
    size_t count = 0;  // elements started so far (arrays)
    bool member_done = false;  // objects: `key`'s value has been read (the parser is between members)
    std::set<std::string> keys;
  };
  std::vector<Level> levels;
  // The path of the object whose key is being read: every level above the innermost one.
  auto path_of = [&levels]() {
    std::string path;
    for (size_t i = 0; i + 1 < levels.size(); ++i) {
      const Level& l = levels[i];
      if (l.object)
        path += (path.empty() ? "" : ".") + l.key;
      else if (l.count > 0)
        path += "[" + std::to_string(l.count - 1) + "]";
    }
    return path;
  };
  // Where the parser is when it stops: the member or element being read ("" before the first value).
  auto reading = [&levels, &path_of]() {
    if (levels.empty()) return std::string();
    std::string path = path_of();
    const Level& l = levels.back();
    if (l.object) {
      if (l.key.empty() || l.member_done) return path;  // between members: the object itself
      return (path.empty() ? "" : path + ".") + l.key;
    }
    return path + "[" + std::to_string(l.count) + "]";
  };
  // An element of an array is about to start: count it, so the path names it.
  auto element = [&levels]() {
    if (!levels.empty() && !levels.back().object) ++levels.back().count;
  };
  // A value has been read in the innermost level: an object's member is complete.
  auto value_done = [&levels]() {
    if (!levels.empty() && levels.back().object) levels.back().member_done = true;
  };
  Json::parser_callback_t check = [&](int depth, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        if (depth > kMaxJsonDepth)
          throw FormatError(file, "(document)", "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        element();
        levels.push_back({event == Json::parse_event_t::object_start, {}, 0, false, {}});
        break;
      case Json::parse_event_t::key: {
        Level& l = levels.back();
        l.key = parsed.get<std::string>();
        l.member_done = false;
        if (!l.keys.insert(l.key).second) {
          std::string where = path_of();
          throw FormatError(file, where.empty() ? l.key : where + "." + l.key, "appears twice in this object");
        }
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!levels.empty()) levels.pop_back();
        value_done();
        break;
      case Json::parse_event_t::value:
        element();
        value_done();
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, check);
  } catch (const nlohmann::json::parse_error& e) {
    const std::string where = reading();
    throw FormatError(file, where.empty() ? "(document)" : where, "not JSON: syntax error at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::out_of_range&) {  // a number like 1e999: named by the field it was for
    const std::string where = reading();
    throw FormatError(file, where.empty() ? "(document)" : where, "not JSON: a number outside the range of a double");
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file, "(document)", std::string("not JSON (") + e.what() + ")");
  }
}

}  // namespace relume
