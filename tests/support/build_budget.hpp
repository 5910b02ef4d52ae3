// How much of a statistical test this build runs.
//
// The sanitizer pass (scripts/test --sanitize, ASan + UBSan at -O1) runs the
// suite about ten times slower. It is there to find memory errors and
// undefined behaviour, and a few seeds of a statistical test exercise the
// same code paths as thirty; the bars over many seeds (agreement, spread
// against the reported std) are held by the release pass, which runs them
// all. Without this the sanitizer pass took 15 minutes, most of it in four
// seed loops.
#pragma once

namespace contactid::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
#else
inline constexpr bool kSanitizedBuild = false;
#endif

/// `release` in a normal build, `sanitized` under the sanitizers.
template <typename T>
constexpr T for_this_build(T release, T sanitized) {
  return kSanitizedBuild ? sanitized : release;
}

}  // namespace contactid::test
