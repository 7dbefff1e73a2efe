/// @file
/// `/plan` and `/check` as JSON-in, JSON-out functions, shared by selpd and
/// `selp plan|check --jsonl` (DESIGN §4).
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/plan/model_backend.h"
#include "selp/service/ltl_service.h"

namespace selp::service {

/// Named model backends a request may pick with `backend`.
/// Thread safety: filled at start-up, read-only afterwards.
class BackendRegistry {
 public:
  /// The embedded backends: "embedded" (trained weights, the default) and
  /// "embedded_untrained" (the without-fine-tuning ablation).
  static BackendRegistry WithEmbedded();
  void Add(std::string name, std::shared_ptr<plan::ModelBackend> backend);
  /// The backend called `name`, or backend.unknown (pointer /backend).
  [[nodiscard]] Result<std::shared_ptr<plan::ModelBackend>> Find(
      const std::string& name) const;
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  std::vector<std::pair<std::string, std::shared_ptr<plan::ModelBackend>>>
      backends_;
};

struct PlanLimits {
  LtlLimits ltl{};
  int max_steps_limit{1000};
};

/// {env, formula, main_formula?, planner?, backend?, seed?, temperature?,
///  max_steps?, mask_mode?} -> {plan, formula, main_formula, verdict: {safe,
///  complete, reason}, automaton: {states, transitions}, decoding: {steps,
///  masked, model_calls, stop_reason}, estimated_execution_steps, timing_ms,
///  seed, planner, backend}
[[nodiscard]] Result<nlohmann::json> PlanJson(const nlohmann::json& body,
                                              const BackendRegistry& backends,
                                              const PlanLimits& limits,
                                              const StopToken& stop = {});

/// {formula, plan, env? | props?} -> {accepted, violation?: {step, action,
/// conjunct, reason}, completion?}
[[nodiscard]] Result<nlohmann::json> CheckJson(const nlohmann::json& body,
                                               const PlanLimits& limits);

}  // namespace selp::service
