// Whether this test binary is a slow build (sanitizers or no optimisation,
// e.g. scripts/test.sh --sanitize). Data-heavy tests then run on a
// deterministic sample; the optimised build runs them in full.
#pragma once

namespace selp::testing {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || \
    !defined(NDEBUG)
inline constexpr bool kSlowBuild = true;
#else
inline constexpr bool kSlowBuild = false;
#endif

}  // namespace selp::testing
