/// @file
/// KUKA LBR iiwa kinematics (pybullet_data kuka_iiwa/model.urdf,
/// docs/simulation.md): forward kinematics from the standard DH table plus a
/// 0.10 m tool, damped-least-squares inverse kinematics (Eigen), and the URDF
/// link frames and inertias the ODE arm is built from. Pure functions;
/// thread-safe.
#pragma once

#include <array>
#include <optional>

#include "selp/domain/cost_model.h"
#include "selp/domain/environment.h"

namespace selp::sim {

using Joints = std::array<double, 7>;
using domain::motion::Mat3;  // row-major

struct Pose {
  domain::Vec3 position{};
  Mat3 rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

/// Tool-tip pose for joint angles `q`, arm base at `base`.
Pose IiwaForward(const domain::Vec3& base, const Joints& q);

struct IkOptions {
  double damping{1e-3};  // lambda^2 of (J J^T + lambda^2 I)
  int max_iterations{100};
  double position_tolerance{1e-4};       // m
  double orientation_tolerance{8.7e-3};  // rad (0.5 degrees)
  double max_step{0.785398};             // rad per iteration (45 degrees)
  bool orientation{true};                // false: position only
  /// When set, the first iteration also pulls the joints towards `rest` in
  /// the task's null space (gain `null_gain`); at least one iteration runs.
  /// Called every control step, the pull keeps the arm's elbow natural.
  std::optional<Joints> rest;
  double null_gain{0.1};
};

struct IkResult {
  Joints q{};
  double position_error{0};     // m
  double orientation_error{0};  // rad
  int iterations{0};
  bool converged{false};
};

/// Solves for joints putting the tool tip at `target`, starting from `seed`
/// (warm start), within the joint limits (kIiwaLimit).
IkResult IiwaInverse(const domain::Vec3& base, const Pose& target,
                     const Joints& seed, const IkOptions& options = {});

/// A natural tool-down configuration facing azimuth `yaw` (rad), used as
/// the IK rest pose and seed: J1 = yaw, elbow up, wrist over the tool.
Joints IiwaRestPose(double yaw);

/// A link of the URDF model: its frame at the given joints, and its mass
/// properties in that frame (COM offset, principal inertia).
struct LinkFrame {
  Pose frame;          // world pose of link i's frame (joint i's axis = z)
  domain::Vec3 com{};  // centre of mass in the link frame
  double mass{0};
  domain::Vec3 inertia{};  // ixx, iyy, izz about the COM, link axes
};

/// Links 1..7 of the URDF chain at `q` (index 0 = link 1).
std::array<LinkFrame, 7> IiwaLinkFrames(const domain::Vec3& base,
                                        const Joints& q);

}  // namespace selp::sim
