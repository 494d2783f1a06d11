#pragma once
// Item counts for the two-thread stress tests: millions in Release, fewer (still hundreds of
// thousands) under ThreadSanitizer, which slows atomics by one to two orders of magnitude.
#include <cstdint>

namespace aerobat::middleware::test {

#if defined(__SANITIZE_THREAD__)
inline constexpr bool kUnderTsan = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
inline constexpr bool kUnderTsan = true;
#else
inline constexpr bool kUnderTsan = false;
#endif
#else
inline constexpr bool kUnderTsan = false;
#endif

/// `release_count` normally, `tsan_count` under TSan.
constexpr std::uint64_t stressCount(std::uint64_t release_count, std::uint64_t tsan_count) {
  return kUnderTsan ? tsan_count : release_count;
}

}  // namespace aerobat::middleware::test
