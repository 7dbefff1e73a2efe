// TabletopManip in ODE (docs/simulation.md): the iiwa as 7 bodies on hinge
// velocity motors (no collision geometry), the blocks as dynamic boxes on
// static pedestals, the boxes as static floors and walls, grasping by a
// fixed joint. Each plan step is the 8-phase move of cost_model.h, tracked
// by a Cartesian carrot, DLS IK at 48 Hz and joint motors at 240 Hz.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "selp/domain/cost_model.h"
#include "selp/sim/kinematics.h"

#include "ode_world.h"
#include "runners.h"

namespace selp::sim::internal {
namespace {

using domain::Vec3;
using namespace domain::motion;

constexpr double kBlockMass = 0.05;  // kg
constexpr double kFriction = 0.8;
constexpr double kMotorForce = 300.0;   // N m (FMax)
constexpr double kMotorGain = 0.3;      // PyBullet positionGain
constexpr double kMaxJointSpeed = 1.5;  // rad/s
constexpr double kJointDamping = 0.5;   // N m s (URDF <dynamics damping>)
constexpr double kPedestalSide = 0.06;
constexpr double kWall = 0.01;       // box wall and floor thickness
constexpr double kRestSpeed = 0.05;  // m/s, a block at rest

std::string Format(const char* format, double a = 0, double b = 0,
                   double c = 0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

double Distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) +
                   (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

Eigen::Quaterniond ToQuaternion(const Mat3& m) {
  Eigen::Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return Eigen::Quaterniond(r);
}

Mat3 FromQuaternion(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1),
          r(1, 2), r(2, 0), r(2, 1), r(2, 2)};
}

void SetBodyPose(dBodyID body, const Vec3& p, const Mat3& r) {
  dBodySetPosition(body, p[0], p[1], p[2]);
  dMatrix3 m = {r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0};
  dBodySetRotation(body, m);
}

// Link body origin = link frame origin + R * com (ODE needs the COM there).
Vec3 LinkCom(const LinkFrame& link) {
  const Mat3& r = link.frame.rotation;
  Vec3 p = link.frame.position;
  for (int i = 0; i < 3; ++i) {
    p[std::size_t(i)] += r[3 * std::size_t(i)] * link.com[0] +
                         r[3 * std::size_t(i) + 1] * link.com[1] +
                         r[3 * std::size_t(i) + 2] * link.com[2];
  }
  return p;
}

class ArmScene {
 public:
  ArmScene(const domain::Environment& env, const TabletopLayout& layout)
      : env_(env), world_() {
    dWorldID w = world_.world;
    dWorldSetGravity(w, 0, 0, -9.8);
    // Hash space: deterministic for a fixed insertion order, and cheaper
    // than all-pairs for ~50 geoms.
    dSpaceDestroy(world_.space);
    world_.space = dHashSpaceCreate(nullptr);
    dCreatePlane(world_.space, 0, 0, 1, 0);  // the table top, z = 0
    for (const StaticBox& b : layout.pedestals) AddStatic(b);
    for (const StaticBox& b : layout.box_parts) AddStatic(b);

    // The arm, built at q = 0 (hinge zero angles), then moved to its start.
    const Joints zero{};
    const auto links0 = IiwaLinkFrames(env.arm.base, zero);
    dBodyID parent = nullptr;
    for (std::size_t i = 0; i < 7; ++i) {
      const LinkFrame& link = links0[i];
      dBodyID body = dBodyCreate(w);
      dMass mass;
      dMassSetParameters(&mass, link.mass, 0, 0, 0, link.inertia[0],
                         link.inertia[1], link.inertia[2], 0, 0, 0);
      dBodySetMass(body, &mass);
      dBodySetAutoDisableFlag(body, 0);
      SetBodyPose(body, LinkCom(link), link.frame.rotation);
      dJointID hinge = dJointCreateHinge(w, nullptr);
      dJointAttach(hinge, body, parent);
      const Vec3& o = link.frame.position;
      const Mat3& r = link.frame.rotation;
      dJointSetHingeAnchor(hinge, o[0], o[1], o[2]);
      dJointSetHingeAxis(hinge, r[2], r[5], r[8]);
      dJointSetHingeParam(hinge, dParamLoStop, -kIiwaLimit[i]);
      dJointSetHingeParam(hinge, dParamHiStop, kIiwaLimit[i]);
      dJointSetHingeParam(hinge, dParamFMax, kMotorForce);
      dJointSetHingeParam(hinge, dParamVel, 0);
      links_[i] = body;
      hinges_[i] = hinge;
      parent = body;
    }
    const auto links = IiwaLinkFrames(env.arm.base, env.arm.joints);
    for (std::size_t i = 0; i < 7; ++i) {
      SetBodyPose(links_[i], LinkCom(links[i]), links[i].frame.rotation);
    }
    target_ = env.arm.joints;

    for (const domain::Block& block : env.blocks) {
      dBodyID body = dBodyCreate(w);
      dMass mass;
      const double e = domain::kDefaultBlockEdge;
      dMassSetBoxTotal(&mass, kBlockMass, e, e, e);
      dBodySetMass(body, &mass);
      dBodySetPosition(body, block.position[0], block.position[1],
                       block.position[2]);
      // Resting blocks sleep until something touches them (deterministic).
      dBodySetAutoDisableFlag(body, 1);
      dGeomID geom = dCreateBox(world_.space, e, e, e);
      dGeomSetBody(geom, body);
      blocks_.push_back(body);
    }
  }

