/// @file
/// A Crazyflie 2.x (CF2X) quadrotor as an ODE rigid body, flown by the
/// DSL cascaded PID of gym-pybullet-drones (position -> attitude -> mixer)
/// at 48 Hz over 240 Hz physics (docs/simulation.md). The ODE world is private
/// to each DroneFlight, so flights in different threads are independent.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "selp/domain/environment.h"

namespace selp::sim {

using domain::Vec3;

/// CF2X parameters (gym-pybullet-drones cf2x.urdf; g = 9.8).
struct DroneParams {
  double mass{0.027};                             // kg
  double arm{0.0397};                             // m, centre to motor
  double ixx{1.4e-5}, iyy{1.4e-5}, izz{2.17e-5};  // kg m^2
  double kf{3.16e-10};                            // N / RPM^2
  double km{7.94e-12};                            // N m / RPM^2
  double thrust_to_weight{2.25};
  double gravity{9.8};            // m/s^2
  double collision_radius{0.06};  // m, cylinder
  double collision_height{0.025};
  double max_tilt_rad{1.3962634};  // 80 degrees: beyond is a crash

  [[nodiscard]] double HoverRpm() const;
  [[nodiscard]] double MaxRpm() const;
};

struct DroneState {
  Vec3 position{};
  Vec3 velocity{};                               // world frame, m/s
  std::array<double, 4> quaternion{1, 0, 0, 0};  // w, x, y, z
  Vec3 rpy{};  // roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll)
};

/// DSLPIDControl (gym-pybullet-drones control/DSLPIDControl.py) for CF2X.
/// Thread safety: a plain object; one per flight.
class DslPidController {
 public:
  explicit DslPidController(const DroneParams& params = {});

  /// Motor RPMs (motors 0..3) for one control period `dt`.
  std::array<double, 4> Compute(double dt, const DroneState& state,
                                const Vec3& target_position,
                                const Vec3& target_velocity, double target_yaw);
  void Reset();

 private:
  DroneParams params_;
  Vec3 integral_position_{};
  Vec3 integral_attitude_{};
  Vec3 last_rpy_{};
};

/// An axis-aligned static obstacle (floor slab, wall).
struct StaticBox {
  Vec3 centre{};
  Vec3 size{};
  std::string name;
};

/// One drone in its own ODE world: a ground plane at z = 0, optional static
/// boxes, and the controller. Starts level at rest at `start`, motors at
/// hover speed (gym-pybullet-drones' examples start at 0 RPM instead).
/// Thread safety: one flight per thread; different flights are independent.
class DroneFlight {
 public:
  DroneFlight(const Vec3& start, const std::vector<StaticBox>& obstacles,
              const DroneParams& params = {});
  ~DroneFlight();
  DroneFlight(const DroneFlight&) = delete;
  DroneFlight& operator=(const DroneFlight&) = delete;

  /// One 48 Hz control step: computes the RPMs for the target, then runs 5
  /// physics steps (240 Hz). Returns false once the drone has crashed
  /// (then crash_reason() says why and further steps do nothing).
  bool Step(const Vec3& target_position, const Vec3& target_velocity,
            double target_yaw = 0);

  [[nodiscard]] DroneState state() const;
  [[nodiscard]] bool crashed() const { return !crash_reason_.empty(); }
  [[nodiscard]] const std::string& crash_reason() const {
    return crash_reason_;
  }
  [[nodiscard]] int control_steps() const { return control_steps_; }
  [[nodiscard]] double time() const;  // simulated seconds
  [[nodiscard]] const std::array<double, 4>& rpm() const { return rpm_; }

 private:
  struct Ode;
  void PhysicsStep();

  DroneParams params_;
  DslPidController controller_;
  std::unique_ptr<Ode> ode_;
  std::array<double, 4> rpm_{};
  std::string crash_reason_;
  int control_steps_{0};
};

}  // namespace selp::sim
