#include "selp/plan/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <unordered_map>

namespace selp::plan {
namespace {

constexpr int kDone = -1;

tl::unexpected<Error> Unsatisfiable(const PlanningProblem& problem) {
  return tl::unexpected(UnsatisfiableError(problem));
}

// Shortest (fewest steps, `cost` empty) or cheapest plan over the product of
// automaton and domain state, by A*: the farthest component's distance to
// acceptance times the cheapest step is an admissible and consistent
// estimate of the cost to go (exact distance for the full DFA). Beyond
// `max_nodes` it answers the goal-directed search's completion instead,
// with the gap between its cost and the best proven lower bound.
Result<PlanOutcome> Search(PlanningProblem& problem, automata::State start,
                           DomainState start_domain, const StepCostFn* cost,
                           std::size_t max_nodes, const StopToken& stop) {
  ProductAutomaton& automaton = problem.automaton();
  using Node = std::pair<automata::State, DomainState>;
  struct NodeHash {
    std::size_t operator()(const Node& n) const {
      std::uint64_t h = n.second * 0x9e3779b97f4a7c15ULL + n.first;
      return h ^ (h >> 29);
    }
  };
  struct Entry {
    double priority;  // cost so far + estimate
    std::size_t index;
    bool operator<(const Entry& o) const {
      return priority != o.priority ? priority > o.priority : index > o.index;
    }
  };
  double cheapest = 1.0;
  if (cost != nullptr) {
    cheapest = std::numeric_limits<double>::infinity();
    const int n = static_cast<int>(problem.num_actions());
    for (int from = -1; from < n; ++from) {
      for (int a = 0; a < n; ++a) {
        if (a != from) cheapest = std::min(cheapest, (*cost)(from, a));
      }
    }
    cheapest = std::max(0.0, cheapest);
  }
  auto estimate = [&](automata::State q) {
    return cheapest * automaton.DistanceLowerBound(q);
  };
  auto plan_cost = [&](const std::vector<int>& plan) {
    double total = 0;
    for (std::size_t j = 0; j < plan.size(); ++j) {
      total +=
          cost != nullptr
              ? (*cost)(j == 0 ? problem.LastAction(start_domain) : plan[j - 1],
                        plan[j])
              : 1.0;
    }
    return total;
  };
  std::vector<Node> nodes{{start, start_domain}};
  std::vector<std::size_t> parent{0};
  std::vector<int> via{kDone};
  std::vector<double> best{0};
  std::unordered_map<Node, std::size_t, NodeHash> index{{nodes[0], 0}};
  std::priority_queue<Entry> queue;
  queue.push({estimate(start), 0});
  StopPoller poller(stop, 256);
  std::vector<bool> closed{false};
  while (!queue.empty()) {
    const std::size_t i = queue.top().index;
    const double lower_bound = queue.top().priority;
    queue.pop();
    if (closed[i]) continue;  // stale entry
    closed[i] = true;
    const double distance = best[i];
    if (poller.Tick()) return Unexpected(stop.StopError("planning"));
    const auto [q, d] = nodes[i];
    if (automaton.IsAccepting(
            q)) {  // (never the initial state: plans are non-empty)
      PlanOutcome out;
      for (std::size_t j = i; j != 0; j = parent[j]) out.plan.push_back(via[j]);
      std::reverse(out.plan.begin(), out.plan.end());
      out.steps = static_cast<int>(out.plan.size()) + 1;
      out.stop_reason = "search";
      out.searched = nodes.size();
      return out;
    }
    const int last = problem.LastAction(d);
    for (int a = 0; a < static_cast<int>(problem.num_actions()); ++a) {
      if (!problem.Feasible(d, a)) continue;
      const automata::State t = automaton.Step(q, a);
      if (!automaton.MaybeLive(t)) continue;
      const Node next{t, problem.Next(d, a)};
      const double step = cost != nullptr ? (*cost)(last, a) : 1.0;
      const double nd = distance + step;
      auto [it, inserted] = index.try_emplace(next, nodes.size());
      if (inserted) {
        if (nodes.size() >= max_nodes) {
          // Popped priorities never decrease (consistent estimate): no plan
          // is cheaper than this node's.
          auto rest = problem.Completion(start, start_domain);
          if (!rest) return Unexpected(rest.error());
          if (!*rest) return Unsatisfiable(problem);
          PlanOutcome out;
          out.plan = std::move(**rest);
          out.steps = static_cast<int>(out.plan.size()) + 1;
          out.stop_reason = "search_budget";
          out.gap = std::max(0.0, plan_cost(out.plan) - lower_bound);
          out.searched = nodes.size();
          return out;
        }
        nodes.push_back(next);
        parent.push_back(i);
        via.push_back(a);
        best.push_back(nd);
        closed.push_back(false);
        queue.push({nd + estimate(t), nodes.size() - 1});
      } else if (!closed[it->second] && nd < best[it->second]) {
        best[it->second] = nd;
        parent[it->second] = i;
        via[it->second] = a;
        queue.push({nd + estimate(t), it->second});
      }
    }
  }
  return Unsatisfiable(problem);
}

// Uniform double in [0, 1) from 53 random bits: the same on every platform.
double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace

Error UnsatisfiableError(const PlanningProblem& problem) {
  return Error{ErrorCode::kInvalidArgument,
               "no plan in this environment satisfies the specification "
               "(given the domain's rules: " +
                   std::string(problem.domain().rules_text()) + ")",
               "planning.unsatisfiable",
               {Violation{"/formula", "unsatisfiable in this environment",
                          std::nullopt}}};
}

Result<PlanOutcome> SearchPlan(PlanningProblem& problem, automata::State start,
                               DomainState start_domain, const StepCostFn* cost,
                               std::size_t max_nodes, const StopToken& stop) {
  return Search(problem, start, start_domain, cost, max_nodes, stop);
}

std::size_t ModelGuidedPlanner::Pick(const std::vector<double>& logp,
                                     const std::vector<bool>& allowed,
                                     double temperature, std::mt19937_64& rng) {
  std::size_t best = logp.size();
  for (std::size_t i = 0; i < logp.size(); ++i) {
    if (allowed[i] && (best == logp.size() || logp[i] > logp[best])) best = i;
  }
  if (temperature <= 0 || best == logp.size()) return best;
  // Exact renormalisation over the allowed set at the temperature.
  std::vector<double> weight(logp.size(), 0.0);
  double total = 0;
  for (std::size_t i = 0; i < logp.size(); ++i) {
    if (!allowed[i]) continue;
    weight[i] = std::exp((logp[i] - logp[best]) / temperature);
    total += weight[i];
  }
  double u = Uniform(rng) * total;
  for (std::size_t i = 0; i < logp.size(); ++i) {
    if (!allowed[i]) continue;
    if (u < weight[i]) return i;
    u -= weight[i];
  }
  return best;  // rounding at the end of the range
}

Result<std::vector<double>> ModelGuidedPlanner::Score(
    ModelBackend& model, const PlanStepQuery& query,
    const CallOptions& options) {
  auto scores = model.ScorePlanStep(query, options);
  if (!scores) return scores;
  if (scores->size() != query.candidates.size()) {
    return MakeError(ErrorCode::kInternal, "backend.bad_response",
                     "model backend '" + model.name() + "' returned " +
                         std::to_string(scores->size()) + " scores for " +
                         std::to_string(query.candidates.size()) +
                         " candidates");
  }
  for (double s : *scores) {
    if (std::isnan(s) || s == std::numeric_limits<double>::infinity()) {
      return MakeError(ErrorCode::kInternal, "backend.bad_response",
                       "model backend '" + model.name() +
                           "' returned an invalid log-probability");
    }
  }
  return scores;
}

// The decode loop of the model-guided planners (selp, unconstrained,
// reprompt and plug-ins): the strategy supplies the mask and the choice.
Result<PlanOutcome> ModelGuidedPlanner::Plan(
    const PlanRequestContext& context) const {
  PlanningProblem& problem = context.problem;
  ModelBackend& model = *context.model;
  const PlanOptions& options = context.options;
  const StopToken& stop = context.stop;
  ProductAutomaton& automaton = problem.automaton();
  const int max_steps = options.max_steps > 0 ? options.max_steps
                                              : std::numeric_limits<int>::max();
  // Plans that may revisit actions can wander forever; plans of domains
  // that allow each action once end by themselves, before this limit.
  const int wander_limit = 2 * static_cast<int>(problem.num_actions()) + 4;
  std::mt19937_64 rng(options.seed);
  PlanOutcome out;
  automata::State q = automaton.initial();
  DomainState d = problem.InitialDomainState();
  PlanStepQuery query;
  query.problem = &problem;
  query.cost = &context.cost;
  CallOptions call;
  call.temperature = options.temperature;
  call.stop = stop;
  while (true) {
    if (stop.ShouldStop()) return Unexpected(stop.StopError("planning"));
    if (static_cast<int>(out.plan.size()) >= max_steps) {
      out.stop_reason = "max_steps";
      return out;
    }
    if (static_cast<int>(out.plan.size()) >= wander_limit &&
        !completes_wandering()) {
      out.stop_reason = "max_steps";
      return out;
    }
    if (static_cast<int>(out.plan.size()) >= wander_limit) {
      auto rest = ShortestCompletion(problem, q, d, stop);
      if (!rest) return Unexpected(rest.error());
      for (int a : *rest) {
        if (static_cast<int>(out.plan.size()) >= max_steps) break;
        out.plan.push_back(a);
      }
      out.stop_reason =
          static_cast<int>(out.plan.size()) >= max_steps && !rest->empty()
              ? "max_steps"
              : "completed_by_search";
      return out;
    }
    query.candidates = problem.FeasibleActions(d);
    if (!out.plan.empty()) query.candidates.push_back(kDone);
    query.continuations.clear();
    for (int c : query.candidates) {
      query.continuations.push_back(c == kDone ? "DONE" : problem.actions()[c]);
    }
    query.plan = out.plan;
    auto goals = problem.PendingGoals(out.plan);
    if (!goals) return Unexpected(goals.error());
    query.goals = std::move(*goals);
    auto order = problem.PendingOrder(out.plan);
    if (!order) return Unexpected(order.error());
    query.order = std::move(*order);
    query.prompt = RenderPlanPrompt(problem, out.plan);

    std::vector<bool> allowed(query.candidates.size(), true);
    if (auto masked = Allow(problem, q, d, query.candidates, allowed);
        !masked) {
      return Unexpected(masked.error());
    }
    const bool any =
        std::find(allowed.begin(), allowed.end(), true) != allowed.end();
    if (!any) {
      out.stop_reason = "dead_end";
      return out;
    }
    call.seed = rng();
    auto scores = Score(model, query, call);
    if (!scores) return Unexpected(scores.error());
    ++out.model_calls;
    ++out.steps;

    DecodeChoice step{context, query, call, *scores, allowed, rng, out};
    auto chosen = Choose(step);
    if (!chosen) return Unexpected(chosen.error());
    if (!*chosen) return out;  // the strategy stopped (stop_reason set)
    const std::size_t choice = **chosen;
    const int action = query.candidates[choice];
    DecodeStep& traced = out.trace.emplace_back();
    traced.action = action;
    traced.candidates = static_cast<int>(query.candidates.size());
    for (std::size_t i = 0; i < allowed.size(); ++i) {
      if (!allowed[i]) traced.masked.push_back(query.candidates[i]);
    }
    if (action == kDone) {
      out.stop_reason = "done";
      return out;
    }
    out.plan.push_back(action);
    q = automaton.Step(q, action);
    d = problem.Next(d, action);
  }
}

Result<PlannerKind> ParsePlannerKind(std::string_view name) {
  if (const Planner* planner = FindPlanner(name)) {
    return PlannerKind(planner->name());
  }
  const std::vector<std::string> names = PlannerNames();
  std::string expected;
  for (std::size_t i = 0; i < names.size(); ++i) {
    expected += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ");
    expected += names[i];
  }
  return MakeError(
      ErrorCode::kInvalidArgument, "planning.unknown_planner",
      "unknown planner '" + std::string(name) + "' (expected " + expected + ")",
      {Violation{"/planner", "unknown planner", std::nullopt}});
}

std::string_view PlannerName(PlannerKind kind) { return kind.name(); }

std::string RenderPlanPrompt(const PlanningProblem& problem,
                             const std::vector<int>& plan) {
  std::string prompt = "Environment actions:";
  for (const std::string& a : problem.actions()) prompt += " " + a;
  prompt += "\nPlan so far:\n";
  for (int a : plan) prompt += problem.actions()[a] + "\n";
  prompt += "Next action (or DONE):";
  return prompt;
}

Result<std::vector<int>> ShortestCompletion(PlanningProblem& problem,
                                            automata::State q, DomainState d,
                                            const StopToken& stop) {
  auto found = Search(problem, q, d, nullptr, PlanOptions{}.search_nodes, stop);
  if (!found) return Unexpected(found.error());
  return found->plan;
}

Result<PlanOutcome> RunPlanner(PlanningProblem& problem, ModelBackend* model,
                               const StepCostFn& cost,
                               const PlanOptions& options,
                               const StopToken& stop) {
  const Planner* planner = FindPlanner(options.planner.name());
  if (planner == nullptr) {
    auto unknown = ParsePlannerKind(options.planner.name());
    return Unexpected(unknown.error());
  }
  const automata::State start = problem.automaton().initial();
  auto satisfiable =
      problem.LiveGivenDomain(start, problem.InitialDomainState());
  if (!satisfiable) return Unexpected(satisfiable.error());
  if (!*satisfiable) return Unsatisfiable(problem);
  if (planner->needs_model() && model == nullptr) {
    return MakeError(
        ErrorCode::kFailedPrecondition, "planning.no_model",
        "planner '" + std::string(planner->name()) + "' needs a model backend");
  }
  return planner->Plan(PlanRequestContext{problem, model, cost, options, stop});
}

}  // namespace selp::plan