  ~ArmScene() {
    if (grasp_ != nullptr) dJointDestroy(grasp_);
  }

  Joints q() const {
    Joints q;
    for (std::size_t i = 0; i < 7; ++i) q[i] = dJointGetHingeAngle(hinges_[i]);
    return q;
  }
  double JointSpeed() const {
    double sum = 0;
    for (std::size_t i = 0; i < 7; ++i) {
      const double r = dJointGetHingeAngleRate(hinges_[i]);
      sum += r * r;
    }
    return std::sqrt(sum);
  }
  Pose Tool() const { return IiwaForward(env_.arm.base, q()); }
  Vec3 BlockPosition(std::size_t i) const {
    const dReal* p = dBodyGetPosition(blocks_[i]);
    return {p[0], p[1], p[2]};
  }
  double BlockSpeed(std::size_t i) const {
    const dReal* v = dBodyGetLinearVel(blocks_[i]);
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  int held() const { return held_; }
  const Joints& target() const { return target_; }
  void set_target(const Joints& q) { target_ = q; }

  void Grasp(std::size_t block) {
    dBodyEnable(blocks_[block]);
    grasp_ = dJointCreateFixed(world_.world, nullptr);
    dJointAttach(grasp_, links_[6], blocks_[block]);
    dJointSetFixed(grasp_);
    held_ = int(block);
  }
  void Release() {
    if (grasp_ != nullptr) dJointDestroy(grasp_);
    grasp_ = nullptr;
    held_ = -1;
  }

  // One 48 Hz control period: 5 physics steps with velocity motors
  // q_dot* = clamp(kp (q* - q) / dt, +-v_max), recomputed every step (the
  // PyBullet POSITION_CONTROL constraint).
  void ControlStep() {
    for (int k = 0; k < kPhysicsPerControl; ++k) {
      for (std::size_t i = 0; i < 7; ++i) {
        const double angle = dJointGetHingeAngle(hinges_[i]);
        const double rate = dJointGetHingeAngleRate(hinges_[i]);
        const double v =
            std::clamp(kMotorGain * (target_[i] - angle) * kPhysicsHz,
                       -kMaxJointSpeed, kMaxJointSpeed);
        dJointSetHingeParam(hinges_[i], dParamVel, v);
        dJointAddHingeTorque(hinges_[i], -kJointDamping * rate);
      }
      dSpaceCollide(world_.space, this, &ArmScene::NearCallback);
      dWorldStep(world_.world, 1.0 / kPhysicsHz);
      dJointGroupEmpty(world_.contacts);
    }
  }

 private:
  void AddStatic(const StaticBox& b) {
    dGeomID g = dCreateBox(world_.space, b.size[0], b.size[1], b.size[2]);
    dGeomSetPosition(g, b.centre[0], b.centre[1], b.centre[2]);
  }

  static void NearCallback(void* data, dGeomID a, dGeomID b) {
    auto* scene = static_cast<ArmScene*>(data);
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    const bool awake_a = ba != nullptr && dBodyIsEnabled(ba);
    const bool awake_b = bb != nullptr && dBodyIsEnabled(bb);
    if (!awake_a && !awake_b) return;  // static or sleeping on both sides
    constexpr int kMaxContacts = 4;
    dContact contact[kMaxContacts];
    const int n =
        dCollide(a, b, kMaxContacts, &contact[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      contact[i].surface.mode =
          dContactApprox1 | dContactSoftCFM | dContactSoftERP;
      contact[i].surface.mu = kFriction;
      contact[i].surface.soft_cfm = 1e-5;
      contact[i].surface.soft_erp = 0.5;
      dJointID j = dJointCreateContact(scene->world_.world,
                                       scene->world_.contacts, &contact[i]);
      dJointAttach(j, ba, bb);
    }
  }

  const domain::Environment& env_;
  OdeWorld world_;
  std::array<dBodyID, 7> links_{};
  std::array<dJointID, 7> hinges_{};
  std::vector<dBodyID> blocks_;
  dJointID grasp_{nullptr};
  int held_{-1};
  Joints target_{};
};

// Where a block is put in its box: the first free cell of a 2 x 2 grid (or
// the centre of a small box), on top of whatever already lies there.
Vec3 PlaceCentre(const domain::Box& box, const std::vector<Vec3>& blocks,
                 std::size_t moving) {
  const double e = domain::kDefaultBlockEdge;
  std::vector<Vec3> cells;
  if (box.size[0] >= 3.5 * e && box.size[1] >= 3.5 * e) {
    for (double sy : {1.0, -1.0}) {
      for (double sx : {1.0, -1.0}) {
        cells.push_back({box.position[0] + sx * box.size[0] / 4,
                         box.position[1] + sy * box.size[1] / 4, 0});
      }
    }
  } else {
    cells.push_back({box.position[0], box.position[1], 0});
  }
  auto top_at = [&](const Vec3& cell) {
    double top = box.position[2];
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      if (i == moving) continue;
      const Vec3& b = blocks[i];
      if (std::hypot(b[0] - cell[0], b[1] - cell[1]) < 0.9 * e &&
          b[2] > box.position[2] - e) {
        top = std::max(top, b[2] + e / 2);
      }
    }
    return top;
  };
  for (const Vec3& cell : cells) {
    const double top = top_at(cell);
    if (top <= box.position[2] + 1e-3) {
      return {cell[0], cell[1], box.position[2] + e / 2};
    }
  }
  const Vec3& cell = cells.front();
  return {cell[0], cell[1], top_at(cell) + e / 2};
}

bool InsideBox(const domain::Box& box, const Vec3& p) {
  return std::fabs(p[0] - box.position[0]) < box.size[0] / 2 &&
         std::fabs(p[1] - box.position[1]) < box.size[1] / 2 &&
         p[2] > box.position[2] &&
         p[2] < box.position[2] + box.size[2] + domain::kDefaultBlockEdge;
}

class TabletopRun {
 public:
  TabletopRun(const domain::Environment& env, const SimulationOptions& options,
              std::vector<TrajectorySample>* samples)
      : env_(env),
        layout_(BuildTabletopLayout(env)),
        scene_(env, layout_),
        samples_(samples),
        budget_(long(std::floor(options.max_sim_time_s * kControlHz + 1e-9))) {
    const Pose tool = scene_.Tool();
    commanded_ = tool;
    Record();
  }

