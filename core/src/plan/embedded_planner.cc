#include "selp/plan/embedded_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "selp/domain/cost_model.h"
#include "selp/ltl/parser.h"
#include "selp/plan/planner.h"
#include "selp/plan/task_generator.h"

namespace selp::plan {
namespace {

constexpr int kDone = -1;

// Shortest open tours through a step's pending goals that respect the
// order the formula asks for. Exact (Held-Karp over subsets) up to
// kExactTourGoals goals, greedy nearest-neighbour (order ignored) beyond or
// when the order cannot be met. Costs are asymmetric: a step's cost depends
// on the pose the previous action left.
class GoalTours {
 public:
  static constexpr std::size_t kExactTourGoals = 10;

  GoalTours(const StepCostFn& cost, std::vector<int> goals,
            const std::vector<std::pair<int, int>>& order)
      : cost_(cost), goals_(std::move(goals)) {
    const std::size_t n = goals_.size();
    // between_[i * n + j]: the step from goal i to goal j.
    between_.resize(n * n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        between_[i * n + j] = cost_(goals_[i], goals_[j]);
      }
    }
    if (n == 0 || n > kExactTourGoals) return;
    // before_[k]: the goals that must be visited before goal k.
    before_.assign(n, 0);
    for (const auto& [first, then] : order) {
      const auto a = std::find(goals_.begin(), goals_.end(), first);
      const auto b = std::find(goals_.begin(), goals_.end(), then);
      if (a != goals_.end() && b != goals_.end()) {
        before_[static_cast<std::size_t>(b - goals_.begin())] |=
            std::size_t{1} << (a - goals_.begin());
      }
    }
    // rest_[mask * n + j]: cheapest path from goal j through every goal in
    // `mask` (j not in mask).
    rest_.assign((std::size_t{1} << n) * n, 0.0);
    for (std::size_t mask = 1; mask < (std::size_t{1} << n); ++mask) {
      for (std::size_t j = 0; j < n; ++j) {
        if (mask >> j & 1) continue;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < n; ++k) {
          if (!(mask >> k & 1)) continue;
          best = std::min(best,
                          between_[j * n + k] +
                              rest_[(mask & ~(std::size_t{1} << k)) * n + k]);
        }
        rest_[mask * n + j] = best;
      }
    }
  }

  /// Cheapest path from the pose after `from` (-1: the start) through every
  /// pending goal except `skip`.
  double From(int from, int skip) const {
    const std::size_t n = goals_.size();
    std::size_t mask = 0;
    std::vector<std::size_t> todo;  // goal indices
    for (std::size_t k = 0; k < n; ++k) {
      if (goals_[k] == skip) continue;
      mask |= std::size_t{1} << k;
      todo.push_back(k);
    }
    if (todo.empty()) return 0;
    if (rest_.empty()) return Greedy(from, std::move(todo));
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
      if (!(mask >> k & 1) || (before_[k] & mask) != 0) continue;
      best = std::min(best, cost_(from, goals_[k]) +
                                rest_[(mask & ~(std::size_t{1} << k)) * n + k]);
    }
    return std::isfinite(best) ? best : Greedy(from, std::move(todo));
  }

 private:
  // Nearest neighbour from the pose after `from` through the goals `todo`
  // (indices into goals_, ties to the first); the first leg from `from`,
  // then between goals.
  double Greedy(int from, std::vector<std::size_t> todo) const {
    const std::size_t n = goals_.size();
    std::vector<double> leg(todo.size());
    for (std::size_t i = 0; i < todo.size(); ++i) {
      leg[i] = cost_(from, goals_[todo[i]]);
    }
    double total = 0;
    while (!todo.empty()) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < todo.size(); ++i) {
        if (leg[i] < leg[best]) best = i;
      }
      total += leg[best];
      const std::size_t at = todo[best];
      todo.erase(todo.begin() + static_cast<std::ptrdiff_t>(best));
      leg.erase(leg.begin() + static_cast<std::ptrdiff_t>(best));
      for (std::size_t i = 0; i < todo.size(); ++i) {
        leg[i] = between_[at * n + todo[i]];
      }
    }
    return total;
  }

  const StepCostFn& cost_;
  std::vector<int> goals_;
  std::vector<double> between_, rest_;
  std::vector<std::size_t> before_;
};

double Dot(const std::array<double, kPlannerFeatures>& w,
           const std::array<double, kPlannerFeatures>& f) {
  double s = 0;
  for (std::size_t i = 0; i < kPlannerFeatures; ++i) s += w[i] * f[i];
  return s;
}

