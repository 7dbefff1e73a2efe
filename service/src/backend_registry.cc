#include "selp/service/backend_registry.h"

#include "selp/plan/embedded_planner.h"

namespace selp::service {

BackendRegistry BackendRegistry::WithEmbedded() {
  BackendRegistry registry;
  registry.Add("embedded", std::make_shared<plan::EmbeddedPlanner>(
                               plan::ShippedPlannerWeights()));
  registry.Add("embedded_untrained", std::make_shared<plan::EmbeddedPlanner>(
                                         plan::PlannerWeights::Untrained()));
  return registry;
}

void BackendRegistry::Add(std::string name,
                          std::shared_ptr<plan::ModelBackend> backend) {
  backends_.emplace_back(std::move(name), std::move(backend));
}

Result<std::shared_ptr<plan::ModelBackend>> BackendRegistry::Find(
    const std::string& name) const {
  for (const auto& [n, b] : backends_) {
    if (n == name) return b;
  }
  std::string known;
  for (const auto& [n, b] : backends_) known += (known.empty() ? "" : ", ") + n;
  return MakeError(ErrorCode::kInvalidArgument, "backend.unknown",
                   "unknown backend '" + name + "' (configured: " + known + ")",
                   {Violation{"/backend", "unknown backend", std::nullopt}});
}

std::vector<std::string> BackendRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [n, b] : backends_) out.push_back(n);
  return out;
}

}  // namespace selp::service
