// The process's current relume::Limits (include/relume/limits.h) and their text form.
#pragma once

#include <string>
#include <string_view>

#include "relume/limits.h"

namespace relume {

const Limits& current_limits();
void set_current_limits(const Limits& limits);

// "name=value,name=value" over `base`: names as the struct's fields, values whole numbers with an
// optional K, M or G (binary) suffix. Errors (usage) name `source` and the entry, and list the names.
Limits parse_limits(std::string_view text, const Limits& base, const std::string& source);
// Every limit with its value, one "name=value" per entry, comma-separated (for messages and --help).
std::string to_string(const Limits& limits);
// "the `name` limit (N; raise it with --limit name=M or relume::set_limits)": what refusals end with.
std::string limit_hint(std::string_view name, uint64_t value);

}  // namespace relume
