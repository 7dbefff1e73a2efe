#include "selp/domain/cost_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "selp/common/check.h"
#include "selp/domain/domain.h"

namespace selp::domain {
namespace motion {
namespace {

double Distance(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

Mat3 Multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += a[3 * i + k] * b[3 * k + j];
      c[3 * i + j] = sum;
    }
  }
  return c;
}

}  // namespace

double TrapezoidDuration(double distance, double v_max, double a_max) {
  if (distance <= 0) return 0;
  if (distance <= v_max * v_max / a_max) {
    return 2 * std::sqrt(distance / a_max);
  }
  return distance / v_max + v_max / a_max;
}

ProfileState TrapezoidAt(double distance, double v_max, double a_max,
                         double t) {
  if (distance <= 0 || t <= 0) return {t <= 0 ? 0.0 : distance, 0.0};
  const double t_accel = std::min(v_max / a_max, std::sqrt(distance / a_max));
  const double v_peak = a_max * t_accel;
  const double d_accel = 0.5 * a_max * t_accel * t_accel;
  const double t_total = 2 * t_accel + (distance - 2 * d_accel) / v_peak;
  if (t >= t_total) return {distance, 0.0};
  if (t < t_accel) return {0.5 * a_max * t * t, a_max * t};
  if (t < t_total - t_accel) {
    return {d_accel + v_peak * (t - t_accel), v_peak};
  }
  const double tau = t_total - t;
  return {distance - 0.5 * a_max * tau * tau, a_max * tau};
}

Vec3 ArcPoint(const Vec3& from, const Vec3& to, const Vec3& base, double s) {
  const double fx = from[0] - base[0], fy = from[1] - base[1];
  const double tx = to[0] - base[0], ty = to[1] - base[1];
  const double r0 = std::hypot(fx, fy), r1 = std::hypot(tx, ty);
  constexpr double kAxis = 1e-6;  // azimuth undefined on the base axis
  double phi1 = r1 > kAxis ? std::atan2(ty, tx) : 0.0;
  double phi0 = r0 > kAxis ? std::atan2(fy, fx) : phi1;
  if (r1 <= kAxis) phi1 = phi0;
  // Azimuths stay in (-pi, pi]: the path never swings behind the base,
  // where the first joint (limits +-170 degrees) cannot turn through.
  const double phi = phi0 + s * (phi1 - phi0);
  const double r = r0 + s * (r1 - r0);
  return {base[0] + r * std::cos(phi), base[1] + r * std::sin(phi),
          from[2] + s * (to[2] - from[2])};
}

double ArcLength(const Vec3& from, const Vec3& to, const Vec3& base) {
  constexpr int kSegments = 64;
  double length = 0;
  Vec3 previous = from;
  for (int i = 1; i <= kSegments; ++i) {
    const Vec3 p = ArcPoint(from, to, base, double(i) / kSegments);
    length += Distance(previous, p);
    previous = p;
  }
  return length;
}

ToolPose IiwaToolPose(const Vec3& base, const std::array<double, 7>& q) {
  // Accumulate R (row-major) and p through Rz(q) Tz(d) Rx(alpha).
  Mat3 r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 p = base;
  for (int i = 0; i < 7; ++i) {
    const double cq = std::cos(q[i]), sq = std::sin(q[i]);
    const double ca = std::cos(kIiwaAlpha[i]), sa = std::sin(kIiwaAlpha[i]);
    const Mat3 joint{cq, -sq * ca, sq * sa, sq, cq * ca, -cq * sa, 0, sa, ca};
    // Translation d along the rotated z (Rz(q) leaves z unchanged).
    for (int k = 0; k < 3; ++k) p[k] += r[3 * k + 2] * kIiwaD[i];
    r = Multiply(r, joint);
  }
  for (int k = 0; k < 3; ++k) p[k] += r[3 * k + 2] * kToolLength;
  return {p, r};
}

