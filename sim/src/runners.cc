// The built-in domains' simulator runners and the runner registry.
#include "runners.h"

#include <cmath>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "selp/domain/cost_model.h"
#include "selp/sim/runner.h"

namespace selp::sim {
namespace {

using nlohmann::json;

constexpr double kMinStartHeight = 0.02;  // drone hull clears the ground

// Trajectory numbers are rounded to micro-units: plenty for plots, and the
// output stays compact. Rounding is deterministic.
double Round6(double x) { return std::round(x * 1e6) / 1e6; }

json Vec(const domain::Vec3& v) {
  return json::array({Round6(v[0]), Round6(v[1]), Round6(v[2])});
}

class DroneRunner final : public SimRunner {
 public:
  std::string_view domain() const override { return "drone"; }
  void ValidateScene(const domain::Environment& env,
                     std::vector<Violation>& violations) const override {
    if (env.rooms.empty()) violations.push_back({"/env/rooms", "no rooms", {}});
    if (env.start[2] < kMinStartHeight) {
      violations.push_back(
          {"/env/start/2",
           "the drone must start at least 0.02 m above floor 0 (z = 0)",
           {}});
    }
  }
  SimulationResult Run(const domain::Environment& env,
                       const std::vector<int>& plan,
                       const SimulationOptions& options,
                       std::vector<TrajectorySample>* samples) const override {
    return internal::RunDrone(env, plan, options, samples);
  }
  void SampleToJson(const TrajectorySample& s, json& out) const override {
    out["velocity"] = Vec(s.velocity);
    out["rpy"] = Vec(s.rpy);
  }
};

class TabletopRunner final : public SimRunner {
 public:
  std::string_view domain() const override { return "tabletop"; }
  void ValidateScene(const domain::Environment& env,
                     std::vector<Violation>& violations) const override {
    if (env.blocks.empty()) {
      violations.push_back({"/env/blocks", "no blocks", {}});
    }
    for (std::size_t i = 0; i < env.blocks.size(); ++i) {
      if (env.blocks[i].position[2] < domain::kDefaultBlockEdge / 2 - 1e-3) {
        violations.push_back(
            {"/env/blocks/" + std::to_string(i) + "/position/2",
             "the block would be below the table (centre z < 0.02 m)",
             {}});
      }
      if (env.FindBox(env.blocks[i].target) == nullptr) {
        violations.push_back({"/env/blocks/" + std::to_string(i) + "/target",
                              "unknown box '" + env.blocks[i].target + "'",
                              {}});
      }
    }
    for (std::size_t i = 0; i < env.boxes.size(); ++i) {
      if (env.boxes[i].position[2] < 0) {
        violations.push_back({"/env/boxes/" + std::to_string(i) + "/position/2",
                              "the box floor would be below the table (z < 0)",
                              {}});
      }
    }
    for (std::size_t j = 0; j < 7; ++j) {
      if (std::fabs(env.arm.joints[j]) > domain::motion::kIiwaLimit[j]) {
        violations.push_back(
            {"/env/arm/joints/" + std::to_string(j),
             "outside the joint's limits of +-" +
                 std::to_string(domain::motion::kIiwaLimit[j]) + " rad",
             {}});
      }
    }
  }
  SimulationResult Run(const domain::Environment& env,
                       const std::vector<int>& plan,
                       const SimulationOptions& options,
                       std::vector<TrajectorySample>* samples) const override {
    return internal::RunTabletop(env, plan, options, samples);
  }
  void SampleToJson(const TrajectorySample& s, json& out) const override {
    json joints = json::array();
    for (double q : s.joints) joints.push_back(Round6(q));
    out["joints"] = std::move(joints);
    if (!s.holding.empty()) out["holding"] = s.holding;
  }
};

class Registry {
 public:
  Registry() {
    runners_.push_back(std::make_unique<DroneRunner>());
    runners_.push_back(std::make_unique<TabletopRunner>());
  }
  static Registry& Get() {
    static Registry registry;
    return registry;
  }
  Result<void> Add(std::unique_ptr<const SimRunner> runner) {
    std::lock_guard lock(mutex_);
    for (const auto& r : runners_) {
      if (r->domain() == runner->domain()) {
        return MakeError(ErrorCode::kInvalidArgument, "sim.duplicate_runner",
                         "domain '" + std::string(runner->domain()) +
                             "' has a simulator runner already");
      }
    }
    runners_.push_back(std::move(runner));
    return {};
  }
  const SimRunner* Find(std::string_view domain) {
    std::lock_guard lock(mutex_);
    for (const auto& r : runners_) {
      if (r->domain() == domain) return r.get();
    }
    return nullptr;
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<const SimRunner>> runners_;
};

}  // namespace

Result<void> RegisterSimRunner(std::unique_ptr<const SimRunner> runner) {
  return Registry::Get().Add(std::move(runner));
}

const SimRunner* FindSimRunner(std::string_view domain) {
  return Registry::Get().Find(domain);
}

Result<const SimRunner*> SimRunnerFor(domain::DomainKind domain) {
  if (const SimRunner* runner = FindSimRunner(domain.name())) return runner;
  return MakeError(ErrorCode::kInvalidArgument, "sim.unsupported_domain",
                   "the simulator has no runner for domain '" +
                       std::string(domain.name()) + "'",
                   {{"/env/domain", "not simulated", {}}});
}

}  // namespace selp::sim
