/// @file
/// Seeded generators of DroneNav-like and TabletopManip-like scenes (the
/// scenes of docs/simulation.md, "Atrium building" and "Tabletop scene"), for
/// tests, benchmarks and data generation. Deterministic: the same seed gives
/// the same scene on every platform (own integer-to-double mapping, no std
/// distributions).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "selp/domain/environment.h"

namespace selp::sim {

/// A 12-room open-atrium building on `floors` (3 or 4) floors: side 2 m,
/// floors 0.5 m apart, rooms on a square ring around the atrium (alternate
/// floors rotated half a slot), slot assignment shuffled, room centres
/// jittered +-0.1 m in x and y; start near (0, 0, 0.5) (+-0.05 m).
/// Room ids are "room1".."room12".
domain::Environment GenerateAtriumBuilding(std::uint64_t seed, int floors,
                                           int rooms = 12);

/// An iiwa scene: 16 cubes (4 colours x 4) on 4 racks at radius 0.55 m
/// (azimuths +65, +25, -25, -65 degrees; 4 slots 0.07 m apart, block tops at
/// 0.14 m), 4 open boxes at radius 0.45 m (azimuths +100, +140, -140, -100
/// degrees). Block colours permuted across slots, slots jittered +-5 mm,
/// one box per colour (assignment shuffled). Ids: blocks "red1".."yellow4",
/// boxes "box1".."box4".
domain::Environment GenerateTabletopScene(std::uint64_t seed);

/// `length` distinct random action ids of `env` (length <= actions).
std::vector<std::string> RandomPlan(const domain::Environment& env,
                                    std::uint64_t seed, int length);

}  // namespace selp::sim