void LogSoftmax(std::vector<double>& logits) {
  const double top = *std::max_element(logits.begin(), logits.end());
  double sum = 0;
  for (double x : logits) sum += std::exp(x - top);
  const double log_sum = top + std::log(sum);
  for (double& x : logits) x -= log_sum;
}

// Solves A x = b (n x n, row-major) by Gaussian elimination with partial
// pivoting; A is symmetric positive definite here.
std::array<double, kPlannerFeatures> Solve(
    std::array<double, kPlannerFeatures * kPlannerFeatures> a,
    std::array<double, kPlannerFeatures> b) {
  constexpr std::size_t n = kPlannerFeatures;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r) {
      if (std::fabs(a[r * n + c]) > std::fabs(a[pivot * n + c])) pivot = r;
    }
    for (std::size_t k = 0; k < n; ++k)
      std::swap(a[c * n + k], a[pivot * n + k]);
    std::swap(b[c], b[pivot]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const double factor = a[r * n + c] / a[c * n + c];
      for (std::size_t k = c; k < n; ++k) a[r * n + k] -= factor * a[c * n + k];
      b[r] -= factor * b[c];
    }
  }
  std::array<double, n> x{};
  for (std::size_t i = n; i-- > 0;) {
    double s = b[i];
    for (std::size_t k = i + 1; k < n; ++k) s -= a[i * n + k] * x[k];
    x[i] = s / a[i * n + i];
  }
  return x;
}

struct Example {
  std::vector<std::array<double, kPlannerFeatures>> candidates;
  std::size_t chosen{0};
};

double LogLikelihood(const std::vector<Example>& examples,
                     const std::array<double, kPlannerFeatures>& w, double l2) {
  double ll = 0;
  for (const Example& e : examples) {
    std::vector<double> logits;
    for (const auto& f : e.candidates) logits.push_back(Dot(w, f));
    LogSoftmax(logits);
    ll += logits[e.chosen];
  }
  for (double x : w) ll -= 0.5 * l2 * x * x;
  return ll;
}

}  // namespace

const std::array<const char*, kPlannerFeatures>& PlannerFeatureNames() {
  static const std::array<const char*, kPlannerFeatures> names = {
      "step_cost",    "is_goal",      "goal_step_cost",
      "already_done", "nearest_goal", "tour_increase",
      "off_task",     "done",         "done_goals_left"};
  return names;
}

PlannerWeights PlannerWeights::Untrained() {
  PlannerWeights w;
  w.w = {0, 2.0, 0, 0, 0, 0, 0, 1.0, -6.0};
  w.description = "untrained: prefers goals and DONE once they are reached";
  return w;
}

Result<PlannerWeights> ParsePlannerWeights(std::string_view text) {
  auto fail = [](const std::string& why) {
    return MakeError(ErrorCode::kInvalidArgument, "planner.bad_weights",
                     "planner weights: " + why);
  };
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail("not a JSON object");
  if (!j.contains("features") || !j.contains("weights") ||
      !j["features"].is_array() || !j["weights"].is_array() ||
      j["weights"].size() != kPlannerFeatures ||
      j["features"].size() != kPlannerFeatures) {
    return fail("expected " + std::to_string(kPlannerFeatures) +
                " features and weights");
  }
  PlannerWeights w;
  for (std::size_t i = 0; i < kPlannerFeatures; ++i) {
    if (j["features"][i] != PlannerFeatureNames()[i]) {
      return fail("feature " + std::to_string(i) + " should be '" +
                  PlannerFeatureNames()[i] + "'");
    }
    if (!j["weights"][i].is_number() ||
        !std::isfinite(j["weights"][i].get<double>())) {
      return fail("weight " + std::to_string(i) + " is not a finite number");
    }
    w.w[i] = j["weights"][i].get<double>();
  }
  if (j.contains("description") && j["description"].is_string()) {
    w.description = j["description"];
  }
  return w;
}

std::string PlannerWeightsToJson(const PlannerWeights& weights) {
  nlohmann::json j;
  j["features"] = PlannerFeatureNames();
  j["weights"] = weights.w;
  j["description"] = weights.description;
  return j.dump(2) + "\n";
}

