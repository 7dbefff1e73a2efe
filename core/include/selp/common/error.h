/// @file
/// The project-wide error value and `Result<T>`. Expected failures (bad
/// input, budgets, deadlines, unreachable backends) are values of this type;
/// programmer errors are exceptions (see check.h). Depends on nothing but
/// tl::expected.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <tl/expected.hpp>

namespace selp {

/// Canonical error codes, with the names and meanings of absl / google.rpc.
enum class ErrorCode {
  kOk = 0,
  kCancelled,
  kInvalidArgument,
  kDeadlineExceeded,
  kNotFound,
  kResourceExhausted,
  kFailedPrecondition,
  kOutOfRange,
  kUnimplemented,
  kInternal,
  kUnavailable,
};

/// The google.rpc name of `code`, e.g. "INVALID_ARGUMENT".
std::string_view ErrorCodeName(ErrorCode code);

/// The HTTP status that google.rpc's code.proto maps `code` to.
int HttpStatusFor(ErrorCode code);

/// A byte range inside an input string (e.g. a formula), [begin, end).
struct Span {
  std::size_t begin{0};
  std::size_t end{0};
  friend bool operator==(const Span&, const Span&) = default;
};

/// One located problem: where (an RFC 6901 JSON Pointer into the request)
/// and what, optionally with the range inside the string it points at.
struct Violation {
  std::string pointer;
  std::string detail;
  std::optional<Span> span;
};

/// An expected failure. `reason` is a stable dotted token that clients
/// branch on (e.g. "ltl.parse.unexpected_token"); `message` is for people.
struct Error {
  ErrorCode code{ErrorCode::kInternal};
  std::string message;
  std::string reason;
  std::vector<Violation> violations;

  /// Returns a copy whose violations' pointers are prefixed with `prefix`
  /// (or set to it when empty), for errors raised deep inside a request.
  [[nodiscard]] Error WithPointer(std::string_view prefix) const;

  /// "reason: message", for logs and command-line tools.
  [[nodiscard]] std::string ToString() const;
};

template <class T>
using Result = tl::expected<T, Error>;

/// Builds an unexpected Error, e.g.
/// `return MakeError(ErrorCode::kInvalidArgument, "ltl.parse.empty", "...")`.
[[nodiscard]] tl::unexpected<Error> MakeError(ErrorCode code,
                                              std::string reason,
                                              std::string message,
                                              std::vector<Violation> v = {});

inline tl::unexpected<Error> Unexpected(Error error) {
  return tl::unexpected<Error>(std::move(error));
}

}  // namespace selp
