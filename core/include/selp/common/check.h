/// @file
/// Checks for programmer errors (Drake style). Expected failures are
/// `Result` values instead (error.h).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace selp::internal {

[[noreturn]] void ThrowCheckFailure(const char* condition, const char* func,
                                    const char* file, int line,
                                    const std::string& values);
[[noreturn]] void AbortDemandFailure(const char* condition, const char* func,
                                     const char* file, int line);

inline void AppendValues(std::ostringstream&) {}
template <class T, class... Rest>
void AppendValues(std::ostringstream& out, const T& value,
                  const Rest&... rest) {
  out << ' ' << value;
  AppendValues(out, rest...);
}

template <class... Values>
std::string FormatValues(const Values&... values) {
  std::ostringstream out;
  AppendValues(out, values...);
  return out.str();
}

}  // namespace selp::internal

/// Throws std::logic_error naming condition, function, file:line and the
/// extra values when `condition` is false. For preconditions callers break.
#define SELP_THROW_UNLESS(condition, ...)               \
  do {                                                  \
    if (!(condition)) {                                 \
      ::selp::internal::ThrowCheckFailure(              \
          #condition, __func__, __FILE__, __LINE__,     \
          ::selp::internal::FormatValues(__VA_ARGS__)); \
    }                                                   \
  } while (false)

/// Aborts the process when an internal invariant does not hold.
#define SELP_DEMAND(condition)                                             \
  do {                                                                     \
    if (!(condition)) {                                                    \
      ::selp::internal::AbortDemandFailure(#condition, __func__, __FILE__, \
                                           __LINE__);                      \
    }                                                                      \
  } while (false)
