// The two domains' simulation runs, called by Simulate() after validation.
#pragma once

#include <vector>

#include "selp/domain/environment.h"
#include "selp/sim/drone.h"
#include "selp/sim/simulate.h"

namespace selp::sim::internal {

/// `plan` holds validated action indices. Samples are recorded at every
/// control step into `samples` when it is non-null.
SimulationResult RunDrone(const domain::Environment& env,
                          const std::vector<int>& plan,
                          const SimulationOptions& options,
                          std::vector<TrajectorySample>* samples);
SimulationResult RunTabletop(const domain::Environment& env,
                             const std::vector<int>& plan,
                             const SimulationOptions& options,
                             std::vector<TrajectorySample>* samples);

/// Floor slabs around the atrium (rooms' bounding box plus a margin), one
/// ring of four boxes per floor above floor 0 (docs/simulation.md,
/// "Atrium building").
std::vector<StaticBox> BuildingObstacles(const domain::Environment& env);

/// Static geometry of the tabletop scene, shared with the SVG.
struct TabletopLayout {
  std::vector<StaticBox> pedestals;  // one per block on a rack
  std::vector<StaticBox> box_parts;  // floor and four walls per box
};
TabletopLayout BuildTabletopLayout(const domain::Environment& env);

std::string RenderDroneSvg(const domain::Environment& env,
                           const std::vector<int>& plan,
                           const std::vector<TrajectorySample>& samples,
                           const SimulationResult& result);
/// `final_blocks` are the block centres at the end of the run.
std::string RenderTabletopSvg(const domain::Environment& env,
                              const std::vector<int>& plan,
                              const std::vector<TrajectorySample>& samples,
                              const std::vector<domain::Vec3>& final_blocks,
                              const SimulationResult& result);

}  // namespace selp::sim::internal
