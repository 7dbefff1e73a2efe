#include "selp/sim/kinematics.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "selp/domain/cost_model.h"
#include "selp/sim/scenarios.h"

namespace selp::sim {
namespace {

using domain::Vec3;
using domain::motion::kIiwaLimit;

double Distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) +
                   (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

Joints RandomJoints(std::mt19937_64& rng, double fraction) {
  Joints q;
  for (std::size_t i = 0; i < 7; ++i) {
    const double u = double(rng() >> 11) * 0x1.0p-53;
    q[i] = (2 * u - 1) * fraction * kIiwaLimit[i];
  }
  return q;
}

TEST(IiwaKinematicsTest, ReferencePoses) {
  // q = 0: flange at 1.261 m (docs/simulation.md), tool tip 0.10 m further up.
  const Pose zero = IiwaForward({0, 0, 0}, {});
  EXPECT_NEAR(zero.position[0], 0, 1e-12);
  EXPECT_NEAR(zero.position[1], 0, 1e-12);
  EXPECT_NEAR(zero.position[2], 1.361, 1e-12);
  // kuka.py's start pose: flange at (0.532, -0.001, 0.496), tool down.
  const Pose start =
      IiwaForward({0, 0, 0}, {0.006418, 0.413184, -0.011401, -1.589317,
                              0.005379, 1.137684, -0.006539});
  EXPECT_NEAR(start.position[0], 0.532, 1e-3);
  EXPECT_NEAR(start.position[1], -0.001, 1e-3);
  EXPECT_NEAR(start.position[2], 0.496 - 0.10, 1e-3);
  EXPECT_NEAR(start.rotation[8], -1, 1e-3);  // tool z points down
}

TEST(IiwaKinematicsTest, UrdfChainMatchesDhTable) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Joints q = RandomJoints(rng, 1.0);
    const Vec3 base{0.1, -0.2, 0.05};
    const Pose tool = IiwaForward(base, q);
    const LinkFrame flange = IiwaLinkFrames(base, q)[6];
    for (std::size_t k = 0; k < 9; ++k) {
      EXPECT_NEAR(flange.frame.rotation[k], tool.rotation[k], 1e-12);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const double tip =
          flange.frame.position[k] + 0.10 * flange.frame.rotation[3 * k + 2];
      EXPECT_NEAR(tip, tool.position[k], 1e-12);
    }
  }
}

TEST(IiwaKinematicsTest, CoreForwardKinematicsAgrees) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Joints q = RandomJoints(rng, 1.0);
    const Pose a = IiwaForward({0, 0, 0.1}, q);
    const domain::motion::ToolPose b =
        domain::motion::IiwaToolPose({0, 0, 0.1}, q);
    EXPECT_LT(Distance(a.position, b.position), 1e-12);
    EXPECT_LT(domain::motion::RotationAngle(a.rotation, b.rotation), 1e-7);
  }
}

TEST(IiwaKinematicsTest, InverseKinematicsReachesRandomPoses) {
  std::mt19937_64 rng(13);
  int solved = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Joints truth = RandomJoints(rng, 0.7);
    const Pose target = IiwaForward({0, 0, 0}, truth);
    Joints seed = truth;
    for (double& q : seed) q += 0.2 * (double(rng() >> 11) * 0x1.0p-53 - 0.5);
    IkOptions options;
    options.position_tolerance = 1e-5;
    const IkResult r = IiwaInverse({0, 0, 0}, target, seed, options);
    if (!r.converged) continue;
    ++solved;
    const Pose reached = IiwaForward({0, 0, 0}, r.q);
    EXPECT_LT(Distance(reached.position, target.position), 1e-4);
    EXPECT_LT(domain::motion::RotationAngle(reached.rotation, target.rotation),
              8.7e-3);
  }
  EXPECT_GE(solved, 45);  // a few seeds sit next to singularities
}

// Every grasp and pre-grasp pose of the generated scenes (racks and boxes, at
// the grasp height and 0.15 m above; docs/simulation.md, "Tabletop scene").
TEST(IiwaKinematicsTest, SceneTargetsAreReachableToATenthOfAMillimetre) {
  const domain::Environment env = GenerateTabletopScene(3);
  std::vector<Pose> targets;
  for (const domain::Block& b : env.blocks) {
    const double yaw = std::atan2(b.position[1], b.position[0]);
    for (double dz : {0.02, 0.17}) {
      targets.push_back({{b.position[0], b.position[1], b.position[2] + dz},
                         domain::motion::ToolDown(yaw)});
    }
  }
  for (const domain::Box& b : env.boxes) {
    const double yaw = std::atan2(b.position[1], b.position[0]);
    for (double dz : {0.06, 0.35}) {
      targets.push_back({{b.position[0], b.position[1], b.position[2] + dz},
                         domain::motion::ToolDown(yaw)});
    }
  }
  for (const Pose& target : targets) {
    const double yaw = std::atan2(target.position[1], target.position[0]);
    IkOptions options;
    options.rest = IiwaRestPose(yaw);
    const IkResult r =
        IiwaInverse({0, 0, 0}, target, IiwaRestPose(yaw), options);
    ASSERT_TRUE(r.converged) << target.position[0] << " " << target.position[1]
                             << " " << target.position[2];
    EXPECT_LT(Distance(IiwaForward({0, 0, 0}, r.q).position, target.position),
              1e-4);
    for (std::size_t i = 0; i < 7; ++i) {
      EXPECT_LE(std::fabs(r.q[i]), kIiwaLimit[i]);
    }
  }
}

TEST(IiwaKinematicsTest, UnreachableTargetFailsWithinTheIterationBudget) {
  IkOptions options;
  options.max_iterations = 50;
  const IkResult r =
      IiwaInverse({0, 0, 0}, {{2.0, 0, 0.3}, domain::motion::ToolDown(0)},
                  IiwaRestPose(0), options);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 50);
  EXPECT_GT(r.position_error, 0.5);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_LE(std::fabs(r.q[i]), kIiwaLimit[i]);
  }
}

}  // namespace
}  // namespace selp::sim
