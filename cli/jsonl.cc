#include "jsonl.h"

#include <iostream>
#include <string>

#include "selp/common/json_request.h"
#include "selp/service/problem.h"

namespace selp::cli {

namespace {

Result<nlohmann::json> Guarded(const Handler& handler,
                               const nlohmann::json& body) {
  try {
    return handler(body);
  } catch (const std::exception& e) {
    // A bug: report it without internals, keep going with the next line.
    std::cerr << "selp: internal error: " << e.what() << "\n";
    return MakeError(ErrorCode::kInternal, "internal", e.what());
  }
}

}  // namespace

int RunJsonl(std::istream& in, std::ostream& out, const Handler& handler) {
  int status = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto body = ParseJsonBody(line);
    auto answer = body ? Guarded(handler, *body) : Unexpected(body.error());
    if (answer) {
      out << DumpJson(*answer) << "\n";
    } else {
      status = 1;
      out << DumpJson({{"error", service::ProblemJson(answer.error())}})
          << "\n";
    }
    out.flush();
  }
  return status;
}

int RunOnce(const nlohmann::json& body, const Handler& handler) {
  auto answer = Guarded(handler, body);
  if (!answer) {
    std::cerr << "selp: " << answer.error().ToString() << "\n";
    for (const Violation& v : answer.error().violations) {
      std::cerr << "  at " << (v.pointer.empty() ? "/" : v.pointer);
      if (v.span) std::cerr << " (offset " << v.span->begin << ")";
      std::cerr << ": " << v.detail << "\n";
    }
    return 2;
  }
  std::cout << DumpJson(*answer, 2) << "\n";
  return 0;
}

}  // namespace selp::cli