std::vector<std::array<double, kPlannerFeatures>> PlannerFeatures(
    const PlanStepQuery& q) {
  std::vector<std::array<double, kPlannerFeatures>> features;
  features.reserve(q.candidates.size());
  const int last = q.plan.empty() ? -1 : q.plan.back();
  const std::vector<int>& remaining = q.goals;
  const StepCostFn& cost = *q.cost;
  // Costs are measured in units of a typical step of this environment.
  const int n = static_cast<int>(q.problem->num_actions());
  double scale = 0;
  for (int a = 0; a < n; ++a) scale += cost(-1, a);
  scale = std::max(scale / std::max(1, n), 1e-9);
  int nearest = -1;
  for (int g : remaining) {
    if (nearest < 0 || cost(last, g) < cost(last, nearest)) nearest = g;
  }
  const GoalTours tours(cost, remaining, q.order);
  const double tour_now = tours.From(last, kDone);
  for (int candidate : q.candidates) {
    std::array<double, kPlannerFeatures> f{};
    if (candidate == kDone) {
      f[7] = 1;
      f[8] = static_cast<double>(remaining.size());
      features.push_back(f);
      continue;
    }
    const bool is_goal = std::find(remaining.begin(), remaining.end(),
                                   candidate) != remaining.end();
    const double step = cost(last, candidate) / scale;
    f[0] = step;
    f[1] = is_goal ? 1 : 0;
    f[2] = is_goal ? step : 0;
    f[3] = std::find(q.plan.begin(), q.plan.end(), candidate) != q.plan.end();
    f[4] = candidate == nearest ? 1 : 0;
    f[5] =
        (cost(last, candidate) + tours.From(candidate, candidate) - tour_now) /
        scale;
    f[6] = is_goal ? 0 : 1;
    features.push_back(f);
  }
  return features;
}

EmbeddedPlanner::EmbeddedPlanner(PlannerWeights weights)
    : weights_(std::move(weights)) {}

Capabilities EmbeddedPlanner::capabilities() const { return {}; }

Result<std::vector<double>> EmbeddedPlanner::ScorePlanStep(
    const PlanStepQuery& query, const CallOptions&) {
  if (query.problem == nullptr || query.cost == nullptr) {
    return MakeError(ErrorCode::kInternal, "backend.bad_request",
                     "the embedded planner needs the structured plan step");
  }
  std::vector<double> logits;
  logits.reserve(query.candidates.size());
  for (const auto& f : PlannerFeatures(query)) {
    logits.push_back(Dot(weights_.w, f));
  }
  if (!logits.empty()) LogSoftmax(logits);
  return logits;
}

StepCostFn MakeStepCost(const domain::Environment& env) {
  auto model = std::make_shared<const domain::CostModel>(env);
  return [model](int previous, int action) {
    return model->StepCost(previous, action);
  };
}

