#include "selp/sim/kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

namespace selp::sim {
namespace {

using domain::motion::kIiwaAlpha;
using domain::motion::kIiwaD;
using domain::motion::kIiwaLimit;
using domain::motion::kToolLength;
using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

Matrix3d ToEigen(const Mat3& m) {
  Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

Mat3 FromEigen(const Matrix3d& r) {
  return {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1),
          r(1, 2), r(2, 0), r(2, 1), r(2, 2)};
}

// Joint axes and origins of the DH chain (z_{i-1}, o_{i-1}) and the tool.
struct Chain {
  std::array<Vector3d, 7> axis;
  std::array<Vector3d, 7> origin;
  Vector3d tool;
  Matrix3d rotation;
};

Chain ForwardChain(const domain::Vec3& base, const Joints& q) {
  Chain c;
  Matrix3d r = Matrix3d::Identity();
  Vector3d p(base[0], base[1], base[2]);
  for (int i = 0; i < 7; ++i) {
    c.axis[std::size_t(i)] = r.col(2);
    c.origin[std::size_t(i)] = p;
    const double cq = std::cos(q[std::size_t(i)]),
                 sq = std::sin(q[std::size_t(i)]);
    const double ca = std::cos(kIiwaAlpha[std::size_t(i)]),
                 sa = std::sin(kIiwaAlpha[std::size_t(i)]);
    Matrix3d joint;
    joint << cq, -sq * ca, sq * sa, sq, cq * ca, -cq * sa, 0, sa, ca;
    p += r.col(2) * kIiwaD[std::size_t(i)];
    r = r * joint;
  }
  c.tool = p + r.col(2) * kToolLength;
  c.rotation = r;
  return c;
}

// Angle-axis vector of `r` (rotation angle times unit axis).
Vector3d RotationVector(const Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Matrix3d Rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3d::UnitX()))
      .toRotationMatrix();
}

struct UrdfJoint {
  Vector3d xyz;
  Vector3d rpy;
  double mass;
  Vector3d com;
  Vector3d inertia;
};

// kuka_iiwa/model.urdf (docs/simulation.md, "iiwa kinematics").
const std::array<UrdfJoint, 7>& UrdfTable() {
  static const std::array<UrdfJoint, 7> table{{
      {{0, 0, 0.1575}, {0, 0, 0}, 4.0, {0, -0.03, 0.12}, {0.1, 0.09, 0.02}},
      {{0, 0, 0.2025},
       {kPi / 2, 0, kPi},
       4.0,
       {0.0003, 0.059, 0.042},
       {0.05, 0.018, 0.044}},
      {{0, 0.2045, 0},
       {kPi / 2, 0, kPi},
       3.0,
       {0, 0.03, 0.13},
       {0.08, 0.075, 0.01}},
      {{0, 0, 0.2155},
       {kPi / 2, 0, 0},
       2.7,
       {0, 0.067, 0.034},
       {0.03, 0.01, 0.029}},
      {{0, 0.1845, 0},
       {-kPi / 2, kPi, 0},
       1.7,
       {0.0001, 0.021, 0.076},
       {0.02, 0.018, 0.005}},
      {{0, 0, 0.2155},
       {kPi / 2, 0, 0},
       1.8,
       {0, 0.0006, 0.0004},
       {0.005, 0.0036, 0.0047}},
      {{0, 0.081, 0},
       {-kPi / 2, kPi, 0},
       0.3,
       {0, 0, 0.02},
       {0.001, 0.001, 0.001}},
  }};
  return table;
}

}  // namespace

Pose IiwaForward(const domain::Vec3& base, const Joints& q) {
  const Chain c = ForwardChain(base, q);
  return {{c.tool.x(), c.tool.y(), c.tool.z()}, FromEigen(c.rotation)};
}

