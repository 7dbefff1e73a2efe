// Running a JSON handler over stdin lines (--jsonl) or one request.
#pragma once

#include <functional>
#include <iosfwd>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/common/text.h"

namespace selp::cli {

using Handler = std::function<Result<nlohmann::json>(const nlohmann::json&)>;

/// Reads one JSON body per line of `in` (blank lines skipped) and writes one
/// answer per line to `out`, in order: the handler's response, or
/// {"error": problem} for a bad line. Returns 0 if every line succeeded,
/// 1 otherwise.
int RunJsonl(std::istream& in, std::ostream& out, const Handler& handler);

/// Runs `handler` on `body` and pretty-prints the answer; on failure prints
/// the problem to stderr and returns 2.
int RunOnce(const nlohmann::json& body, const Handler& handler);

}  // namespace selp::cli
