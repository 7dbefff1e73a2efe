/// @file
/// Strict reading of JSON request bodies: every field is checked for type,
/// unknown fields are errors, and each problem is located by a JSON Pointer.
/// Shared by the CLI's --jsonl modes and the daemon, so both accept and
/// reject exactly the same bodies.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/common/stop_token.h"

namespace selp {

/// Parses a request body; malformed JSON is an error located by byte. A
/// parse still running when `stop` stops fails with its error
/// (request.deadline_exceeded or request.cancelled).
[[nodiscard]] Result<nlohmann::json> ParseJsonBody(std::string_view text,
                                                   std::size_t max_depth = 64,
                                                   const StopToken& stop = {});

/// Most violations one error lists; ObjectReader::Finish counts the rest in
/// the message ("and N more").
inline constexpr std::size_t kMaxViolations = 100;

/// Reads the members of one JSON object. Collects every violation; `Finish`
/// reports unknown members and returns all problems as one error.
class ObjectReader {
 public:
  /// `pointer` is the JSON Pointer of `value` in the request ("" = root).
  ObjectReader(const nlohmann::json& value, std::string pointer = "");

  std::optional<std::string> String(std::string_view key, bool required);
  std::optional<bool> Bool(std::string_view key);
  std::optional<std::int64_t> Integer(std::string_view key, std::int64_t min,
                                      std::int64_t max);
  std::optional<double> Number(std::string_view key, double min, double max);
  std::optional<std::vector<std::string>> StringArray(std::string_view key,
                                                      bool required);
  /// The raw member (for nested objects), marked as known.
  const nlohmann::json* Raw(std::string_view key, bool required);

  /// Adds a violation found by the caller.
  void Fail(std::string_view key, std::string detail);
  /// Unknown members become violations; returns the combined error, if any.
  [[nodiscard]] Result<void> Finish();
  [[nodiscard]] const std::string& pointer() const { return pointer_; }

 private:
  const nlohmann::json* Find(std::string_view key, bool required);

  const nlohmann::json& value_;
  std::string pointer_;
  std::vector<std::string> known_;
  std::vector<Violation> violations_;
  bool is_object_;
};

/// JSON Pointer escaping of one reference token (~ and /).
std::string PointerToken(std::string_view key);

}  // namespace selp
