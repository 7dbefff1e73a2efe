/// @file
/// The embedded planner model: SELP's domain-specific fine-tuning in
/// miniature. A linear softmax policy over the candidate actions of a plan
/// step, on features of the environment, the current pose and the goals
/// the main task names (never the automaton's liveness: that is the mask's
/// job). Trained by maximum likelihood on the optimal plans of generated
/// training tasks, whose layouts differ from the test layouts.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "selp/domain/environment.h"
#include "selp/plan/model_backend.h"

namespace selp::plan {

inline constexpr std::size_t kPlannerFeatures = 9;

/// Names of the features, in order (for the weights file).
const std::array<const char*, kPlannerFeatures>& PlannerFeatureNames();

struct PlannerWeights {
  std::array<double, kPlannerFeatures> w{};
  /// "trained" or "untrained", and how (seed, tasks).
  std::string description;

  /// The "without fine-tuning" ablation: prefers the task's goals and DONE
  /// once they are reached, knows nothing about distances.
  static PlannerWeights Untrained();
};

/// The weights shipped in data/planner_weights.json (compiled in).
const PlannerWeights& ShippedPlannerWeights();

/// Reads / writes the weights file format:
/// {"features": [names], "weights": [numbers], "description": "..."}.
[[nodiscard]] Result<PlannerWeights> ParsePlannerWeights(std::string_view json);
std::string PlannerWeightsToJson(const PlannerWeights& weights);

/// Feature vectors of the query's candidates (action indices or -1 = DONE),
/// in order, for the plan step described by `query`.
std::vector<std::array<double, kPlannerFeatures>> PlannerFeatures(
    const PlanStepQuery& query);

/// A ModelBackend that scores plan steps with the linear policy. It has no
/// text capabilities. Thread safety: immutable; safe to share.
class EmbeddedPlanner : public ModelBackend {
 public:
  explicit EmbeddedPlanner(PlannerWeights weights);
  [[nodiscard]] std::string name() const override { return "embedded"; }
  [[nodiscard]] Capabilities capabilities() const override;
  [[nodiscard]] Result<std::vector<double>> ScorePlanStep(
      const PlanStepQuery& query, const CallOptions& options) override;
  [[nodiscard]] const PlannerWeights& weights() const { return weights_; }

 private:
  PlannerWeights weights_;
};

struct TrainingOptions {
  std::uint64_t seed{1};
  /// Generated training tasks per domain.
  int tasks_per_domain{200};
  int layouts{60};
  /// L2 regularisation of the log-likelihood.
  double l2{1e-3};
  int newton_iterations{30};
};

struct TrainingReport {
  PlannerWeights weights;
  std::size_t examples{0};
  std::size_t tasks{0};
  double mean_log_likelihood{0};
  /// Fraction of training steps where the policy's top choice (among the
  /// allowed candidates) is the optimal plan's action.
  double top1_accuracy{0};
};

/// Generates training tasks (Split::kTrain), plans them optimally, and fits
/// the weights by Newton's method on the masked conditional likelihood.
/// Deterministic: the same options give bit-identical weights.
[[nodiscard]] Result<TrainingReport> TrainPlanner(
    const TrainingOptions& options);

/// The estimated cost function used for planning in `env`: the simulator-
/// calibrated cost model, in 48 Hz control steps.
StepCostFn MakeStepCost(const domain::Environment& env);

}  // namespace selp::plan