  // Runs the plan; fills `result` (legs, failure) and returns it.
  SimulationResult Run(const std::vector<int>& plan) {
    SimulationResult result;
    std::vector<bool> moved(env_.blocks.size(), false);
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const std::size_t block = std::size_t(plan[i]);
      const long before = steps_;
      phase_steps_.clear();
      if (!Move(block, &result)) {
        result.failed_step = int(i);
        break;
      }
      moved[block] = true;
      result.legs.push_back(
          {env_.blocks[block].id, int(steps_ - before), phase_steps_});
    }
    if (result.failure_reason.empty()) {
      for (std::size_t b = 0; b < env_.blocks.size(); ++b) {
        if (!moved[b]) continue;
        const domain::Box* box = env_.FindBox(env_.blocks[b].target);
        const Vec3 p = scene_.BlockPosition(b);
        if (!InsideBox(*box, p) || scene_.BlockSpeed(b) > kRestSpeed) {
          result.failure_reason = "misplaced";
          result.failure_detail =
              "block '" + env_.blocks[b].id + "' did not come to rest in '" +
              box->id + "'" +
              Format(" (it is at %.3f, %.3f, %.3f)", p[0], p[1], p[2]);
          break;
        }
      }
    }
    result.success = result.failure_reason.empty();
    result.execution_steps = int(steps_);
    result.sim_time_s = double(steps_) / kControlHz;
    return result;
  }

