#include "selp/service/problem.h"

namespace selp::service {
namespace {

std::string_view TitleFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return "Invalid request";
    case ErrorCode::kFailedPrecondition:
      return "Request cannot be served";
    case ErrorCode::kOutOfRange:
      return "Value out of range";
    case ErrorCode::kNotFound:
      return "Not found";
    case ErrorCode::kResourceExhausted:
      return "Too many requests";
    case ErrorCode::kDeadlineExceeded:
      return "Deadline exceeded";
    case ErrorCode::kCancelled:
      return "Request cancelled";
    case ErrorCode::kUnavailable:
      return "Service unavailable";
    case ErrorCode::kUnimplemented:
      return "Not implemented";
    default:
      return "Internal error";
  }
}

}  // namespace

std::string ProblemType(std::string_view reason) {
  return "urn:selp:problem:" +
         std::string(reason.empty() ? "internal" : reason);
}

nlohmann::json ProblemJson(const Error& error, std::string_view request_id) {
  const bool internal =
      error.code == ErrorCode::kInternal || error.code == ErrorCode::kOk;
  nlohmann::json problem;
  const std::string reason = internal ? "internal" : error.reason;
  problem["type"] = ProblemType(reason);
  problem["title"] = std::string(TitleFor(error.code));
  problem["status"] =
      HttpStatusFor(internal ? ErrorCode::kInternal : error.code);
  problem["detail"] = internal ? "an internal error occurred; the server log "
                                 "has the details under this request id"
                               : error.message;
  problem["code"] =
      std::string(ErrorCodeName(internal ? ErrorCode::kInternal : error.code));
  problem["reason"] = reason;
  if (!request_id.empty()) {
    problem["request_id"] = std::string(request_id);
    problem["instance"] = "urn:selp:request:" + std::string(request_id);
  }
  nlohmann::json errors = nlohmann::json::array();
  if (!internal) {
    for (const Violation& v : error.violations) {
      nlohmann::json entry = {{"pointer", v.pointer}, {"detail", v.detail}};
      if (v.span) {
        entry["position"] = v.span->begin;
        entry["span"] = {{"begin", v.span->begin}, {"end", v.span->end}};
      }
      errors.push_back(std::move(entry));
    }
  }
  problem["errors"] = std::move(errors);
  return problem;
}

}  // namespace selp::service