Result<TrainingReport> TrainPlanner(const TrainingOptions& options) {
  std::vector<Example> examples;
  TrainingReport report;
  for (domain::DomainKind kind :
       {domain::DomainKind::kDrone, domain::DomainKind::kTabletop}) {
    TaskOptions task_options;
    task_options.domain = kind;
    task_options.split = Split::kTrain;
    task_options.seed = options.seed;
    task_options.layouts = options.layouts;
    for (int i = 0; i < options.tasks_per_domain; ++i) {
      const GeneratedTask task = GenerateTask(task_options, i);
      ltl::FormulaFactory factory;
      auto formula = ltl::ParseFormula(factory, task.formula);
      if (!formula) {
        return MakeError(ErrorCode::kInternal, "internal",
                         "generated task does not parse: " + task.formula);
      }
      auto problem = PlanningProblem::Create(task.env, *formula, {});
      if (!problem) return Unexpected(problem.error());
      const StepCostFn cost = MakeStepCost(task.env);
      PlanOptions plan_options;
      plan_options.planner = PlannerKind::kOptimal;
      auto optimal = RunPlanner(**problem, nullptr, cost, plan_options);
      if (!optimal) {
        if (optimal.error().reason == "planning.unsatisfiable") continue;
        return Unexpected(optimal.error());
      }
      ++report.tasks;
      // Replay the optimal plan as the decoder would see it: at each step,
      // the allowed candidates (the mask applied) and the optimal choice.
      PlanStepQuery query;
      query.problem = problem->get();
      query.cost = &cost;
      ProductAutomaton& dfa = (*problem)->automaton();
      automata::State q = dfa.initial();
      DomainState d = (*problem)->InitialDomainState();
      for (std::size_t step = 0; step <= optimal->plan.size(); ++step) {
        const int target =
            step < optimal->plan.size() ? optimal->plan[step] : kDone;
        Example e;
        auto goals = (*problem)->PendingGoals(query.plan);
        if (!goals) return Unexpected(goals.error());
        query.goals = std::move(*goals);
        auto order = (*problem)->PendingOrder(query.plan);
        if (!order) return Unexpected(order.error());
        query.order = std::move(*order);
        std::vector<int> candidates = (*problem)->FeasibleActions(d);
        if (step > 0) candidates.push_back(kDone);
        query.candidates.clear();
        for (int c : candidates) {
          bool allowed;
          if (c == kDone) {
            allowed = dfa.IsAccepting(q);
          } else {
            auto live = (*problem)->LiveGivenDomain(dfa.Step(q, c),
                                                    (*problem)->Next(d, c));
            if (!live) return Unexpected(live.error());
            allowed = *live;
          }
          if (!allowed) continue;
          if (c == target) e.chosen = query.candidates.size();
          query.candidates.push_back(c);
        }
        e.candidates = PlannerFeatures(query);
        if (e.candidates.size() > 1) examples.push_back(std::move(e));
        if (target == kDone) break;
        query.plan.push_back(target);
        q = dfa.Step(q, target);
        d = (*problem)->Next(d, target);
      }
    }
  }
  if (examples.empty()) {
    return MakeError(ErrorCode::kInternal, "planner.no_training_data",
                     "no training examples were generated");
  }

  // Newton's method with backtracking on the concave log-likelihood.
  std::array<double, kPlannerFeatures> w{};
  double ll = LogLikelihood(examples, w, options.l2);
  for (int it = 0; it < options.newton_iterations; ++it) {
    std::array<double, kPlannerFeatures> grad{};
    std::array<double, kPlannerFeatures * kPlannerFeatures> hess{};
    for (const Example& e : examples) {
      std::vector<double> logits;
      for (const auto& f : e.candidates) logits.push_back(Dot(w, f));
      LogSoftmax(logits);
      std::array<double, kPlannerFeatures> mean{};
      for (std::size_t j = 0; j < e.candidates.size(); ++j) {
        const double p = std::exp(logits[j]);
        for (std::size_t k = 0; k < kPlannerFeatures; ++k) {
          mean[k] += p * e.candidates[j][k];
        }
      }
      for (std::size_t k = 0; k < kPlannerFeatures; ++k) {
        grad[k] += e.candidates[e.chosen][k] - mean[k];
      }
      for (std::size_t j = 0; j < e.candidates.size(); ++j) {
        const double p = std::exp(logits[j]);
        for (std::size_t a = 0; a < kPlannerFeatures; ++a) {
          const double da = e.candidates[j][a] - mean[a];
          for (std::size_t b = 0; b < kPlannerFeatures; ++b) {
            hess[a * kPlannerFeatures + b] +=
                p * da * (e.candidates[j][b] - mean[b]);
          }
        }
      }
    }
    for (std::size_t k = 0; k < kPlannerFeatures; ++k) {
      grad[k] -= options.l2 * w[k];
      hess[k * kPlannerFeatures + k] += options.l2;
    }
    const auto delta = Solve(hess, grad);
    double step = 1.0;
    std::array<double, kPlannerFeatures> next{};
    double next_ll = -std::numeric_limits<double>::infinity();
    for (int halvings = 0; halvings < 30; ++halvings, step /= 2) {
      for (std::size_t k = 0; k < kPlannerFeatures; ++k) {
        next[k] = w[k] + step * delta[k];
      }
      next_ll = LogLikelihood(examples, next, options.l2);
      if (next_ll >= ll) break;
    }
    if (!(next_ll >= ll)) break;
    const bool converged = next_ll - ll < 1e-10 * std::max(1.0, std::fabs(ll));
    w = next;
    ll = next_ll;
    if (converged) break;
  }

  std::size_t hits = 0;
  for (const Example& e : examples) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < e.candidates.size(); ++j) {
      if (Dot(w, e.candidates[j]) > Dot(w, e.candidates[best])) best = j;
    }
    hits += best == e.chosen ? 1 : 0;
  }
  report.weights.w = w;
  report.weights.description =
      "trained: selp train planner --seed " + std::to_string(options.seed) +
      " (" + std::to_string(report.tasks) + " optimal plans, " +
      std::to_string(examples.size()) + " steps)";
  report.examples = examples.size();
  report.mean_log_likelihood = ll / static_cast<double>(examples.size());
  report.top1_accuracy =
      static_cast<double>(hits) / static_cast<double>(examples.size());
  return report;
}

}  // namespace selp::plan
