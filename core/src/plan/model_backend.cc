#include "selp/plan/model_backend.h"

namespace selp::plan {
namespace {

tl::unexpected<Error> Unsupported(const std::string& backend,
                                  const char* call) {
  return MakeError(ErrorCode::kFailedPrecondition, "backend.unsupported",
                   "model backend '" + backend + "' does not support " + call);
}

}  // namespace

Result<std::vector<double>> ModelBackend::Score(const std::string&,
                                                const std::vector<std::string>&,
                                                const CallOptions&) {
  return Unsupported(name(), "scoring");
}

Result<std::size_t> ModelBackend::Choose(const std::string&,
                                         const std::vector<std::string>&,
                                         const CallOptions&) {
  return Unsupported(name(), "constrained choice");
}

Result<std::vector<std::string>> ModelBackend::Sample(const std::string&, int,
                                                      const CallOptions&) {
  return Unsupported(name(), "sampling");
}

Result<std::vector<double>> ModelBackend::ScorePlanStep(
    const PlanStepQuery& query, const CallOptions& options) {
  return Score(query.prompt, query.continuations, options);
}

}  // namespace selp::plan