  std::vector<Vec3> FinalBlocks() const {
    std::vector<Vec3> out;
    for (std::size_t b = 0; b < env_.blocks.size(); ++b) {
      out.push_back(scene_.BlockPosition(b));
    }
    return out;
  }

 private:
  void Record() {
    if (samples_ == nullptr) return;
    TrajectorySample s;
    s.t = double(steps_) / kControlHz;
    s.joints = scene_.q();
    s.position = IiwaForward(env_.arm.base, s.joints).position;
    if (scene_.held() >= 0)
      s.holding = env_.blocks[std::size_t(scene_.held())].id;
    samples_->push_back(std::move(s));
  }

  bool Tick(SimulationResult* result, const std::string& what) {
    if (steps_ >= budget_) {
      result->failure_reason = "timeout";
      result->failure_detail = what + ": the simulated-time budget ran out";
      return false;
    }
    scene_.ControlStep();
    ++steps_;
    Record();
    return true;
  }

  // IK from the given seeds with a null-space pull to the rest pose.
  std::optional<Joints> Solve(const Pose& target, const Joints& seed,
                              int iterations, bool pull = true) const {
    const double yaw = std::atan2(target.position[1] - env_.arm.base[1],
                                  target.position[0] - env_.arm.base[0]);
    const Joints rest = IiwaRestPose(yaw);
    IkOptions options;
    if (pull) options.rest = rest;
    options.max_iterations = iterations;
    for (const Joints& s : {seed, rest}) {
      const IkResult r = IiwaInverse(env_.arm.base, target, s, options);
      if (r.converged) return r.q;
    }
    return std::nullopt;
  }

  bool Move(std::size_t block, SimulationResult* result) {
    const domain::Block& b = env_.blocks[block];
    const domain::Box& box = *env_.FindBox(b.target);
    const Vec3 from = scene_.BlockPosition(block);
    const Vec3 place = PlaceCentre(box, FinalBlocks(), block);
    const auto phases =
        MovePhases(env_.arm.base, from, place, domain::kDefaultBlockEdge);
    // Every phase end must be reachable before the arm moves at all.
    Joints seed = scene_.target();
    for (const ArmPhase& phase : phases) {
      const Pose pose{phase.target, ToolDown(phase.yaw)};
      auto q = Solve(pose, seed, 200);
      if (!q) {
        result->failure_reason = "unreachable";
        result->failure_detail = "moving block '" + b.id + "' into '" + box.id +
                                 "': the " + PhaseName(phase.kind) + " pose" +
                                 Format(" (%.3f, %.3f, %.3f)", phase.target[0],
                                        phase.target[1], phase.target[2]) +
                                 " is out of the arm's reach";
        return false;
      }
      seed = *q;
    }
    for (const ArmPhase& phase : phases) {
      const long phase_start = steps_;
      const std::string what =
          "moving block '" + b.id + "', phase " + PhaseName(phase.kind);
      if (phase.hold_steps > 0) {
        if (phase.kind == ArmPhase::Kind::kGrasp) {
          scene_.Grasp(block);
        } else {
          scene_.Release();
        }
        for (int k = 0; k < phase.hold_steps; ++k) {
          if (!Tick(result, what)) return false;
        }
      } else if (!Track(phase, what, result)) {
        return false;
      }
      phase_steps_.push_back(int(steps_ - phase_start));
    }
    return true;
  }

