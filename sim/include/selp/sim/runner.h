/// @file
/// The simulator's side of a domain (selp/domain/domain.h): how a plan of
/// its environments is executed in physics and pictured. Registered by the
/// domain's name, next to the core registration, because core/ never sees
/// ODE. Built in: "drone" and "tabletop" (sim/src/runners.cc). A domain
/// without a runner can be planned but not simulated (sim.unsupported_domain).
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "selp/common/error.h"
#include "selp/domain/environment.h"
#include "selp/sim/simulate.h"

namespace selp::sim {

/// Thread safety: implementations are immutable; Run builds its own world,
/// so runs in different threads are independent.
class SimRunner {
 public:
  virtual ~SimRunner() = default;
  /// The domain it runs (the registry key).
  [[nodiscard]] virtual std::string_view domain() const = 0;
  /// What the simulator cannot build (beyond the environment's own
  /// validation), as violations located under /env.
  virtual void ValidateScene(const domain::Environment& env,
                             std::vector<Violation>& violations) const = 0;
  /// Runs validated action indices; records a sample per control step into
  /// `samples` when non-null; draws the picture into result.svg when
  /// options.render_svg.
  [[nodiscard]] virtual SimulationResult Run(
      const domain::Environment& env, const std::vector<int>& plan,
      const SimulationOptions& options,
      std::vector<TrajectorySample>* samples) const = 0;
  /// The domain's members of one trajectory sample in /simulate's response
  /// ("t" and "position" are written already).
  virtual void SampleToJson(const TrajectorySample& sample,
                            nlohmann::json& out) const = 0;
};

/// Adds a runner. Fails with sim.duplicate_runner when its domain has one.
[[nodiscard]] Result<void> RegisterSimRunner(
    std::unique_ptr<const SimRunner> runner);
/// The runner of `domain`, or null.
[[nodiscard]] const SimRunner* FindSimRunner(std::string_view domain);
/// The runner of `domain`, or sim.unsupported_domain (400).
[[nodiscard]] Result<const SimRunner*> SimRunnerFor(domain::DomainKind domain);

}  // namespace selp::sim
