// The message a call throws, or "(no error)": for tests that hold a refusal's exact wording.
#pragma once

#include <exception>
#include <string>

namespace relume::test {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace relume::test
