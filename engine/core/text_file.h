// Reading a whole text file for a format parser, with a size bound (a hostile or mistaken input cannot
// make a parser hold gigabytes).
#pragma once

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "engine/core/limits.h"
#include "relume/error.h"

namespace relume {

enum class TextFileStatus { ok, missing, not_a_file, too_large, unreadable };

struct TextFile {
  TextFileStatus status = TextFileStatus::missing;
  std::string text;
};

inline TextFile load_text_file(const std::filesystem::path& file, uint64_t max_bytes = current_limits().text_file_bytes) {
  std::error_code ec;
  // Only regular files: a folder has no text, and a FIFO or device would block or never end.
  if (!std::filesystem::exists(file, ec)) return {TextFileStatus::missing, {}};
  if (!std::filesystem::is_regular_file(file, ec)) return {TextFileStatus::not_a_file, {}};
  if (std::filesystem::file_size(file, ec) > max_bytes) return {TextFileStatus::too_large, {}};
  std::ifstream in(file, std::ios::binary);
  if (!in) return {TextFileStatus::unreadable, {}};
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return {TextFileStatus::unreadable, {}};
  return {TextFileStatus::ok, std::move(text)};
}

// For probes that only ask "is this one of ours?": the text, or nothing.
inline std::optional<std::string> try_read_text_file(const std::filesystem::path& file) {
  TextFile f = load_text_file(file);
  return f.status == TextFileStatus::ok ? std::optional<std::string>(std::move(f.text)) : std::nullopt;
}

// For a format's reader: a missing or oversized file is the user's input, reported as the format's
// error (built from file, field "(file)", problem); one that exists but cannot be read is I/O.
template <typename FormatError>
std::string read_text_file(const std::filesystem::path& file, uint64_t max_bytes = current_limits().text_file_bytes) {
  TextFile f = load_text_file(file, max_bytes);
  switch (f.status) {
    case TextFileStatus::ok: return std::move(f.text);
    case TextFileStatus::missing: throw FormatError(file, "(file)", "cannot be opened");
    case TextFileStatus::not_a_file:
      throw FormatError(file, "(file)", "is not a regular file (a folder, FIFO or device)");
    case TextFileStatus::too_large:
      throw FormatError(file, "(file)", "is larger than " + std::to_string(max_bytes) + " bytes, " +
                                            limit_hint("text_file_bytes", max_bytes));
    case TextFileStatus::unreadable: break;
  }
  throw Error(ErrorKind::io, file.string() + ": cannot be read: " + std::strerror(errno));
}

}  // namespace relume
