// The built-in planners as strategies (docs/plan.md, "The planners") and
// the planner registry.
#include <algorithm>
#include <mutex>

#include "selp/plan/planner.h"

namespace selp::plan {
namespace {

constexpr int kDone = -1;

// DONE is allowed in accepting states only.
bool DoneAllowed(PlanningProblem& problem, automata::State q) {
  return problem.automaton().IsAccepting(q);
}

// The mask: DONE in accepting states only, an action when `live` says the
// specification stays satisfiable after it.
template <typename Live>
Result<void> AllowLive(PlanningProblem& problem, automata::State q,
                       const std::vector<int>& candidates,
                       std::vector<bool>& allowed, Live live) {
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const int c = candidates[i];
    if (c == kDone) {
      allowed[i] = DoneAllowed(problem, q);
      continue;
    }
    Result<bool> ok = live(problem.automaton().Step(q, c), c);
    if (!ok) return Unexpected(ok.error());
    allowed[i] = *ok;
  }
  return {};
}

// Sample without the mask; a rejected proposal is banned and the model
// asked again (selp/resample: for free from the same scores; reprompt: a
// new call per try, at most PlanOptions::reprompt_tries).
Result<std::optional<std::size_t>> BanAndResample(DecodeChoice& step,
                                                  bool reprompt) {
  const PlanOptions& options = step.context.options;
  std::vector<bool> open(step.query.candidates.size(), true);
  int tries = 0;
  while (true) {
    const std::size_t choice = ModelGuidedPlanner::Pick(
        step.scores, open, options.temperature, step.rng);
    if (step.allowed[choice]) return choice;
    open[choice] = false;
    ++step.out.masked;
    if (!reprompt) continue;
    if (++tries >= options.reprompt_tries) {
      step.out.stop_reason = "reprompt_exhausted";
      return std::nullopt;
    }
    step.query.prompt = RenderPlanPrompt(step.context.problem, step.out.plan) +
                        "\n(The proposal '" + step.query.continuations[choice] +
                        "' violates the constraints; propose another.)";
    auto scores =
        ModelGuidedPlanner::Score(*step.context.model, step.query, step.call);
    if (!scores) return Unexpected(scores.error());
    step.scores = std::move(*scores);
    ++step.out.model_calls;
  }
}

// selp: the model's distribution restricted to the actions after which the
// specification stays satisfiable given the domain (exact renormalisation),
// or SELP's sample-ban-resample (MaskMode::kResample); wandering plans are
// completed by search.
class SelpPlanner final : public ModelGuidedPlanner {
 public:
  std::string_view name() const override { return "selp"; }

 protected:
  Result<void> Allow(PlanningProblem& problem, automata::State q, DomainState d,
                     const std::vector<int>& candidates,
                     std::vector<bool>& allowed) const override {
    return AllowLive(problem, q, candidates, allowed,
                     [&](automata::State next, int c) {
                       return problem.LiveGivenDomain(next, problem.Next(d, c));
                     });
  }
  Result<std::optional<std::size_t>> Choose(DecodeChoice& step) const override {
    if (step.context.options.mask_mode != MaskMode::kMask) {
      return BanAndResample(step, false);
    }
    step.out.masked += static_cast<int>(
        std::count(step.allowed.begin(), step.allowed.end(), false));
    return Pick(step.scores, step.allowed, step.context.options.temperature,
                step.rng);
  }
  bool completes_wandering() const override { return true; }
};

// unconstrained: the same model and prompt, no mask at all.
class UnconstrainedPlanner final : public ModelGuidedPlanner {
 public:
  std::string_view name() const override { return "unconstrained"; }

 protected:
  Result<void> Allow(PlanningProblem&, automata::State, DomainState,
                     const std::vector<int>&,
                     std::vector<bool>&) const override {
    return {};
  }
  Result<std::optional<std::size_t>> Choose(DecodeChoice& step) const override {
    return Pick(step.scores, step.allowed, step.context.options.temperature,
                step.rng);
  }
};

// reprompt (Safety-Chip style): a proposal that makes the constraints
// unsatisfiable (the domain's rules aside) is rejected and the model asked
// again, at most reprompt_tries times per step.
class RepromptPlanner final : public ModelGuidedPlanner {
 public:
  std::string_view name() const override { return "reprompt"; }

 protected:
  Result<void> Allow(PlanningProblem& problem, automata::State q, DomainState,
                     const std::vector<int>& candidates,
                     std::vector<bool>& allowed) const override {
    return AllowLive(
        problem, q, candidates, allowed,
        [&](automata::State next, int) { return problem.Live(next); });
  }
  Result<std::optional<std::size_t>> Choose(DecodeChoice& step) const override {
    return BanAndResample(step, true);
  }
};

// bfs / optimal: A* over automaton x domain, by steps or by the estimated
// execution cost.
class SearchPlanner final : public Planner {
 public:
  explicit SearchPlanner(bool by_cost) : by_cost_(by_cost) {}
  std::string_view name() const override {
    return by_cost_ ? "optimal" : "bfs";
  }
  bool needs_model() const override { return false; }
  Result<PlanOutcome> Plan(const PlanRequestContext& context) const override {
    PlanningProblem& problem = context.problem;
    return SearchPlan(problem, problem.automaton().initial(),
                      problem.InitialDomainState(),
                      by_cost_ ? &context.cost : nullptr,
                      context.options.search_nodes, context.stop);
  }

 private:
  bool by_cost_;
};

// Built-ins first, plug-ins in registration order; entries are never
// removed, so Planner pointers and names stay valid.
class Registry {
 public:
  Registry() {
    planners_.push_back(std::make_unique<SelpPlanner>());
    planners_.push_back(std::make_unique<UnconstrainedPlanner>());
    planners_.push_back(std::make_unique<RepromptPlanner>());
    planners_.push_back(std::make_unique<SearchPlanner>(false));
    planners_.push_back(std::make_unique<SearchPlanner>(true));
  }
  static Registry& Get() {
    static Registry registry;
    return registry;
  }
  Result<void> Add(std::unique_ptr<const Planner> planner) {
    const std::string_view name = planner ? planner->name() : "";
    bool valid = !name.empty();
    for (char c : name) valid = valid && (c == '_' || (c >= 'a' && c <= 'z'));
    if (!valid) {
      return MakeError(
          ErrorCode::kInvalidArgument, "planning.invalid_planner_name",
          "a planner's name must be [a-z_]+, not '" + std::string(name) + "'");
    }
    std::lock_guard lock(mutex_);
    for (const auto& p : planners_) {
      if (p->name() == name) {
        return MakeError(ErrorCode::kInvalidArgument,
                         "planning.duplicate_planner",
                         "a planner called '" + std::string(name) +
                             "' is registered already");
      }
    }
    planners_.push_back(std::move(planner));
    return {};
  }
  const Planner* Find(std::string_view name) {
    std::lock_guard lock(mutex_);
    for (const auto& p : planners_) {
      if (p->name() == name) return p.get();
    }
    return nullptr;
  }
  std::vector<std::string> Names() {
    std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& p : planners_) out.emplace_back(p->name());
    return out;
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<const Planner>> planners_;
};

}  // namespace

Result<void> RegisterPlanner(std::unique_ptr<const Planner> planner) {
  return Registry::Get().Add(std::move(planner));
}

const Planner* FindPlanner(std::string_view name) {
  return Registry::Get().Find(name);
}

std::vector<std::string> PlannerNames() { return Registry::Get().Names(); }

}  // namespace selp::plan
