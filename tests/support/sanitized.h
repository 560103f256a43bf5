#pragma once
// Whether the tests were built with a sanitizer (tests/CMakeLists.txt defines
// SMC_TEST_SANITIZED for the whole build then). Under AddressSanitizer + UBSan, with Eigen's
// bounds checks, every simulated step costs ten to twenty times more; the heaviest tests check
// the same property there on fewer or shorter runs.

namespace smc::test {

#ifdef SMC_TEST_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace smc::test
