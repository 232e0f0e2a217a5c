// How much slower code runs in this build: a test bounding how long a refusal may take ("refused
// quickly, not after decoding gigabytes") scales its bound by this under AddressSanitizer.
#pragma once

namespace relume::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr double kSlowdown = 10.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr double kSlowdown = 10.0;
#else
inline constexpr double kSlowdown = 1.0;
#endif
#else
inline constexpr double kSlowdown = 1.0;
#endif

}  // namespace relume::test
