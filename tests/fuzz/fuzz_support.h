// What every harness holds an input to: it is either accepted, or refused with relume::Error naming
// the file it came from. Any other exception, a sanitizer report, a hang or a crash is a finding.
#pragma once

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

#include <unistd.h>

#include <relume/error.h>

namespace relume::fuzz {

// Aborts (which libFuzzer reports with the input) when a refusal does not name its file.
inline void expect_clear_error(const Error& error, std::string_view file_name) {
  std::string_view message = error.what();
  if (message.find(file_name) == std::string_view::npos) {
    std::fprintf(stderr, "refusal does not name the file \"%.*s\": %s\n", int(file_name.size()), file_name.data(),
                 error.what());
    std::abort();
  }
}

inline void expect(bool holds, const char* what) {
  if (!holds) {
    std::fprintf(stderr, "property does not hold: %s\n", what);
    std::abort();
  }
}

// Parses text with `parse(text, file_name)`: what is refused must be refused naming the file
// (nullopt then); what is accepted is returned.
template <typename Parse>
auto accepted(const Parse& parse, const std::string& text, const std::string& file_name)
    -> std::optional<decltype(parse(text, file_name))> {
  try {
    return parse(text, file_name);
  } catch (const Error& error) {
    expect_clear_error(error, file_name);
    return std::nullopt;
  }
}

// What a parser accepted, written back by `write`, parses and writes again to the same text: the
// writer's output is always readable and a fixed point of read + write.
template <typename Parse, typename Write, typename Value>
void expect_round_trip(const Parse& parse, const Write& write, const Value& value) {
  const std::string written = write(value);
  try {
    expect(write(parse(written, "written-back")) == written, "a written-back document reads back to the same text");
  } catch (const Error& error) {
    std::fprintf(stderr, "an accepted document does not read back: %s\n%s\n", error.what(), written.c_str());
    std::abort();
  }
}

// A folder of this process's own under the temporary directory, for harnesses whose parser reads
// files; made on first use and kept (libFuzzer exits through exit(), and the OS cleans /tmp).
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    auto path = std::filesystem::temp_directory_path() / ("relume-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

inline std::filesystem::path write_scratch_file(const std::string& name, const uint8_t* data, size_t size) {
  std::filesystem::path path = scratch_folder() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  out.close();
  expect(bool(out), "the scratch file was written");
  return path;
}

}  // namespace relume::fuzz
