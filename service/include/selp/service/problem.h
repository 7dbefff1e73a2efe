/// @file
/// RFC 9457 problem details for every error the service reports, in the
/// project's shape: {type, title, status, detail, code, reason, request_id,
/// errors: [{pointer, detail, position?}]}. Shared by selpd and the CLI.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"

namespace selp::service {

/// The problem type URI of a reason token: "urn:selp:problem:<reason>".
std::string ProblemType(std::string_view reason);

/// The problem body for `error`. Internal errors get a generic detail: their
/// text is for the log only.
nlohmann::json ProblemJson(const Error& error,
                           std::string_view request_id = "");

}  // namespace selp::service
