// DSLPIDControl of gym-pybullet-drones (control/DSLPIDControl.py), CF2X
// only (docs/simulation.md, "Drone PID").
#include <algorithm>
#include <cmath>
#include <numbers>

#include "selp/sim/drone.h"

#include "rotation.h"

namespace selp::sim {
namespace {

constexpr Vec3 kPForce{0.4, 0.4, 1.25};
constexpr Vec3 kIForce{0.05, 0.05, 0.05};
constexpr Vec3 kDForce{0.2, 0.2, 0.5};
constexpr Vec3 kPTorque{70000.0, 70000.0, 60000.0};
constexpr Vec3 kITorque{0.0, 0.0, 500.0};
constexpr Vec3 kDTorque{20000.0, 20000.0, 12000.0};
constexpr double kPwmToRpmScale = 0.2685;
constexpr double kPwmToRpmConst = 4070.3;
constexpr double kMinPwm = 20000.0;
constexpr double kMaxPwm = 65535.0;
// Rows: motors 0..3; columns: roll, pitch, yaw torque (CF2X).
constexpr double kMixer[4][3] = {
    {-0.5, -0.5, -1.0}, {-0.5, 0.5, 1.0}, {0.5, 0.5, -1.0}, {0.5, -0.5, 1.0}};

double WrapPi(double a) {
  constexpr double kPi = std::numbers::pi;
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace

double DroneParams::HoverRpm() const {
  return std::sqrt(mass * gravity / (4 * kf));
}

double DroneParams::MaxRpm() const {
  return std::sqrt(thrust_to_weight * mass * gravity / (4 * kf));
}

DslPidController::DslPidController(const DroneParams& params)
    : params_(params) {}

void DslPidController::Reset() {
  integral_position_ = {};
  integral_attitude_ = {};
  last_rpy_ = {};
}

std::array<double, 4> DslPidController::Compute(double dt,
                                                const DroneState& state,
                                                const Vec3& target_position,
                                                const Vec3& target_velocity,
                                                double target_yaw) {
  using internal::Mat3d;
  const Mat3d r = internal::QuaternionToMatrix(state.quaternion);

  // Position loop: desired thrust vector and attitude.
  Vec3 thrust_vector{};
  for (int i = 0; i < 3; ++i) {
    const double pos_e = target_position[i] - state.position[i];
    const double vel_e = target_velocity[i] - state.velocity[i];
    const double limit = i == 2 ? 0.15 : 2.0;
    integral_position_[i] =
        std::clamp(integral_position_[i] + pos_e * dt, -limit, limit);
    thrust_vector[i] = kPForce[i] * pos_e + kIForce[i] * integral_position_[i] +
                       kDForce[i] * vel_e;
  }
  thrust_vector[2] += params_.mass * params_.gravity;
  const double scalar_thrust =
      std::max(0.0, thrust_vector[0] * r[0][2] + thrust_vector[1] * r[1][2] +
                        thrust_vector[2] * r[2][2]);
  const double thrust_pwm =
      (std::sqrt(scalar_thrust / (4 * params_.kf)) - kPwmToRpmConst) /
      kPwmToRpmScale;
  const double norm = std::sqrt(thrust_vector[0] * thrust_vector[0] +
                                thrust_vector[1] * thrust_vector[1] +
                                thrust_vector[2] * thrust_vector[2]);
  Vec3 z_d = norm > 0 ? Vec3{thrust_vector[0] / norm, thrust_vector[1] / norm,
                             thrust_vector[2] / norm}
                      : Vec3{0, 0, 1};
  const Vec3 x_c{std::cos(target_yaw), std::sin(target_yaw), 0};
  Vec3 y_d = internal::Cross(z_d, x_c);
  const double y_norm =
      std::sqrt(y_d[0] * y_d[0] + y_d[1] * y_d[1] + y_d[2] * y_d[2]);
  if (y_norm > 0) {
    for (double& v : y_d) v /= y_norm;
  } else {
    y_d = {0, 1, 0};
  }
  const Vec3 x_d = internal::Cross(y_d, z_d);
  Mat3d rd{};
  for (int i = 0; i < 3; ++i) {
    rd[i][0] = x_d[i];
    rd[i][1] = y_d[i];
    rd[i][2] = z_d[i];
  }

  // Attitude loop: rotation error E = Rd^T R - R^T Rd, vee map.
  Mat3d e{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double a = 0, b = 0;
      for (int k = 0; k < 3; ++k) {
        a += rd[k][i] * r[k][j];
        b += r[k][i] * rd[k][j];
      }
      e[i][j] = a - b;
    }
  }
  const Vec3 rot_e{e[2][1], e[0][2], e[1][0]};
  Vec3 torque{};
  for (int i = 0; i < 3; ++i) {
    // Rates from the finite difference of the Euler angles (as DSLPID),
    // unwrapped at +-pi; target rates are zero.
    const double rate_e = -WrapPi(state.rpy[i] - last_rpy_[i]) / dt;
    last_rpy_[i] = state.rpy[i];
    const double limit = i == 2 ? 1500.0 : 1.0;
    integral_attitude_[i] =
        std::clamp(integral_attitude_[i] - rot_e[i] * dt, -limit, limit);
    torque[i] = std::clamp(-kPTorque[i] * rot_e[i] + kDTorque[i] * rate_e +
                               kITorque[i] * integral_attitude_[i],
                           -3200.0, 3200.0);
  }
  std::array<double, 4> rpm{};
  for (int m = 0; m < 4; ++m) {
    const double pwm =
        std::clamp(thrust_pwm + kMixer[m][0] * torque[0] +
                       kMixer[m][1] * torque[1] + kMixer[m][2] * torque[2],
                   kMinPwm, kMaxPwm);
    rpm[m] = kPwmToRpmScale * pwm + kPwmToRpmConst;
  }
  return rpm;
}

}  // namespace selp::sim
