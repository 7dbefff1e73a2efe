#include "selp/sim/simulate.h"

#include <cmath>
#include <string>

#include "selp/domain/cost_model.h"

#include "runners.h"

namespace selp::sim {
namespace {

constexpr double kMinStartHeight = 0.02;  // drone hull clears the ground

Result<void> ValidateScene(const domain::Environment& env) {
  std::vector<Violation> violations;
  if (env.kind == domain::DomainKind::kDrone) {
    if (env.rooms.empty()) violations.push_back({"/env/rooms", "no rooms", {}});
    if (env.start[2] < kMinStartHeight) {
      violations.push_back(
          {"/env/start/2",
           "the drone must start at least 0.02 m above floor 0 (z = 0)",
           {}});
    }
  } else {
    if (env.blocks.empty()) {
      violations.push_back({"/env/blocks", "no blocks", {}});
    }
    for (std::size_t i = 0; i < env.blocks.size(); ++i) {
      if (env.blocks[i].position[2] < domain::kDefaultBlockEdge / 2 - 1e-3) {
        violations.push_back(
            {"/env/blocks/" + std::to_string(i) + "/position/2",
             "the block would be below the table (centre z < 0.02 m)",
             {}});
      }
      if (env.FindBox(env.blocks[i].target) == nullptr) {
        violations.push_back({"/env/blocks/" + std::to_string(i) + "/target",
                              "unknown box '" + env.blocks[i].target + "'",
                              {}});
      }
    }
    for (std::size_t i = 0; i < env.boxes.size(); ++i) {
      if (env.boxes[i].position[2] < 0) {
        violations.push_back({"/env/boxes/" + std::to_string(i) + "/position/2",
                              "the box floor would be below the table (z < 0)",
                              {}});
      }
    }
    for (std::size_t j = 0; j < 7; ++j) {
      if (std::fabs(env.arm.joints[j]) > domain::motion::kIiwaLimit[j]) {
        violations.push_back(
            {"/env/arm/joints/" + std::to_string(j),
             "outside the joint's limits of +-" +
                 std::to_string(domain::motion::kIiwaLimit[j]) + " rad",
             {}});
      }
    }
  }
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
           "'" + plan[i] + "' is not " +
               (env.kind == domain::DomainKind::kDrone ? "a room" : "a block") +
               " of the environment",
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
  if (auto ok = ValidateScene(env); !ok) return Unexpected(ok.error());

  const bool record = options.trajectory || options.render_svg;
  std::vector<TrajectorySample> samples;
  SimulationResult result =
      env.kind == domain::DomainKind::kDrone
          ? internal::RunDrone(env, actions, options,
                               record ? &samples : nullptr)
          : internal::RunTabletop(env, actions, options,
                                  record ? &samples : nullptr);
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
