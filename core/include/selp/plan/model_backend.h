/// @file
/// The model backend interface: one interface, three kinds of
/// call, and a backend says which it supports. `Score` gives
/// log-probabilities of continuations (so the decoder can renormalise over
/// the allowed actions exactly); `Choose` is server-side constrained choice;
/// `Sample` is free text (translation voting, re-prompting). Plan steps go
/// through `ScorePlanStep`, which text backends answer by scoring the
/// step's prompt and embedded backends answer from structured features.
/// Depends on plan/planning_problem.h only; HTTP backends live in backends/.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "selp/common/error.h"
#include "selp/common/stop_token.h"
#include "selp/plan/planning_problem.h"

namespace selp::plan {

struct Capabilities {
  bool score{false};
  bool choose{false};
  bool sample{false};
};

/// What GET /backends says about a backend besides its capabilities.
struct BackendInfo {
  /// "embedded", "llamacpp", "openai", ...
  std::string kind;
  /// Methods the backend uses (configured or learnt by probing the server),
  /// e.g. {"score_method", "grammar"}, {"probe", "ok"}.
  std::vector<std::pair<std::string, std::string>> details;
};

struct CallOptions {
  double temperature{1.0};
  std::uint64_t seed{0};
  int max_tokens{256};
  /// Sample only: strings that end a completion, after the backend's
  /// configured ones.
  std::vector<std::string> stop_strings{};
  StopToken stop{};
};

/// Everything a model may look at to pick the next plan step.
struct PlanStepQuery {
  /// SELP-style text prompt: the task, the constraints, the environment,
  /// the plan so far; text backends score `continuations` after it.
  std::string prompt;
  /// One per candidate: an action id or "DONE".
  std::vector<std::string> continuations;
  /// Candidate action indices; -1 stands for DONE.
  std::vector<int> candidates;
  // Structured view for embedded models.
  const PlanningProblem* problem{nullptr};
  std::vector<int> plan;                   // action indices so far
  std::vector<int> goals;                  // pending goals (PendingGoals)
  std::vector<std::pair<int, int>> order;  // among them (PendingOrder)
  const StepCostFn* cost{nullptr};
};

/// Thread safety: implementations document their own; the embedded one is
/// immutable and safe to share.
class ModelBackend {
 public:
  virtual ~ModelBackend() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual Capabilities capabilities() const = 0;
  /// The default: kind "embedded", no details.
  [[nodiscard]] virtual BackendInfo info() const;
  /// Finds out what the model server supports (a few small requests), so
  /// that capabilities() and info() are exact; selpd calls it at start-up,
  /// and backends that need it also run it on first use. The default does
  /// nothing.
  [[nodiscard]] virtual Result<void> Prepare(const StopToken& stop);

  /// Log-probability of each continuation after `prompt`.
  [[nodiscard]] virtual Result<std::vector<double>> Score(
      const std::string& prompt, const std::vector<std::string>& continuations,
      const CallOptions& options);
  /// Index of the continuation the server picks (constrained decoding).
  [[nodiscard]] virtual Result<std::size_t> Choose(
      const std::string& prompt, const std::vector<std::string>& choices,
      const CallOptions& options);
  /// `n` free-text completions of `prompt`.
  [[nodiscard]] virtual Result<std::vector<std::string>> Sample(
      const std::string& prompt, int n, const CallOptions& options);

  /// Log-probabilities of the query's candidates. The default scores the
  /// prompt's continuations with Score.
  [[nodiscard]] virtual Result<std::vector<double>> ScorePlanStep(
      const PlanStepQuery& query, const CallOptions& options);
};

}  // namespace selp::plan