Mat3 ToolDown(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  // Rz(yaw) * diag(-1, 1, -1).
  return {-c, -s, 0, -s, c, 0, 0, 0, -1};
}

double RotationAngle(const Mat3& a, const Mat3& b) {
  double trace = 0;  // trace(a^T b)
  for (int i = 0; i < 9; ++i) trace += a[i] * b[i];
  return std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0));
}

Vec3 GraspPoint(const Vec3& block_centre, double edge) {
  return {block_centre[0], block_centre[1], block_centre[2] + edge / 2};
}

const char* PhaseName(ArmPhase::Kind kind) {
  switch (kind) {
    case ArmPhase::Kind::kApproach:
      return "approach";
    case ArmPhase::Kind::kDescend:
      return "descend";
    case ArmPhase::Kind::kGrasp:
      return "grasp";
    case ArmPhase::Kind::kLift:
      return "lift";
    case ArmPhase::Kind::kTransfer:
      return "transfer";
    case ArmPhase::Kind::kLower:
      return "lower";
    case ArmPhase::Kind::kRelease:
      return "release";
    case ArmPhase::Kind::kRetreat:
      return "retreat";
  }
  return "?";
}

std::array<ArmPhase, 8> MovePhases(const Vec3& base, const Vec3& block_centre,
                                   const Vec3& place_centre, double edge) {
  using Kind = ArmPhase::Kind;
  const Vec3 grasp = GraspPoint(block_centre, edge);
  Vec3 place = GraspPoint(place_centre, edge);
  place[2] += kPlaceClearance;  // released just above its resting place
  const double z_travel =
      std::max({base[2] + kSafeHeight, grasp[2] + kApproachHeight,
                place[2] + kApproachHeight});
  const double pick_yaw =
      std::atan2(block_centre[1] - base[1], block_centre[0] - base[0]);
  const double place_yaw =
      std::atan2(place_centre[1] - base[1], place_centre[0] - base[0]);
  const Vec3 above_block{grasp[0], grasp[1], grasp[2] + kApproachHeight};
  const Vec3 lifted{grasp[0], grasp[1], z_travel};
  const Vec3 above_place{place[0], place[1], z_travel};
  return {{
      {Kind::kApproach, above_block, pick_yaw, true, 0},
      {Kind::kDescend, grasp, pick_yaw, false, 0},
      {Kind::kGrasp, grasp, pick_yaw, false, kHoldSteps},
      {Kind::kLift, lifted, pick_yaw, false, 0},
      {Kind::kTransfer, above_place, place_yaw, true, 0},
      {Kind::kLower, place, place_yaw, false, 0},
      {Kind::kRelease, place, place_yaw, false, kHoldSteps},
      {Kind::kRetreat, above_place, place_yaw, false, 0},
  }};
}

double PhaseDuration(double path_length, double turn_angle) {
  return std::max(path_length / kCarrotSpeed, turn_angle / kToolTurnRate);
}

}  // namespace motion

CostModel::CostModel(const Environment& env)
    : num_actions_(static_cast<int>(env.ActionIds().size())),
      cost_(DomainOf(env).StepCosts(env)) {
  SELP_THROW_UNLESS(cost_.size() == static_cast<std::size_t>(num_actions_ + 1) *
                                        static_cast<std::size_t>(num_actions_),
                    cost_.size(), num_actions_);
}

double CostModel::StepCost(int previous, int action) const {
  SELP_THROW_UNLESS(previous >= -1 && previous < num_actions_ && action >= 0 &&
                        action < num_actions_,
                    previous, action, num_actions_);
  return cost_[static_cast<std::size_t>(previous + 1) *
                   static_cast<std::size_t>(num_actions_) +
               static_cast<std::size_t>(action)];
}

double CostModel::PlanCost(const std::vector<int>& actions) const {
  double total = 0;
  int previous = -1;
  for (int action : actions) {
    total += StepCost(previous, action);
    previous = action;
  }
  return total;
}

}  // namespace selp::domain
