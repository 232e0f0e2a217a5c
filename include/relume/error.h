// One error type for everything Relume refuses or fails at, inside the library and through its public
// API (relume/relume.h) alike. The thrower states what kind of failure it
// is; the CLI turns the kind into an exit code in one place (cli/main.cpp), so no caller needs to know
// which library threw. Messages name the file and the field they are about.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace relume {

enum class ErrorKind : uint8_t {
  usage,  // the command line or an API call asks for something impossible (bad option, bad combination)
  input,  // a file the user gave is malformed, or an output the user owns is refused
  gpu,    // the Vulkan driver, the device or the window system failed
  io,     // reading or writing a file failed for reasons outside the data (permissions, disk full)
};

// Visible from the shared library, so a game's `catch (const relume::Error&)` matches what it throws.
class __attribute__((visibility("default"))) Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace relume
