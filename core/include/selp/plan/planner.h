/// @file
/// Planners (docs/plan.md, "The planners"): `selp` (model + automaton-masked
/// decoding), `unconstrained` (the same model, no mask), `reprompt`
/// (Safety-Chip style: propose, check, re-prompt on violation), `bfs`
/// (fewest steps over automaton x domain, no geometry) and `optimal`
/// (least estimated execution time over automaton x domain, exact).
///
/// Each planner is a strategy (a Planner subclass, OMPL's way) made by name
/// from one registry (RegisterPlanner, FindPlanner, PlannerNames); the
/// model-guided ones share one decode loop (ModelGuidedPlanner) and differ
/// in their mask (Allow), their choice (Choose) and their stopping
/// (completes_wandering). RunPlanner looks the planner up by name.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "selp/plan/model_backend.h"
#include "selp/plan/planning_problem.h"

namespace selp::plan {

/// Names a registered planner: a small value that compares by name. The
/// name must outlive the value: a literal, or the registry's
/// (ParsePlannerKind).
class PlannerKind {
 public:
  constexpr PlannerKind() = default;  // "selp"
  constexpr explicit PlannerKind(std::string_view name) : name_(name) {}
  static const PlannerKind kSelp;
  static const PlannerKind kUnconstrained;
  static const PlannerKind kReprompt;
  static const PlannerKind kBfs;
  static const PlannerKind kOptimal;

  [[nodiscard]] constexpr std::string_view name() const { return name_; }
  friend constexpr bool operator==(PlannerKind a, PlannerKind b) {
    return a.name_ == b.name_;
  }
  friend constexpr bool operator!=(PlannerKind a, PlannerKind b) {
    return !(a == b);
  }

