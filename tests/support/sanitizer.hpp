#pragma once
// Whether this build runs under AddressSanitizer (make test SANITIZE=1, GCC, or the Clang fuzz
// build), whose shadow memory and reports change what a test of memory use can measure.

namespace remora::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool sanitized_build = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool sanitized_build = true;
#else
inline constexpr bool sanitized_build = false;
#endif
#else
inline constexpr bool sanitized_build = false;
#endif

} // namespace remora::testing
