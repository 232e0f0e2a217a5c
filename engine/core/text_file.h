// Reading a whole text file for a format parser, with a size bound (a hostile or mistaken input cannot
// make a parser hold gigabytes). The caller turns a failure into its format's error, naming the file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

namespace relume {

inline constexpr size_t kMaxTextFileBytes = size_t(64) << 20;  // far beyond any scene or sprite description

enum class TextFileProblem { cannot_open, too_large };

struct TextFile {
  std::optional<std::string> text;
  TextFileProblem problem = TextFileProblem::cannot_open;
  // "cannot be opened" or "is larger than 64 MiB", for the caller's error message.
  std::string describe() const {
    return problem == TextFileProblem::too_large ? "is larger than " + std::to_string(kMaxTextFileBytes >> 20) + " MiB"
                                                 : "cannot be opened";
  }
};

inline TextFile read_text_file(const std::filesystem::path& file, size_t max_bytes = kMaxTextFileBytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return {std::nullopt, TextFileProblem::cannot_open};
  if (std::filesystem::file_size(file, ec) > max_bytes) return {std::nullopt, TextFileProblem::too_large};
  std::ifstream in(file, std::ios::binary);
  if (!in) return {std::nullopt, TextFileProblem::cannot_open};
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return {std::nullopt, TextFileProblem::cannot_open};
  return {std::move(text), TextFileProblem::cannot_open};
}

}  // namespace relume