 private:
  std::string_view name_{"selp"};
};
inline constexpr PlannerKind PlannerKind::kSelp{"selp"};
inline constexpr PlannerKind PlannerKind::kUnconstrained{"unconstrained"};
inline constexpr PlannerKind PlannerKind::kReprompt{"reprompt"};
inline constexpr PlannerKind PlannerKind::kBfs{"bfs"};
inline constexpr PlannerKind PlannerKind::kOptimal{"optimal"};

/// A registered planner's kind, or planning.unknown_planner (at /planner)
/// naming the registered ones.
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
  /// `bfs`, `optimal` (and completing a wandering `selp` plan): most search
  /// nodes before answering the goal-directed completion with a `gap`.
  std::size_t search_nodes{200'000};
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
  /// shortest feasible completion, so that it always terminates), or
  /// "search_budget" (`bfs` / `optimal` ran out of search nodes: the plan
  /// is a feasible completion found goal-first, not a proven best one).
  std::string stop_reason;
  /// With "search_budget": the plan's cost (steps for `bfs`, estimated
  /// execution steps for `optimal`) minus a proven lower bound on the best.
  std::optional<double> gap;
  /// `bfs`, `optimal`: search nodes generated.
  std::size_t searched{0};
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
/// planning.unsatisfiable. Beyond PlanOptions::search_nodes, a feasible
/// continuation that need not be the shortest.
[[nodiscard]] Result<std::vector<int>> ShortestCompletion(
    PlanningProblem& problem, automata::State q, DomainState d,
    const StopToken& stop = {});

/// The SELP-style prompt for the next step of `plan` (for text backends).
std::string RenderPlanPrompt(const PlanningProblem& problem,
                             const std::vector<int>& plan);

/// A shortest (`cost` null: fewest steps) or cheapest plan from (`start`,
/// `start_domain`) to acceptance over automaton x domain, by A* on the
/// components' distance to acceptance; beyond `max_nodes` search nodes the
/// goal-directed completion, with its gap ("search_budget"). The search
/// behind `bfs` and `optimal`, for planners of one's own.
[[nodiscard]] Result<PlanOutcome> SearchPlan(
    PlanningProblem& problem, automata::State start, DomainState start_domain,
    const StepCostFn* cost, std::size_t max_nodes, const StopToken& stop);

/// planning.unsatisfiable for `problem` (its domain's rules named).
[[nodiscard]] Error UnsatisfiableError(const PlanningProblem& problem);

/// What one planning run gets.
struct PlanRequestContext {
  PlanningProblem& problem;
  ModelBackend* model;  // non-null when the planner needs_model()
  const StepCostFn& cost;
  const PlanOptions& options;
  const StopToken& stop;
};

/// A planner: one strategy. Implementations are immutable (per-run state
/// lives in Plan's locals), so one instance serves every thread.
class Planner {
 public:
  virtual ~Planner() = default;
  /// The registry key, the API's and CLI's planner name ([a-z_]+).
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// Whether Plan needs a model backend (planning.no_model without one).
  [[nodiscard]] virtual bool needs_model() const = 0;
  /// Plans; the specification is known to be satisfiable in the domain.
  [[nodiscard]] virtual Result<PlanOutcome> Plan(
      const PlanRequestContext& context) const = 0;
};

/// One decoding step as the strategies see it.
struct DecodeChoice {
  const PlanRequestContext& context;
  PlanStepQuery& query;  // candidates, continuations, prompt, goals, order
  CallOptions& call;
  std::vector<double>& scores;       // the model's, for query.candidates
  const std::vector<bool>& allowed;  // Allow's mask
  std::mt19937_64& rng;
  PlanOutcome& out;  // masked, model_calls, stop_reason
};

/// The model-guided planners' shared loop: per step, the feasible
/// candidates (and DONE once the plan is non-empty), the strategy's mask,
/// one model call, the strategy's choice; plans that wander for
/// 2 x actions + 4 steps stop there ("max_steps") or, when
/// completes_wandering(), are finished by the shortest completion.
class ModelGuidedPlanner : public Planner {
 public:
  [[nodiscard]] bool needs_model() const override { return true; }
  [[nodiscard]] Result<PlanOutcome> Plan(
      const PlanRequestContext& context) const final;

  /// Picks among `allowed` by `scores` at `temperature` (0: the most
  /// likely), exactly renormalised; draws from `rng` only when sampling.
  /// `allowed` must hold a true entry.
  static std::size_t Pick(const std::vector<double>& scores,
                          const std::vector<bool>& allowed, double temperature,
                          std::mt19937_64& rng);
  /// The model's scores for `query`, checked (one per candidate, no NaN or
  /// +inf), or backend.bad_response.
  [[nodiscard]] static Result<std::vector<double>> Score(
      ModelBackend& model, const PlanStepQuery& query,
      const CallOptions& options);

 protected:
  /// The mask: sets allowed[i] for query candidate i (-1 = DONE) from
  /// automaton state `q` and domain state `d` (all true on entry).
  [[nodiscard]] virtual Result<void> Allow(
      PlanningProblem& problem, automata::State q, DomainState d,
      const std::vector<int>& candidates, std::vector<bool>& allowed) const = 0;
  /// The choice: an index into query.candidates, or nullopt to stop with
  /// out.stop_reason set.
  [[nodiscard]] virtual Result<std::optional<std::size_t>> Choose(
      DecodeChoice& step) const = 0;
  /// Stopping: whether a wandering plan is completed by search.
  [[nodiscard]] virtual bool completes_wandering() const { return false; }
};

/// Adds a planner to the registry. Fails with planning.duplicate_planner
/// when its name is taken, planning.invalid_planner_name unless [a-z_]+.
[[nodiscard]] Result<void> RegisterPlanner(std::unique_ptr<const Planner> p);
/// The registered planner called `name`, or null.
[[nodiscard]] const Planner* FindPlanner(std::string_view name);
/// The registered names in registration order: selp, unconstrained,
/// reprompt, bfs, optimal, then plug-ins. The API schemas' planner enum
/// lists exactly these (tests/plan/planner_registry_test.cc).
[[nodiscard]] std::vector<std::string> PlannerNames();

}  // namespace selp::plan
