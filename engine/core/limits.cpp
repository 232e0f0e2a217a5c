#include "engine/core/limits.h"

#include <charconv>
#include <limits>

#include "relume/error.h"

namespace relume {

namespace {
Limits g_limits;

struct Field {
  const char* name;
  uint64_t Limits::*wide = nullptr;
  uint32_t Limits::*narrow = nullptr;
};
constexpr Field kFields[] = {
    {"image_side", nullptr, &Limits::image_side},
    {"file_bytes", &Limits::file_bytes, nullptr},
    {"text_file_bytes", &Limits::text_file_bytes, nullptr},
    {"triangles", &Limits::triangles, nullptr},
    {"lights", nullptr, &Limits::lights},
    {"objects", nullptr, &Limits::objects},
    {"sprite_pages", nullptr, &Limits::sprite_pages},
};

std::string names() {
  std::string out;
  for (const Field& f : kFields) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
}  // namespace

const Limits& current_limits() { return g_limits; }
void set_current_limits(const Limits& limits) { g_limits = limits; }

Limits parse_limits(std::string_view text, const Limits& base, const std::string& source) {
  Limits out = base;
  while (!text.empty()) {
    const size_t comma = text.find(',');
    const std::string_view entry = trim(text.substr(0, comma));
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
    if (entry.empty()) continue;
    auto bad = [&](const std::string& why) {
      return Error(ErrorKind::usage, source + ": \"" + std::string(entry) + "\": " + why);
    };
    const size_t eq = entry.find('=');
    if (eq == std::string_view::npos) throw bad("expected NAME=VALUE (names: " + names() + ")");
    const std::string_view name = trim(entry.substr(0, eq));
    std::string_view value = trim(entry.substr(eq + 1));
    const Field* field = nullptr;
    for (const Field& f : kFields)
      if (name == f.name) field = &f;
    if (!field) throw bad("no such limit (names: " + names() + ")");
    uint64_t scale = 1;
    if (!value.empty()) {
      switch (value.back()) {
        case 'K': scale = 1ull << 10; break;
        case 'M': scale = 1ull << 20; break;
        case 'G': scale = 1ull << 30; break;
        default: break;
      }
      if (scale != 1) value.remove_suffix(1);
    }
    uint64_t number = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), number);
    if (value.empty() || ec != std::errc() || end != value.data() + value.size())
      throw bad("the value must be a whole number, optionally with K, M or G");
    if (number > std::numeric_limits<uint64_t>::max() / scale) throw bad("the value is too large");
    number *= scale;
    if (number == 0) throw bad("a limit must be at least 1");
    if (field->narrow) {
      if (number > std::numeric_limits<uint32_t>::max()) throw bad("the value must be below 2^32");
      out.*(field->narrow) = uint32_t(number);
    } else {
      out.*(field->wide) = number;
    }
  }
  return out;
}

std::string to_string(const Limits& limits) {
  std::string out;
  for (const Field& f : kFields) {
    const uint64_t value = f.narrow ? uint64_t(limits.*(f.narrow)) : limits.*(f.wide);
    out += (out.empty() ? "" : ",") + std::string(f.name) + "=" + std::to_string(value);
  }
  return out;
}

std::string limit_hint(std::string_view name, uint64_t value) {
  return "the " + std::string(name) + " limit (" + std::to_string(value) + "; raise it with --limit " +
         std::string(name) + "=N, RELUME_LIMITS or relume::set_limits)";
}

}  // namespace relume
