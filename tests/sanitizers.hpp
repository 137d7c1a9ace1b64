// Whether the tests are built with a sanitizer, which changes what a few of
// them can observe: a preloaded library cannot come before the sanitizer's
// runtime, and resident memory holds the allocator's quarantine of freed
// blocks, so it says nothing about what the program keeps.
#pragma once

namespace precon::test {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace precon::test
