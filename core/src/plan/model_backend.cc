#include "selp/plan/model_backend.h"

namespace selp::plan {
namespace {

tl::unexpected<Error> Unsupported(const std::string& backend,
                                  const char* call) {
  return MakeError(ErrorCode::kFailedPrecondition, "backend.unsupported",
                   "model backend '" + backend + "' does not support " + call);
}

}  // namespace

BackendInfo ModelBackend::info() const { return {"embedded", {}}; }

Result<void> ModelBackend::Prepare(const StopToken&) { return {}; }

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
  // Each candidate as the line it would be: " <id>\n" after the prompt's
  // "(or DONE):". The space is the word boundary a tokenizer expects after
  // ':', and the newline ends the line, so no id is scored as a prefix of
  // another ("lab" vs "lab_2").
  std::vector<std::string> lines;
  lines.reserve(query.continuations.size());
  for (const std::string& c : query.continuations)
    lines.push_back(" " + c + "\n");
  return Score(query.prompt, lines, options);
}

}  // namespace selp::plan