IkResult IiwaInverse(const domain::Vec3& base, const Pose& target,
                     const Joints& seed, const IkOptions& options) {
  const Vector3d p_target(target.position[0], target.position[1],
                          target.position[2]);
  const Matrix3d r_target = ToEigen(target.rotation);
  IkResult result;
  result.q = seed;
  for (std::size_t j = 0; j < 7; ++j) {
    result.q[j] = std::clamp(result.q[j], -kIiwaLimit[j], kIiwaLimit[j]);
  }
  const int rows = options.orientation ? 6 : 3;
  for (int iteration = 0;; ++iteration) {
    const Chain c = ForwardChain(base, result.q);
    const Vector3d e_p = p_target - c.tool;
    const Vector3d e_r = RotationVector(r_target * c.rotation.transpose());
    result.position_error = e_p.norm();
    result.orientation_error = e_r.norm();
    result.iterations = iteration;
    result.converged =
        result.position_error <= options.position_tolerance &&
        (!options.orientation ||
         result.orientation_error <= options.orientation_tolerance);
    const bool done =
        result.converged && (!options.rest.has_value() || iteration > 0);
    if (done || iteration >= options.max_iterations) break;
    Eigen::Matrix<double, 6, 7> jacobian;
    for (std::size_t i = 0; i < 7; ++i) {
      jacobian.block<3, 1>(0, int(i)) = c.axis[i].cross(c.tool - c.origin[i]);
      jacobian.block<3, 1>(3, int(i)) = c.axis[i];
    }
    Eigen::Matrix<double, 6, 1> error;
    error << e_p, e_r;
    const auto j = jacobian.topRows(rows);
    const Eigen::MatrixXd jjt =
        j * j.transpose() +
        options.damping * Eigen::MatrixXd::Identity(rows, rows);
    const Eigen::LDLT<Eigen::MatrixXd> solver(jjt);
    const Eigen::VectorXd y = solver.solve(error.topRows(rows));
    Eigen::Matrix<double, 7, 1> dq = j.transpose() * y;
    if (options.rest && iteration == 0) {
      // Null-space pull (first iteration only: the damped projector is
      // inexact, the later iterations remove its task error): (I - J+ J) k
      // (rest - q), J+ = J^T (J J^T + l I)^-1.
      Eigen::Matrix<double, 7, 1> pull;
      for (std::size_t i = 0; i < 7; ++i) {
        pull(int(i)) = options.null_gain * ((*options.rest)[i] - result.q[i]);
      }
      const Eigen::VectorXd jp = j * pull;
      dq += pull - j.transpose() * solver.solve(jp);
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > options.max_step) dq *= options.max_step / largest;
    for (std::size_t i = 0; i < 7; ++i) {
      result.q[i] =
          std::clamp(result.q[i] + dq(int(i)), -kIiwaLimit[i], kIiwaLimit[i]);
    }
  }
  return result;
}

Joints IiwaRestPose(double yaw) {
  return {
      std::clamp(yaw, -kIiwaLimit[0], kIiwaLimit[0]), 0.8, 0, -1.6, 0, 0.7, 0};
}

std::array<LinkFrame, 7> IiwaLinkFrames(const domain::Vec3& base,
                                        const Joints& q) {
  std::array<LinkFrame, 7> links;
  Matrix3d r = Matrix3d::Identity();
  Vector3d p(base[0], base[1], base[2]);
  for (std::size_t i = 0; i < 7; ++i) {
    const UrdfJoint& joint = UrdfTable()[i];
    p += r * joint.xyz;
    r = r * Rpy(joint.rpy.x(), joint.rpy.y(), joint.rpy.z()) *
        Eigen::AngleAxisd(q[i], Vector3d::UnitZ()).toRotationMatrix();
    LinkFrame& link = links[i];
    link.frame = {{p.x(), p.y(), p.z()}, FromEigen(r)};
    link.com = {joint.com.x(), joint.com.y(), joint.com.z()};
    link.mass = joint.mass;
    link.inertia = {joint.inertia.x(), joint.inertia.y(), joint.inertia.z()};
  }
  return links;
}

}  // namespace selp::sim
