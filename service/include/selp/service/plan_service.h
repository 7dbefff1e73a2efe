/// @file
/// `/plan` and `/check` as JSON-in, JSON-out functions, shared by selpd and
/// `selp plan|check --jsonl` (schemas/README.md).
#pragma once

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/plan/model_backend.h"
#include "selp/service/backend_registry.h"
#include "selp/service/ltl_service.h"

namespace selp::service {

struct PlanLimits {
  LtlLimits ltl{};
  int max_steps_limit{1000};
};

/// {env, formula? | task? + constraints?, main_formula?, planner?, backend?,
///  translation_backend?, seed?, temperature?, max_steps?, mask_mode?,
///  semantics?: "ltlf" | "cosafe"} -> {plan, formula, main_formula, verdict:
///  {safe, complete, reason}, automaton: {states, transitions}, decoding:
///  {steps, masked, model_calls, stop_reason}, estimated_execution_steps,
///  timing_ms, seed, planner, backend, semantics, translation?}. Under "cosafe"
///  the plan is a good prefix (every infinite continuation satisfies the
///  formula); the formulas must be syntactically co-safe (else plan.not_cosafe)
///  and are answered in their LTL negation normal form, which is what is
///  planned and checked. `task` and `constraints` are translated (each with its
///  own vote) by `translation_backend` if given, else by `backend` when it can
///  sample text, else by the embedded translator; `translation.backend`
///  names the one used and `translation.model_calls` counts its calls.
[[nodiscard]] Result<nlohmann::json> PlanJson(const nlohmann::json& body,
                                              const BackendRegistry& backends,
                                              const PlanLimits& limits,
                                              const StopToken& stop = {});

/// {formula, plan, env? | props?} -> {accepted, violation?: {step, action,
/// conjunct, reason}, completion?}
[[nodiscard]] Result<nlohmann::json> CheckJson(const nlohmann::json& body,
                                               const PlanLimits& limits);

}  // namespace selp::service
