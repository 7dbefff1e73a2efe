// The drone in ODE (a DYN-equivalent rigid body) and the DroneNav run:
// straight legs between rooms with a trapezoidal carrot and velocity
// feed-forward (docs/simulation.md, "Drone integrator" and "Drone legs and
// arrival").
#include "selp/sim/drone.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "selp/domain/cost_model.h"

#include "ode_world.h"
#include "rotation.h"
#include "runners.h"

namespace selp::sim {

using domain::motion::kControlHz;
using domain::motion::kPhysicsHz;
using domain::motion::kPhysicsPerControl;

struct DroneFlight::Ode {
  internal::OdeWorld world;
  dBodyID body{nullptr};
  dGeomID hull{nullptr};           // collision cylinder, in no space
  std::vector<std::string> names;  // static geom names, by geom data index
  std::string contact;             // name of what the hull touched
};

namespace {

struct CollideData {
  DroneFlight* flight;
  std::vector<std::string>* names;
  std::string* contact;
};

void NearCallback(void* data, dGeomID a, dGeomID b) {
  auto* d = static_cast<CollideData*>(data);
  if (!d->contact->empty()) return;
  dContactGeom contact;
  if (dCollide(a, b, 1, &contact, sizeof(dContactGeom)) > 0) {
    dGeomID other = dGeomGetBody(a) != nullptr ? b : a;
    const auto index = reinterpret_cast<std::size_t>(dGeomGetData(other));
    *d->contact = index < d->names->size() ? (*d->names)[index] : "obstacle";
  }
}

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

}  // namespace

DroneFlight::DroneFlight(const Vec3& start,
                         const std::vector<StaticBox>& obstacles,
                         const DroneParams& params)
    : params_(params), controller_(params), ode_(std::make_unique<Ode>()) {
  dWorldID w = ode_->world.world;
  dWorldSetGravity(w, 0, 0, -params_.gravity);
  ode_->body = dBodyCreate(w);
  dMass mass;
  dMassSetParameters(&mass, params_.mass, 0, 0, 0, params_.ixx, params_.iyy,
                     params_.izz, 0, 0, 0);
  dBodySetMass(ode_->body, &mass);
  // Exact exponential rotation; the gyroscopic term is added explicitly
  // (this reproduces gym-pybullet-drones' DYN integrator, docs/simulation.md).
  dBodySetFiniteRotationMode(ode_->body, 1);
  dBodySetGyroscopicMode(ode_->body, 0);
  dBodySetPosition(ode_->body, start[0], start[1], start[2]);
  ode_->hull = dCreateCylinder(nullptr, params_.collision_radius,
                               params_.collision_height);
  dGeomSetBody(ode_->hull, ode_->body);

  dSpaceID space = ode_->world.space;
  ode_->names.push_back("the ground");
  dGeomSetData(dCreatePlane(space, 0, 0, 1, 0), reinterpret_cast<void*>(0));
  for (const StaticBox& box : obstacles) {
    dGeomID g = dCreateBox(space, box.size[0], box.size[1], box.size[2]);
    dGeomSetPosition(g, box.centre[0], box.centre[1], box.centre[2]);
    dGeomSetData(g, reinterpret_cast<void*>(ode_->names.size()));
    ode_->names.push_back(box.name);
  }
  const double hover = params_.HoverRpm();
  rpm_ = {hover, hover, hover, hover};
}

DroneFlight::~DroneFlight() {
  if (ode_ && ode_->hull != nullptr) dGeomDestroy(ode_->hull);
}

double DroneFlight::time() const { return control_steps_ / kControlHz; }

DroneState DroneFlight::state() const {
  DroneState s;
  const dReal* p = dBodyGetPosition(ode_->body);
  const dReal* v = dBodyGetLinearVel(ode_->body);
  const dReal* q = dBodyGetQuaternion(ode_->body);
  s.position = {p[0], p[1], p[2]};
  s.velocity = {v[0], v[1], v[2]};
  s.quaternion = {q[0], q[1], q[2], q[3]};
  s.rpy = internal::MatrixToRpy(internal::QuaternionToMatrix(s.quaternion));
  return s;
}

void DroneFlight::PhysicsStep() {
  dBodyID b = ode_->body;
  // Motor order (gym-pybullet-drones since 889ce4a): props at (+,-), (-,-),
  // (-,+), (+,+) times L/sqrt(2).
  const double d = params_.arm / std::sqrt(2.0);
  constexpr double kSign[4][2] = {{1, -1}, {-1, -1}, {-1, 1}, {1, 1}};
  double yaw_torque = 0;
  for (int i = 0; i < 4; ++i) {
    const double rpm2 = rpm_[i] * rpm_[i];
    dBodyAddRelForceAtRelPos(b, 0, 0, params_.kf * rpm2, kSign[i][0] * d,
                             kSign[i][1] * d, 0);
    yaw_torque += (i % 2 == 0 ? -1.0 : 1.0) * params_.km * rpm2;
  }
  // Gyroscopic torque -w x Jw in the body frame.
  const dReal* ww = dBodyGetAngularVel(b);
  dVector3 wb;
  dBodyVectorFromWorld(b, ww[0], ww[1], ww[2], wb);
  const Vec3 jw{params_.ixx * wb[0], params_.iyy * wb[1], params_.izz * wb[2]};
  const Vec3 gyro = internal::Cross({wb[0], wb[1], wb[2]}, jw);
  dBodyAddRelTorque(b, -gyro[0], -gyro[1], yaw_torque - gyro[2]);
  dWorldStep(ode_->world.world, 1.0 / kPhysicsHz);

  const DroneState s = state();
  for (double x : {s.position[0], s.position[1], s.position[2], s.quaternion[0],
                   s.quaternion[1], s.quaternion[2], s.quaternion[3]}) {
    if (!std::isfinite(x)) {
      crash_reason_ = "numerical divergence";
      return;
    }
  }
  const internal::Mat3d r = internal::QuaternionToMatrix(s.quaternion);
  const double tilt = std::acos(std::clamp(r[2][2], -1.0, 1.0));
  if (tilt > params_.max_tilt_rad) {
    crash_reason_ = Format("tilted %.0f degrees (limit %.0f)",
                           tilt * 180 / 3.14159265358979,
                           params_.max_tilt_rad * 180 / 3.14159265358979);
    return;
  }
  CollideData data{this, &ode_->names, &ode_->contact};
  dSpaceCollide2(ode_->hull, reinterpret_cast<dGeomID>(ode_->world.space),
                 &data, &NearCallback);
  if (!ode_->contact.empty()) {
    crash_reason_ = "hit " + ode_->contact;
  } else if (s.position[2] < 0) {
    crash_reason_ = "fell below floor 0";
  }
}

bool DroneFlight::Step(const Vec3& target_position, const Vec3& target_velocity,
                       double target_yaw) {
  if (crashed()) return false;
  rpm_ = controller_.Compute(1.0 / kControlHz, state(), target_position,
                             target_velocity, target_yaw);
  for (int i = 0; i < kPhysicsPerControl && !crashed(); ++i) PhysicsStep();
  ++control_steps_;
  return !crashed();
}

namespace internal {

std::vector<StaticBox> BuildingObstacles(const domain::Environment& env) {
  std::vector<StaticBox> boxes;
  if (env.rooms.empty()) return boxes;
  double x0 = env.rooms[0].position[0], x1 = x0;
  double y0 = env.rooms[0].position[1], y1 = y0;
  double half = 0;
  int top_floor = 0;
  for (const domain::Room& r : env.rooms) {
    x0 = std::min(x0, r.position[0]);
    x1 = std::max(x1, r.position[0]);
    y0 = std::min(y0, r.position[1]);
    y1 = std::max(y1, r.position[1]);
    half = std::max({half, r.size[0] / 2, r.size[1] / 2});
    top_floor = std::max(top_floor, r.floor);
  }
  // The atrium: the rooms' centres' bounding box plus the rooms' half size
  // and 5 cm. Slabs are a 0.5 m ring outside it.
  const double margin = half + 0.05, ring = 0.5, thickness = 0.02;
  x0 -= margin;
  x1 += margin;
  y0 -= margin;
  y1 += margin;
  for (int floor = 1; floor <= top_floor; ++floor) {
    double top = 0;
    bool any = false;
    for (const domain::Room& r : env.rooms) {
      if (r.floor != floor) continue;
      const double bottom = r.position[2] - r.size[2] / 2;
      top = any ? std::min(top, bottom) : bottom;
      any = true;
    }
    if (!any || top <= thickness) continue;
    const double zc = top - thickness / 2;
    const std::string name = "the floor slab of floor " + std::to_string(floor);
    const double w = x1 - x0 + 2 * ring, h = y1 - y0;
    boxes.push_back(
        {{(x0 + x1) / 2, y0 - ring / 2, zc}, {w, ring, thickness}, name});
    boxes.push_back(
        {{(x0 + x1) / 2, y1 + ring / 2, zc}, {w, ring, thickness}, name});
    boxes.push_back(
        {{x0 - ring / 2, (y0 + y1) / 2, zc}, {ring, h, thickness}, name});
    boxes.push_back(
        {{x1 + ring / 2, (y0 + y1) / 2, zc}, {ring, h, thickness}, name});
  }
  return boxes;
}

SimulationResult RunDrone(const domain::Environment& env,
                          const std::vector<int>& plan,
                          const SimulationOptions& options,
                          std::vector<TrajectorySample>* samples) {
  using namespace domain::motion;
  SimulationResult result;
  DroneFlight flight(env.start, BuildingObstacles(env));
  const long budget =
      static_cast<long>(std::floor(options.max_sim_time_s * kControlHz + 1e-9));
  auto record = [&] {
    if (samples == nullptr) return;
    const DroneState s = flight.state();
    TrajectorySample sample;
    sample.t = flight.time();
    sample.position = s.position;
    sample.velocity = s.velocity;
    sample.rpy = s.rpy;
    samples->push_back(sample);
  };
  record();
  for (std::size_t i = 0; i < plan.size() && result.failure_reason.empty();
       ++i) {
    const domain::Room& room = env.rooms[static_cast<std::size_t>(plan[i])];
    const Vec3 from = flight.state().position;
    const Vec3 delta = internal::Sub(room.position, from);
    const double length = internal::Norm(delta);
    const Vec3 unit = length > 0 ? Vec3{delta[0] / length, delta[1] / length,
                                        delta[2] / length}
                                 : Vec3{0, 0, 0};
    int steps = 0;
    while (true) {
      if (flight.control_steps() >= budget) {
        result.failure_reason = "timeout";
        result.failure_detail =
            "room '" + room.id + "' (plan step " + std::to_string(i) +
            ") not reached within the simulated-time budget of " +
            Format("%g s", options.max_sim_time_s);
        break;
      }
      const ProfileState p = TrapezoidAt(length, kDroneMaxSpeed, kDroneMaxAccel,
                                         steps / kControlHz);
      const Vec3 target{from[0] + unit[0] * p.s, from[1] + unit[1] * p.s,
                        from[2] + unit[2] * p.s};
      const Vec3 velocity{unit[0] * p.v, unit[1] * p.v, unit[2] * p.v};
      const bool ok = flight.Step(target, velocity, 0.0);
      ++steps;
      record();
      if (!ok) {
        result.failure_reason = "crash";
        result.failure_detail = "the drone " + flight.crash_reason() +
                                Format(" at t = %.2f s", flight.time()) +
                                " on the way to room '" + room.id + "'";
        break;
      }
      const DroneState s = flight.state();
      if (internal::Norm(internal::Sub(s.position, room.position)) <
              kArrivalRadius &&
          internal::Norm(s.velocity) < kArrivalSpeed) {
        result.legs.push_back({room.id, steps, {}});
        break;
      }
    }
    if (!result.failure_reason.empty()) {
      result.failed_step = static_cast<int>(i);
    }
  }
  result.success = result.failure_reason.empty();
  result.execution_steps = flight.control_steps();
  result.sim_time_s = flight.time();
  if (options.render_svg && samples != nullptr) {
    result.svg = RenderDroneSvg(env, plan, *samples, result);
  }
  return result;
}

}  // namespace internal
}  // namespace selp::sim
