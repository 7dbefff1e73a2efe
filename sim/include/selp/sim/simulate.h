/// @file
/// Executes a plan in physics (docs/simulation.md): the drone flies to each
/// room in turn, or the arm moves each block into its target box. Reports
/// execution time in 48 Hz control steps (ET). Built on ODE (double precision,
/// dWorldStep) and Eigen; one ODE world per run, so runs in different
/// threads are independent. Depends on core's domain types only.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "selp/common/error.h"
#include "selp/domain/environment.h"

namespace selp::sim {

inline constexpr double kMaxSimTimeLimit = 600.0;  // s, cap of the budget

struct SimulationOptions {
  /// Render an SVG picture of the run into SimulationResult::svg.
  bool render_svg{false};
  /// Record a decimated trajectory into SimulationResult::trajectory.
  bool trajectory{false};
  /// Simulated-time budget (s); a run that needs more fails with "timeout".
  double max_sim_time_s{120.0};
  /// Record every n-th control step (n >= 1), plus the last one.
  int trajectory_decimation{4};

  /// Checks the ranges: budget in (0, kMaxSimTimeLimit], decimation >= 1.
  [[nodiscard]] Result<void> Validate() const;
};

/// One plan step: the room flown to, or the block moved.
struct LegResult {
  std::string to;
  int steps{0};  // control steps of this leg / move
  /// Tabletop: control steps of the 8 phases (approach, descend, grasp,
  /// lift, transfer, lower, release, retreat).
  std::vector<int> phases;
};

/// One recorded control step.
struct TrajectorySample {
  double t{0};                     // s
  domain::Vec3 position{};         // drone centre / tool tip, m
  domain::Vec3 velocity{};         // drone only, m/s
  domain::Vec3 rpy{};              // drone only: roll, pitch, yaw (rad)
  std::array<double, 7> joints{};  // arm only, rad
  std::string holding;             // arm only: id of the grasped block
};

struct SimulationResult {
  bool success{false};
  /// Stable token when !success: "crash", "timeout", "unreachable",
  /// "phase_timeout" (an arm phase did not settle), "misplaced" (a moved
  /// block did not end inside its box).
  std::string failure_reason;
  std::string failure_detail;  // for people
  int failed_step{-1};         // plan index the failure happened at, or -1
  int execution_steps{0};      // 48 Hz control steps, all legs
  int control_hz{48};
  int physics_hz{240};
  double sim_time_s{0};
  std::vector<LegResult> legs;  // completed legs / moves
  std::vector<TrajectorySample> trajectory;
  std::string svg;
};

/// Simulates `plan` (action ids of env.ActionIds(); a final "DONE" is
/// ignored) in `env`. Physical failures (crash, timeout, unreachable target)
/// are a successful Result with success = false and a reason. Errors are for
/// bad input: empty plan ("sim.empty_plan"), unknown action ids
/// ("sim.unknown_action", pointer "/plan/<i>"), scenes the simulator cannot
/// build ("sim.invalid_scene"), bad options ("sim.invalid_options").
/// Deterministic: the same input gives the same result, bit for bit.
/// Thread safety: safe to call from several threads at once.
[[nodiscard]] Result<SimulationResult> Simulate(
    const domain::Environment& env, const std::vector<std::string>& plan,
    const SimulationOptions& options = {});

}  // namespace selp::sim
