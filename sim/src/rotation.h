// Small rotation helpers on plain arrays (no Eigen), used by the drone.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "selp/domain/environment.h"

namespace selp::sim::internal {

using domain::Vec3;
using Mat3d = std::array<std::array<double, 3>, 3>;

/// Rotation matrix of a unit quaternion (w, x, y, z).
inline Mat3d QuaternionToMatrix(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {
      {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
       {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
       {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

/// Roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll) (PyBullet).
inline Vec3 MatrixToRpy(const Mat3d& r) {
  return {std::atan2(r[2][1], r[2][2]),
          std::asin(std::clamp(-r[2][0], -1.0, 1.0)),
          std::atan2(r[1][0], r[0][0])};
}

inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
          a[0] * b[1] - a[1] * b[0]};
}

inline double Norm(const Vec3& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

inline Vec3 Sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

}  // namespace selp::sim::internal