  // Moves the carrot from the commanded pose to the phase target, then
  // waits for the arm to settle there.
  bool Track(const ArmPhase& phase, const std::string& what,
             SimulationResult* result) {
    const Pose start = commanded_;
    const Pose end{phase.target, ToolDown(phase.yaw)};
    const double length =
        phase.arc ? ArcLength(start.position, end.position, env_.arm.base)
                  : Distance(start.position, end.position);
    const double duration =
        PhaseDuration(length, RotationAngle(start.rotation, end.rotation));
    const long carrot_steps = long(std::ceil(duration * kControlHz - 1e-9));
    const long limit = carrot_steps + long(kPhaseTimeout * kControlHz);
    const Eigen::Quaterniond q0 = ToQuaternion(start.rotation);
    const Eigen::Quaterniond q1 = ToQuaternion(end.rotation);
    for (long k = 1;; ++k) {
      const double s = carrot_steps > 0
                           ? std::min(1.0, double(k) / double(carrot_steps))
                           : 1.0;
      Pose carrot;
      if (phase.arc) {
        carrot.position =
            ArcPoint(start.position, end.position, env_.arm.base, s);
      } else {
        for (std::size_t i = 0; i < 3; ++i) {
          carrot.position[i] =
              start.position[i] + s * (end.position[i] - start.position[i]);
        }
      }
      // Tool-down to tool-down: the yaw turns with the azimuth, the same
      // way round as the arc; otherwise (leaving the start pose) slerp.
      carrot.rotation =
          commanded_yaw_
              ? ToolDown(*commanded_yaw_ + s * (phase.yaw - *commanded_yaw_))
              : FromQuaternion(q0.slerp(s, q1));
      // The null-space pull only while the carrot moves: the phase ends
      // when the joints are still, which self-motion would delay.
      if (auto q = Solve(carrot, scene_.target(), 20, k <= carrot_steps)) {
        scene_.set_target(*q);
      } else {
        // Keep the best effort of a warm-started solve; the phase timeout
        // catches a target the arm cannot follow.
        IkOptions options;
        options.max_iterations = 20;
        scene_.set_target(
            IiwaInverse(env_.arm.base, carrot, scene_.target(), options).q);
      }
      if (!Tick(result, what)) return false;
      if (k >= carrot_steps &&
          Distance(scene_.Tool().position, end.position) < kPhaseTolerance &&
          scene_.JointSpeed() < kPhaseSettleRate) {
        break;
      }
      if (k >= limit) {
        result->failure_reason = "phase_timeout";
        result->failure_detail =
            what + Format(" did not settle within %.0f s", kPhaseTimeout) +
            Format(" (tool %.3f m from the target)",
                   Distance(scene_.Tool().position, end.position));
        return false;
      }
    }
    commanded_ = end;
    commanded_yaw_ = phase.yaw;
    return true;
  }

  const domain::Environment& env_;
  TabletopLayout layout_;
  ArmScene scene_;
  std::vector<TrajectorySample>* samples_;
  long budget_;
  long steps_{0};
  std::vector<int> phase_steps_;
  Pose commanded_;
  std::optional<double> commanded_yaw_;  // set once the tool points down
};

}  // namespace

TabletopLayout BuildTabletopLayout(const domain::Environment& env) {
  TabletopLayout layout;
  const double e = domain::kDefaultBlockEdge;
  for (const domain::Block& b : env.blocks) {
    const double height = b.position[2] - e / 2;
    if (height <= 1e-3) continue;  // on the table itself
    layout.pedestals.push_back({{b.position[0], b.position[1], height / 2},
                                {kPedestalSide, kPedestalSide, height},
                                b.rack.empty() ? b.id : b.rack});
  }
  for (const domain::Box& box : env.boxes) {
    const Vec3& c = box.position;
    const Vec3& s = box.size;
    if (c[2] > kWall / 2) {
      layout.box_parts.push_back(
          {{c[0], c[1], c[2] - kWall / 2}, {s[0], s[1], kWall}, box.id});
    }
    const double zc = c[2] + s[2] / 2;
    layout.box_parts.push_back({{c[0] + (s[0] + kWall) / 2, c[1], zc},
                                {kWall, s[1] + 2 * kWall, s[2]},
                                box.id});
    layout.box_parts.push_back({{c[0] - (s[0] + kWall) / 2, c[1], zc},
                                {kWall, s[1] + 2 * kWall, s[2]},
                                box.id});
    layout.box_parts.push_back(
        {{c[0], c[1] + (s[1] + kWall) / 2, zc}, {s[0], kWall, s[2]}, box.id});
    layout.box_parts.push_back(
        {{c[0], c[1] - (s[1] + kWall) / 2, zc}, {s[0], kWall, s[2]}, box.id});
  }
  return layout;
}

SimulationResult RunTabletop(const domain::Environment& env,
                             const std::vector<int>& plan,
                             const SimulationOptions& options,
                             std::vector<TrajectorySample>* samples) {
  TabletopRun run(env, options, samples);
  SimulationResult result = run.Run(plan);
  if (options.render_svg && samples != nullptr) {
    result.svg =
        RenderTabletopSvg(env, plan, *samples, run.FinalBlocks(), result);
  }
  return result;
}

}  // namespace selp::sim::internal
