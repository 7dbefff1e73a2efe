#include "selp/common/json_request.h"

#include <algorithm>
#include <cmath>

namespace selp {

std::string PointerToken(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

namespace {

// Thrown from the parser callback to abandon a parse past its deadline.
struct ParseStopped {};

}  // namespace

Result<nlohmann::json> ParseJsonBody(std::string_view text,
                                     std::size_t max_depth,
                                     const StopToken& stop) {
  // Reject deep nesting before parsing: nlohmann's parser recurses.
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        return MakeError(ErrorCode::kInvalidArgument, "request.too_deep",
                         "the JSON body nests deeper than " +
                             std::to_string(max_depth) + " levels (at byte " +
                             std::to_string(i) + ")",
                         {Violation{"", "nesting too deep", Span{i, i + 1}}});
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  try {
    if (!stop.deadline() && !stop.cancelled()) {
      return nlohmann::json::parse(text);
    }
    StopPoller poller(stop, 4096);
    return nlohmann::json::parse(
        text, [&poller](int, nlohmann::json::parse_event_t, nlohmann::json&) {
          if (poller.Tick()) throw ParseStopped{};
          return true;
        });
  } catch (const ParseStopped&) {
    return Unexpected(stop.StopError("request"));
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    return MakeError(
        ErrorCode::kInvalidArgument, "request.malformed_json",
        "the body is not valid JSON (at byte " + std::to_string(byte) + ")",
        {Violation{"", "malformed JSON", Span{byte, byte + 1}}});
  } catch (const nlohmann::json::exception&) {
    // Valid syntax the library cannot represent: a number beyond double
    // range ("1e999"). The library's text names its internals: not sent.
    return MakeError(ErrorCode::kInvalidArgument, "request.malformed_json",
                     "the body holds a number beyond the range of a double",
                     {Violation{"", "number out of range", std::nullopt}});
  }
}

ObjectReader::ObjectReader(const nlohmann::json& value, std::string pointer)
    : value_(value),
      pointer_(std::move(pointer)),
      is_object_(value.is_object()) {
  if (!is_object_) {
    violations_.push_back({pointer_, "must be a JSON object", std::nullopt});
  }
}

const nlohmann::json* ObjectReader::Find(std::string_view key, bool required) {
  known_.emplace_back(key);
  if (!is_object_) return nullptr;
  auto it = value_.find(std::string(key));
  if (it == value_.end()) {
    if (required) Fail(key, "is required");
    return nullptr;
  }
  return &*it;
}

void ObjectReader::Fail(std::string_view key, std::string detail) {
  violations_.push_back(
      {pointer_ + "/" + PointerToken(key), std::move(detail), std::nullopt});
}

std::optional<std::string> ObjectReader::String(std::string_view key,
                                                bool required) {
  const nlohmann::json* v = Find(key, required);
  if (v == nullptr) return std::nullopt;
  if (!v->is_string()) {
    Fail(key, "must be a string");
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<bool> ObjectReader::Bool(std::string_view key) {
  const nlohmann::json* v = Find(key, false);
  if (v == nullptr) return std::nullopt;
  if (!v->is_boolean()) {
    Fail(key, "must be a boolean");
    return std::nullopt;
  }
  return v->get<bool>();
}

std::optional<std::int64_t> ObjectReader::Integer(std::string_view key,
                                                  std::int64_t min,
                                                  std::int64_t max) {
  const nlohmann::json* v = Find(key, false);
  if (v == nullptr) return std::nullopt;
  if (!v->is_number_integer()) {  // (unsigned JSON numbers are integers too)
    Fail(key, "must be an integer");
    return std::nullopt;
  }
  const bool huge = v->is_number_unsigned() &&
                    v->get<std::uint64_t>() > std::uint64_t{INT64_MAX};
  const std::int64_t n = huge ? INT64_MAX : v->get<std::int64_t>();
  if (huge || n < min || n > max) {
    Fail(key, "must be an integer in [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
    return std::nullopt;
  }
  return n;
}

std::optional<double> ObjectReader::Number(std::string_view key, double min,
                                           double max) {
  const nlohmann::json* v = Find(key, false);
  if (v == nullptr) return std::nullopt;
  if (!v->is_number()) {
    Fail(key, "must be a number");
    return std::nullopt;
  }
  const double d = v->get<double>();
  if (!std::isfinite(d) || d < min || d > max) {
    Fail(key, "must be a number in [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
    return std::nullopt;
  }
  return d;
}

std::optional<std::vector<std::string>> ObjectReader::StringArray(
    std::string_view key, bool required) {
  const nlohmann::json* v = Find(key, required);
  if (v == nullptr) return std::nullopt;
  if (!v->is_array()) {
    Fail(key, "must be an array of strings");
    return std::nullopt;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string()) {
      violations_.push_back(
          {pointer_ + "/" + PointerToken(key) + "/" + std::to_string(i),
           "must be a string", std::nullopt});
      return std::nullopt;
    }
    out.push_back((*v)[i].get<std::string>());
  }
  return out;
}

const nlohmann::json* ObjectReader::Raw(std::string_view key, bool required) {
  return Find(key, required);
}

Result<void> ObjectReader::Finish() {
  // Listing every unknown member of a huge body would make the answer
  // bigger than the request: the first kMaxViolations are listed, the rest
  // counted.
  std::size_t unlisted = 0;
  if (is_object_) {
    for (const auto& [key, value] : value_.items()) {
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) {
        continue;
      }
      if (violations_.size() >= kMaxViolations) {
        ++unlisted;
        continue;
      }
      violations_.push_back(
          {pointer_ + "/" + PointerToken(key), "unknown field", std::nullopt});
    }
  }
  if (violations_.empty()) return {};
  if (violations_.size() > kMaxViolations) {
    unlisted += violations_.size() - kMaxViolations;
    violations_.resize(kMaxViolations);
  }
  std::string message;
  for (const Violation& v : violations_) {
    if (!message.empty()) message += "; ";
    message +=
        (v.pointer.empty() ? std::string("body") : v.pointer) + " " + v.detail;
  }
  if (unlisted > 0) {
    message += "; and " + std::to_string(unlisted) + " more";
  }
  return MakeError(ErrorCode::kInvalidArgument, "request.invalid_field",
                   message, violations_);
}

}  // namespace selp
