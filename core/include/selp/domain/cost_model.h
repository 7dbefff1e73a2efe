/// @file
/// The planner's execution-time model: how many 48 Hz control steps an action
/// takes in the physics simulation (sim/), estimated by pure arithmetic so it
/// can run in inner planning loops. The motion parameters below are the ones
/// the simulator executes, so both sides describe the same motions; the
/// residual constants are calibrated against the simulator (see
/// sim/README.md, "Cost model"). Depends on domain/ only; never on ODE or
/// Eigen.
#pragma once

#include <array>
#include <vector>

#include "selp/domain/environment.h"

namespace selp::domain {

/// Motion parameters and geometry shared by the simulator and the cost model.
namespace motion {

inline constexpr double kPhysicsHz = 240.0;
inline constexpr double kControlHz = 48.0;
inline constexpr int kPhysicsPerControl = 5;

// Drone: straight legs with a trapezoidal speed profile (docs/simulation.md,
// "Drone legs and arrival").
inline constexpr double kDroneMaxSpeed = 1.0;   // m/s
inline constexpr double kDroneMaxAccel = 1.0;   // m/s^2
inline constexpr double kArrivalRadius = 0.15;  // m from the room centre
inline constexpr double kArrivalSpeed = 0.2;    // m/s

// Tabletop: the 8-phase move of one block, tool tip targets
// (docs/simulation.md, "The 8-phase move").
inline constexpr double kToolLength = 0.10;       // m beyond the flange
inline constexpr double kCarrotSpeed = 0.5;       // m/s along the path
inline constexpr double kToolTurnRate = 2.0;      // rad/s, orientation
inline constexpr double kApproachHeight = 0.15;   // above the block top
inline constexpr double kSafeHeight = 0.35;       // z_safe, tool tip
inline constexpr double kPlaceClearance = 0.02;   // block above the floor
inline constexpr int kHoldSteps = 12;             // grasp / release holds
inline constexpr double kPhaseTolerance = 0.01;   // m, phase end
inline constexpr double kPhaseSettleRate = 0.05;  // rad/s, |qdot| at end
inline constexpr double kPhaseTimeout = 2.0;      // s after the carrot ends

// KUKA iiwa, standard DH with a_i = 0 (docs/simulation.md, "iiwa kinematics").
inline constexpr std::array<double, 7> kIiwaD{0.36, 0, 0.42, 0, 0.40, 0, 0.081};
inline constexpr double kHalfPi = 1.57079632679489661923;
inline constexpr std::array<double, 7> kIiwaAlpha{
    -kHalfPi, kHalfPi, kHalfPi, -kHalfPi, -kHalfPi, kHalfPi, 0};
inline constexpr std::array<double, 7> kIiwaLimit{
    2.96706, 2.09440, 2.96706, 2.09440, 2.96706, 2.09440, 3.05433};

using Mat3 = std::array<double, 9>;  // row-major rotation

/// Duration (s) of a rest-to-rest trapezoidal profile over `distance`.
double TrapezoidDuration(double distance, double v_max, double a_max);

/// Distance travelled and speed at time `t` of that profile.
struct ProfileState {
  double s{0};
  double v{0};
};
ProfileState TrapezoidAt(double distance, double v_max, double a_max, double t);

/// A point of the arm's tool path from `from` to `to` at parameter s in
/// [0, 1]: radius about the base axis, azimuth and height are interpolated
/// linearly (arcs around the base instead of chords through it). Azimuths
/// are taken in (-pi, pi], so the path never passes behind the base.
Vec3 ArcPoint(const Vec3& from, const Vec3& to, const Vec3& base, double s);
/// Length of that path (m).
double ArcLength(const Vec3& from, const Vec3& to, const Vec3& base);

/// Tool tip pose for joint angles (DH chain, tool along flange +z).
struct ToolPose {
  Vec3 position{};
  Mat3 rotation{};
};
ToolPose IiwaToolPose(const Vec3& base, const std::array<double, 7>& q);

/// The tool-down orientation used for grasping at azimuth `yaw`:
/// Rz(yaw) * Ry(pi) (tool z pointing down, x pointing radially inwards).
Mat3 ToolDown(double yaw);
/// Rotation angle between two rotations (rad).
double RotationAngle(const Mat3& a, const Mat3& b);

/// Where the tool tip is when it holds a block: on the block's top face.
Vec3 GraspPoint(const Vec3& block_centre, double edge);

/// One phase of a move: the tool goes to `target` (along an arc for the
/// approach and transfer, straight otherwise) or holds still.
struct ArmPhase {
  enum class Kind {
    kApproach,
    kDescend,
    kGrasp,
    kLift,
    kTransfer,
    kLower,
    kRelease,
    kRetreat
  };
  Kind kind{Kind::kApproach};
  Vec3 target{};
  double yaw{0};  // tool yaw at the target (ToolDown(yaw))
  bool arc{false};
  int hold_steps{0};  // > 0: a hold phase, no motion
};

/// "approach", "descend", ... for reports.
const char* PhaseName(ArmPhase::Kind kind);

/// The 8 phases moving a block from `block_centre` to rest with its centre
/// at `place_centre` (block edge `edge`, arm base `base`).
std::array<ArmPhase, 8> MovePhases(const Vec3& base, const Vec3& block_centre,
                                   const Vec3& place_centre, double edge);

/// Duration (s) of a moving phase: the carrot travels the path at
/// kCarrotSpeed and turns the tool at most at kToolTurnRate.
double PhaseDuration(double path_length, double turn_angle);

}  // namespace motion

/// Estimated execution time of plans, in 48 Hz control steps (ET), as the
/// environment's domain estimates it (Domain::StepCosts). Drone: per leg,
/// the trapezoidal profile's time over the straight segment between the
/// rooms plus a calibrated arrival offset. Tabletop: per move, the carrot
/// time of the 8 phases' tool path plus the fixed holds and a calibrated
/// settling time per moving phase.
/// Thread safety: immutable after construction; const methods are safe from
/// many threads.
class CostModel {
 public:
  /// Precomputes the (actions + 1) x actions step-cost matrix.
  explicit CostModel(const Environment& env);

  /// Estimated 48 Hz control steps of `action` executed right after
  /// `previous` (-1 = from the start pose / the arm's initial pose). Action
  /// indices are indices into env.ActionIds().
  /// @throws std::exception if an index is out of range.
  [[nodiscard]] double StepCost(int previous, int action) const;
  /// Sum of StepCost along `actions`, starting from the start pose.
  [[nodiscard]] double PlanCost(const std::vector<int>& actions) const;
  [[nodiscard]] int num_actions() const { return num_actions_; }

  /// Calibrated constants (see sim/README.md for where they come from).
  /// Drone: control steps a leg takes beyond 48 Hz x the profile time.
  static constexpr double kDroneLegOffset = -9.0;
  /// Tabletop: control steps each moving phase takes beyond its carrot.
  static constexpr double kArmPhaseOffset = 1.4;

 private:
  int num_actions_{0};
  std::vector<double> cost_;  // (num_actions_ + 1) rows, row 0 = start
};

}  // namespace selp::domain
