#include "selp/sim/simulate.h"

#include <cmath>
#include <string>

#include "selp/domain/cost_model.h"
#include "selp/domain/domain.h"
#include "selp/sim/runner.h"

namespace selp::sim {
namespace {

Result<void> ValidateScene(const SimRunner& runner,
                           const domain::Environment& env) {
  std::vector<Violation> violations;
  runner.ValidateScene(env, violations);
  if (violations.empty()) return {};
  std::string message;
  for (const Violation& v : violations) {
    if (!message.empty()) message += "; ";
    message += v.pointer + " " + v.detail;
  }
  return MakeError(ErrorCode::kInvalidArgument, "sim.invalid_scene",
                   "the simulator cannot build this scene: " + message,
                   std::move(violations));
}

}  // namespace

Result<void> SimulationOptions::Validate() const {
  std::vector<Violation> violations;
  if (!(max_sim_time_s > 0 && max_sim_time_s <= kMaxSimTimeLimit)) {
    violations.push_back(
        {"/max_sim_time_s",
         "must be in (0, " + std::to_string(int(kMaxSimTimeLimit)) + "] s",
         {}});
  }
  if (trajectory_decimation < 1) {
    violations.push_back({"/trajectory_decimation", "must be >= 1", {}});
  }
  if (violations.empty()) return {};
  return MakeError(ErrorCode::kInvalidArgument, "sim.invalid_options",
                   "invalid simulation options", std::move(violations));
}

Result<SimulationResult> Simulate(const domain::Environment& env,
                                  const std::vector<std::string>& plan,
                                  const SimulationOptions& options) {
  if (auto ok = options.Validate(); !ok) return Unexpected(ok.error());
  auto runner = SimRunnerFor(env.kind);
  if (!runner) return Unexpected(runner.error());
  const std::string noun(domain::DomainOf(env).action_noun());
  std::size_t length = plan.size();
  if (length > 0 && plan.back() == "DONE") --length;  // SELP's terminator
  if (length == 0) {
    return MakeError(ErrorCode::kInvalidArgument, "sim.empty_plan",
                     "the plan has no steps to simulate",
                     {{"/plan", "must contain at least one action id", {}}});
  }
  std::vector<int> actions;
  std::vector<Violation> unknown;
  for (std::size_t i = 0; i < length; ++i) {
    const int index = env.ActionIndex(plan[i]);
    if (index < 0) {
      unknown.push_back(
          {"/plan/" + std::to_string(i),
           "'" + plan[i] + "' is not a " + noun + " of the environment",
           {}});
    }
    actions.push_back(index);
  }
  if (!unknown.empty()) {
    std::string message = "unknown action";
    message += unknown.size() > 1 ? "s: " : ": ";
    for (std::size_t i = 0; i < unknown.size(); ++i) {
      message += (i ? ", " : "") + unknown[i].pointer;
    }
    return MakeError(ErrorCode::kInvalidArgument, "sim.unknown_action", message,
                     std::move(unknown));
  }
  if (auto ok = ValidateScene(**runner, env); !ok) {
    return Unexpected(ok.error());
  }

  const bool record = options.trajectory || options.render_svg;
  std::vector<TrajectorySample> samples;
  SimulationResult result =
      (*runner)->Run(env, actions, options, record ? &samples : nullptr);
  result.control_hz = int(domain::motion::kControlHz);
  result.physics_hz = int(domain::motion::kPhysicsHz);
  if (options.trajectory) {
    const std::size_t n = std::size_t(options.trajectory_decimation);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (i % n == 0 || i + 1 == samples.size()) {
        result.trajectory.push_back(samples[i]);
      }
    }
  }
  return result;
}

}  // namespace selp::sim
