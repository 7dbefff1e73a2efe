// The built-in domains, registered by the domain registry (domain.cc).
#pragma once

#include <memory>

#include "selp/domain/domain.h"

namespace selp::domain::internal {

std::unique_ptr<const Domain> MakeDroneDomain();     // drone.cc
std::unique_ptr<const Domain> MakeTabletopDomain();  // tabletop.cc

/// Rooms without coordinates sit on a square ring around an atrium
/// (drone.cc; also used by SELP's env_data form in environment.cc).
Vec3 AtriumSlot(int floor, int index, int rooms_on_floor);

}  // namespace selp::domain::internal

namespace selp::domain::internal {

/// An entity's optional `aliases` or `names`.
inline std::vector<std::string> Phrases(ObjectReader& r, const char* key) {
  auto phrases = r.StringArray(key, false);
  return phrases ? *phrases : std::vector<std::string>{};
}

}  // namespace selp::domain::internal
