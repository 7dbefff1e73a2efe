/// @file
/// Checks any plan against any formula (LTLf over the one-hot trace of the
/// plan): accepted or not; for a violation, the first step at which the run
/// left the live states, its action and the top-level conjunct that became
/// unsatisfiable; for an incomplete plan, a shortest completion. With an
/// environment, the domain's rules count too.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "selp/automata/dfa.h"
#include "selp/domain/environment.h"
#include "selp/ltl/formula.h"

namespace selp::plan {

struct PlanViolation {
  /// 0-based index of the offending step in the plan.
  int step{0};
  std::string action;
  /// The top-level conjunct that became unsatisfiable (printed), or the
  /// whole formula when only the combination is.
  std::string conjunct;
  /// "constraint" (a conjunct can no longer hold), "combination" (each
  /// conjunct could, not all together), "domain" (with an environment:
  /// no continuation obeys the domain's rules), "domain_rule" (the step
  /// itself breaks them: a room twice in a row, a block moved twice).
  std::string reason;
};

struct CheckResult {
  bool accepted{false};
  std::optional<PlanViolation> violation;
  /// For a plan that is not accepted but can still be: a shortest
  /// continuation that makes it accepted.
  std::optional<std::vector<std::string>> completion;
};

/// Checks `plan` against `formula`. The alphabet is one-hot over the
/// environment's actions when `env` is given, else over `props` (empty:
/// the formula's propositions and the plan's actions). Unknown actions are
/// errors located at /plan/<i>.
[[nodiscard]] Result<CheckResult> CheckPlan(
    ltl::Formula formula, const std::vector<std::string>& plan,
    const domain::Environment* env, std::vector<std::string> props,
    const automata::Budget& budget = {});

}  // namespace selp::plan
