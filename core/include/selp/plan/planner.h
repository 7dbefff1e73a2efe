/// @file
/// Planners (docs/plan.md, "The planners"): `selp` (model + automaton-masked
/// decoding), `unconstrained` (the same model, no mask), `reprompt`
/// (Safety-Chip style: propose, check, re-prompt on violation), `bfs`
/// (fewest steps over automaton x domain, no geometry) and `optimal`
/// (least estimated execution time over automaton x domain, exact).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "selp/plan/model_backend.h"
#include "selp/plan/planning_problem.h"

namespace selp::plan {

enum class PlannerKind { kSelp, kUnconstrained, kReprompt, kBfs, kOptimal };

/// "selp", "unconstrained", "reprompt", "bfs", "optimal".
[[nodiscard]] Result<PlannerKind> ParsePlannerKind(std::string_view name);
std::string_view PlannerName(PlannerKind kind);

/// How `selp` applies the automaton: `kMask` renormalises the model's
/// distribution over the allowed actions exactly; `kResample` is SELP's
/// reference behaviour (sample, ban the unsafe action, resample).
enum class MaskMode { kMask, kResample };

struct PlanOptions {
  PlannerKind planner{PlannerKind::kSelp};
  MaskMode mask_mode{MaskMode::kMask};
  std::uint64_t seed{0};
  /// Sampling temperature; 0 picks the most likely allowed action.
  double temperature{0.0};
  /// Most plan steps (DONE not counted); 0: no limit of the caller's.
  int max_steps{0};
  /// `reprompt`: proposals per step before giving up.
  int reprompt_tries{3};
};

/// One model-guided decoding step: the action taken (-1: DONE, as in
/// PlanStepQuery::candidates) and
/// the candidates the automaton ruled out (masked, or proposed and banned).
struct DecodeStep {
  int action{0};
  int candidates{0};
  std::vector<int> masked;
};

struct PlanOutcome {
  std::vector<int> plan;  // action indices
  /// The model-guided steps (search planners have none).
  std::vector<DecodeStep> trace;
  int steps{0};   // decoding steps (DONE included)
  int masked{0};  // candidates removed by the mask (or banned)
  int model_calls{0};
  /// Why planning stopped: "done", "max_steps", "dead_end",
  /// "reprompt_exhausted", "search", or "completed_by_search" (a `selp`
  /// plan that wandered for 2 x actions + 4 steps is finished by the
  /// shortest feasible completion, so that it always terminates).
  std::string stop_reason;
};

/// Plans with the given planner; `cost` estimates execution time. Models
/// see the task's pending goals (PlanningProblem::PendingGoals).
/// Fails with planning.unsatisfiable when no plan of this environment can
/// satisfy the specification (for every planner, so that answers do not
/// depend on the planner's luck), planning.no_model when a model-based
/// planner has no backend, or a backend / budget / deadline error.
[[nodiscard]] Result<PlanOutcome> RunPlanner(PlanningProblem& problem,
                                             ModelBackend* model,
                                             const StepCostFn& cost,
                                             const PlanOptions& options,
                                             const StopToken& stop = {});

/// A shortest (fewest steps) feasible continuation from automaton state `q`
/// and domain state `d` to acceptance (empty if `q` accepts already), or
/// planning.unsatisfiable.
[[nodiscard]] Result<std::vector<int>> ShortestCompletion(
    PlanningProblem& problem, automata::State q, DomainState d,
    const StopToken& stop = {});

/// The SELP-style prompt for the next step of `plan` (for text backends).
std::string RenderPlanPrompt(const PlanningProblem& problem,
                             const std::vector<int>& plan);

}  // namespace selp::plan
