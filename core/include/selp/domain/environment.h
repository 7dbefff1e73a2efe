/// @file
/// Planning environments (docs/environments.md): the built-in domains' drone
/// visiting rooms of a building and arm moving blocks from racks into boxes,
/// and the entities of plug-in domains (selp/domain/domain.h). Parsed
/// strictly from JSON, with every problem located by a JSON Pointer; the
/// domain named by "domain" reads its own members. Actions are entity ids,
/// which are also the propositions of formulas. Depends on common/ only;
/// sim/ builds its scenes from these types.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "selp/common/error.h"

namespace selp::domain {

using Vec3 = std::array<double, 3>;

/// Names a registered domain (selp/domain/domain.h): a small value that
/// compares by name. The name must outlive the value: a literal, or the
/// registry's (Domain::kind(), DomainNamed()).
class DomainKind {
 public:
  constexpr DomainKind() = default;  // "drone"
  constexpr explicit DomainKind(std::string_view name) : name_(name) {}
  static const DomainKind kDrone;
  static const DomainKind kTabletop;

  [[nodiscard]] constexpr std::string_view name() const { return name_; }
  friend constexpr bool operator==(DomainKind a, DomainKind b) {
    return a.name_ == b.name_;
  }
  friend constexpr bool operator!=(DomainKind a, DomainKind b) {
    return !(a == b);
  }

 private:
  std::string_view name_{"drone"};
};
inline constexpr DomainKind DomainKind::kDrone{"drone"};
inline constexpr DomainKind DomainKind::kTabletop{"tabletop"};

/// "drone" / "tabletop" / a plug-in's name.
std::string_view DomainName(DomainKind kind);

inline constexpr Vec3 kDefaultRoomSize{0.5, 0.5, 0.4};
inline constexpr Vec3 kDefaultBoxSize{0.16, 0.16, 0.08};
inline constexpr double kDefaultBlockEdge{0.04};

struct Room {
  std::string id;
  int floor{0};
  Vec3 position{};  // centre of the room (where the drone hovers), metres
  Vec3 size{kDefaultRoomSize};
  std::vector<std::string> aliases;
  /// What people call it ("Marlow Theatre"), for grounding commands.
  std::vector<std::string> names;
};

struct Block {
  std::string id;
  Vec3 position{};  // centre of the cube on its rack, metres
  std::string color;
  std::string rack;
  std::string target;  // id of the box it must go into
  std::vector<std::string> aliases;
  /// What people call it ("Marlow Theatre"), for grounding commands.
  std::vector<std::string> names;
};

struct Box {
  std::string id;
  Vec3 position{};  // centre of the box floor, metres
  Vec3 size{kDefaultBoxSize};
  std::vector<std::string> aliases;
  /// What people call it ("Marlow Theatre"), for grounding commands.
  std::vector<std::string> names;
};

struct Arm {
  Vec3 base{0, 0, 0};
  /// Initial joint angles of the 7-DOF arm, radians.
  std::array<double, 7> joints{0, 0.4, 0, -1.4, 0, 1.3, 0};
};

/// An entity of a plug-in domain (the built-in domains use the typed lists
/// of Environment): what its domain's Parse reads and its ActionIds lists.
struct Entity {
  std::string id;
  /// The domain's word for it ("cell", "shelf"); domains pick actions by it.
  std::string type;
  Vec3 position{};
  std::vector<std::string> aliases;
  std::vector<std::string> names;
};

/// Thread safety: a plain value; immutable use is safe from many threads.
struct Environment {
  DomainKind kind{DomainKind::kDrone};
  // Drone.
  std::vector<Room> rooms;
  Vec3 start{0, 0, 0.5};
  // Tabletop.
  std::vector<Block> blocks;
  std::vector<Box> boxes;
  Arm arm;
  // Plug-in domains.
  std::vector<Entity> entities;

  /// The action ids in declaration order, as the domain lists them: rooms
  /// (drone), blocks (tabletop). The planning alphabet is one-hot over
  /// these. @throws std::logic_error if `kind` is not registered.
  [[nodiscard]] std::vector<std::string> ActionIds() const;
  /// Index of `id` in ActionIds(), or -1.
  [[nodiscard]] int ActionIndex(std::string_view id) const;
  [[nodiscard]] const Box* FindBox(std::string_view id) const;
};

/// True for valid entity ids: `[a-z_][a-z0-9_]*`.
bool IsValidId(std::string_view id);

/// Parses an environment (docs/environments.md): `{"domain": "drone", "rooms":
/// [...], "start"?}`, `{"domain": "tabletop", "blocks": [...], "boxes": [...],
/// "arm"?}`, `{"domain": <a plug-in's name>, ...}` (its members read by the
/// domain; an unregistered name is env.unknown_domain), or SELP's `{"env_data":
/// {floor: {room: [x, y, z] | null}}}` (rooms without coordinates are laid out
/// around an atrium). `pointer` is where the environment sits in the request,
/// for error locations.
[[nodiscard]] Result<Environment> ParseEnvironment(
    const nlohmann::json& value, const std::string& pointer = "/env");

/// The canonical JSON form (`domain`, entities, all defaults explicit).
nlohmann::json EnvironmentToJson(const Environment& env);

}  // namespace selp::domain
