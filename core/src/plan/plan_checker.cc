#include "selp/plan/plan_checker.h"

#include <algorithm>

#include "selp/automata/ltlf_to_dfa.h"
#include "selp/ltl/printer.h"
#include "selp/ltl/trace_eval.h"
#include "selp/plan/planner.h"

namespace selp::plan {
namespace {

// A shortest accepting continuation from the live state `q` in the plain
// automaton: follow the distance to acceptance down.
std::vector<std::size_t> Descend(const automata::Dfa& dfa, automata::State q) {
  std::vector<std::size_t> word;
  while (!dfa.IsAccepting(q)) {
    std::size_t best = 0;
    for (std::size_t l = 1; l < dfa.num_letters(); ++l) {
      const int d = dfa.DistanceToAccepting(dfa.Step(q, l));
      const int b = dfa.DistanceToAccepting(dfa.Step(q, best));
      if (d >= 0 && (b < 0 || d < b)) best = l;
    }
    word.push_back(best);
    q = dfa.Step(q, best);
  }
  return word;
}

}  // namespace

Result<CheckResult> CheckPlan(ltl::Formula formula,
                              const std::vector<std::string>& plan,
                              const domain::Environment* env,
                              std::vector<std::string> props,
                              const automata::Budget& budget) {
  if (env != nullptr) {
    props = env->ActionIds();
  } else if (props.empty()) {
    props = ltl::Propositions(formula);
    for (const std::string& a : plan) {
      if (std::find(props.begin(), props.end(), a) == props.end()) {
        props.push_back(a);
      }
    }
  }
  if (props.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "planning.no_actions",
                     "there are no actions to plan with: give an environment "
                     "or a list of propositions",
                     {Violation{"/props", "no actions", std::nullopt}});
  }
  std::vector<std::size_t> word;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    auto it = std::find(props.begin(), props.end(), plan[i]);
    if (it == props.end()) {
      return MakeError(
          ErrorCode::kInvalidArgument, "planning.unknown_action",
          "plan step " + std::to_string(i) + " '" + plan[i] +
              "' is not an action of the " +
              (env != nullptr ? "environment" : "proposition list"),
          {Violation{"/plan/" + std::to_string(i), "unknown action",
                     std::nullopt}});
    }
    word.push_back(static_cast<std::size_t>(it - props.begin()));
  }
  for (const std::string& p : ltl::Propositions(formula)) {
    if (std::find(props.begin(), props.end(), p) == props.end()) {
      return MakeError(
          ErrorCode::kInvalidArgument, "planning.unknown_proposition",
          "the formula mentions '" + p + "', which is not among the actions",
          {Violation{"/formula", "unknown proposition '" + p + "'",
                     std::nullopt}});
    }
  }

  // With an environment, the planning problem's automaton (on the fly
  // for large specifications); without, the whole minimal DFA.
  std::unique_ptr<PlanningProblem> problem;
  std::optional<ProductAutomaton> own;
  std::shared_ptr<const automata::Dfa> own_dfa;
  if (env != nullptr) {
    auto made = PlanningProblem::Create(*env, formula, budget);
    if (!made) return Unexpected(made.error());
    problem = std::move(*made);
  } else {
    auto alphabet = automata::Alphabet::OneHot(props);
    if (!alphabet) return Unexpected(alphabet.error());
    auto built = automata::LtlfToDfa(formula, *alphabet, budget);
    if (!built) return Unexpected(built.error());
    own_dfa = std::make_shared<const automata::Dfa>(std::move(*built));
    own.emplace(std::vector<ProductAutomaton::Component>{own_dfa},
                std::vector<std::vector<int>>{{}});
  }
  ProductAutomaton& automaton = problem ? problem->automaton() : *own;
  // Live by the constraints alone (the domain's rules aside)?
  auto live_plain = [&](automata::State q) -> Result<bool> {
    return problem ? problem->Live(q) : Result<bool>(automaton.MaybeLive(q));
  };

  CheckResult result;
  automata::State q = automaton.initial();
  DomainState d = 0;
  if (word.empty()) {
    // No step to blame: a formula no plan can satisfy is an error.
    auto live = live_plain(q);
    if (!live) return Unexpected(live.error());
    if (*live && problem) {
      live = problem->LiveGivenDomain(q, d);
      if (!live) return Unexpected(live.error());
    }
    if (!*live) {
      return MakeError(ErrorCode::kInvalidArgument, "planning.unsatisfiable",
                       "no plan " +
                           std::string(problem ? "in this environment " : "") +
                           "can satisfy the formula",
                       {Violation{"/formula", "unsatisfiable", std::nullopt}});
    }
  }
  for (std::size_t i = 0; i < word.size() && !result.violation; ++i) {
    const int action = static_cast<int>(word[i]);
    if (problem && !problem->Feasible(d, action)) {
      result.violation =
          PlanViolation{static_cast<int>(i), plan[i], "", "domain_rule"};
      break;
    }
    q = automaton.Step(q, action);
    if (problem) d = problem->Next(d, action);
    auto plain = live_plain(q);
    if (!plain) return Unexpected(plain.error());
    bool live = *plain;
    std::string reason = "constraint";
    if (live && problem) {
      auto given = problem->LiveGivenDomain(q, d);
      if (!given) return Unexpected(given.error());
      if (!*given) {
        live = false;
        reason = "domain";
      }
    }
    if (live) continue;
    // Which top-level conjunct can no longer hold after this prefix?
    PlanViolation v{static_cast<int>(i), plan[i], ltl::ToString(formula),
                    reason};
    if (reason == "constraint") {
      v.reason = "combination";
      for (ltl::Formula c : ltl::TopLevelConjuncts(formula)) {
        auto cd =
            automata::LtlfToDfa(c, automaton.component(0).alphabet(), budget);
        if (!cd) return Unexpected(cd.error());
        automata::State s = cd->initial();
        for (std::size_t j = 0; j <= i; ++j) s = cd->Step(s, word[j]);
        if (!cd->IsLive(s)) {
          v.conjunct = ltl::ToString(c);
          v.reason = "constraint";
          break;
        }
      }
    }
    result.violation = v;
  }
  result.accepted =
      !result.violation && !word.empty() && automaton.IsAccepting(q);

  // The automaton and the direct evaluator of the LTLf definition must
  // agree: a plan we call safe must be safe.
  if (!result.violation && !word.empty()) {
    ltl::NamedTrace trace;
    for (const std::string& a : plan) trace.push_back({a});
    if (ltl::HoldsLtlf(formula, trace) != automaton.IsAccepting(q)) {
      return MakeError(ErrorCode::kInternal, "internal",
                       "automaton and evaluator disagree on a plan");
    }
  }
  if (!result.accepted && !result.violation) {
    std::vector<std::string> completion;
    if (problem) {
      auto rest = ShortestCompletion(*problem, q, d, budget.stop);
      if (!rest) return Unexpected(rest.error());
      for (int a : *rest) completion.push_back(props[a]);
    } else {
      for (std::size_t l : Descend(*own_dfa, automaton.ComponentState(q, 0))) {
        completion.push_back(props[l]);
      }
    }
    result.completion = std::move(completion);
  }
  return result;
}

}  // namespace selp::plan
