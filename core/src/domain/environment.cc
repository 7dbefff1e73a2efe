#include "selp/domain/environment.h"

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "selp/common/json_request.h"

namespace selp::domain {
namespace {

using nlohmann::json;

// Collects violations while reading nested objects, then reports them all.
class EnvReader {
 public:
  explicit EnvReader(std::string pointer) : root_(std::move(pointer)) {}

  std::optional<Vec3> ReadVec3(const json* v, const std::string& pointer,
                               bool positive = false) {
    if (v == nullptr) return std::nullopt;
    if (!v->is_array() || v->size() != 3) {
      Fail(pointer, "must be an array of three numbers");
      return std::nullopt;
    }
    Vec3 out;
    for (std::size_t i = 0; i < 3; ++i) {
      const json& x = (*v)[i];
      if (!x.is_number() || !std::isfinite(x.get<double>()) ||
          std::fabs(x.get<double>()) > 1e6 ||
          (positive && x.get<double>() <= 0)) {
        Fail(pointer + "/" + std::to_string(i),
             positive ? "must be a positive finite number (metres)"
                      : "must be a finite number (metres, |x| <= 1e6)");
        return std::nullopt;
      }
      out[i] = x.get<double>();
    }
    return out;
  }

  void Absorb(Result<void> r) {
    if (!r) {
      for (Violation& v : r.error().violations) violations_.push_back(v);
    }
  }
  void Fail(std::string pointer, std::string detail) {
    violations_.push_back(
        {std::move(pointer), std::move(detail), std::nullopt});
  }
  void CheckId(const std::optional<std::string>& id, const std::string& pointer,
               std::set<std::string>& seen) {
    if (!id) return;
    if (!IsValidId(*id)) {
      Fail(pointer, "'" + *id + "' is not a valid id ([a-z_][a-z0-9_]*)");
    } else if (!seen.insert(*id).second) {
      Fail(pointer, "duplicate id '" + *id + "'");
    }
  }
  [[nodiscard]] bool ok() const { return violations_.empty(); }
  [[nodiscard]] Error ToError() const {
    std::string message;
    for (const Violation& v : violations_) {
      if (!message.empty()) message += "; ";
      message += v.pointer + " " + v.detail;
    }
    return Error{ErrorCode::kInvalidArgument, "invalid environment: " + message,
                 "env.invalid", violations_};
  }
  const std::string& root() const { return root_; }

 private:
  std::string root_;
  std::vector<Violation> violations_;
};

// An entity's optional `aliases` or `names`.
std::vector<std::string> Phrases(ObjectReader& r, const char* key) {
  auto phrases = r.StringArray(key, false);
  return phrases ? *phrases : std::vector<std::string>{};
}

// Rooms without coordinates sit on a square ring around an atrium
// (docs/simulation.md, "Atrium building"): side 2 m, floors 0.5 m apart,
// alternate floors rotated half a slot.
Vec3 AtriumSlot(int floor, int index, int rooms_on_floor) {
  constexpr double kSide = 2.0, kFloorHeight = 0.5;
  const double theta =
      2 * std::numbers::pi * (index + 0.5 * (floor % 2)) / rooms_on_floor;
  const double c = std::cos(theta), s = std::sin(theta);
  const double scale = (kSide / 2) / std::max(std::fabs(c), std::fabs(s));
  return {c * scale, s * scale, floor * kFloorHeight + 0.5 * kFloorHeight};
}

Result<Environment> ParseEnvData(const json& env_data, EnvReader& reader) {
  Environment env;
  env.kind = DomainKind::kDrone;
  const std::string pointer = reader.root() + "/env_data";
  if (!env_data.is_object() || env_data.empty()) {
    reader.Fail(pointer,
                "must be a non-empty object {floor: {room: [x, y, z]}}");
    return Unexpected(reader.ToError());
  }
  std::set<std::string> seen;
  int floor = 0;
  for (const auto& [floor_name, rooms] : env_data.items()) {
    const std::string fp = pointer + "/" + PointerToken(floor_name);
    if (!rooms.is_object()) {
      reader.Fail(fp, "must be an object {room: [x, y, z] | null}");
      ++floor;
      continue;
    }
    int index = 0;
    for (const auto& [room_name, position] : rooms.items()) {
      const std::string rp = fp + "/" + PointerToken(room_name);
      Room room;
      room.id = room_name;
      room.floor = floor;
      reader.CheckId(room.id, rp, seen);
      if (position.is_null() || (position.is_object() && position.empty())) {
        room.position =
            AtriumSlot(floor, index, static_cast<int>(rooms.size()));
      } else if (auto p = reader.ReadVec3(&position, rp)) {
        room.position = *p;
      }
      env.rooms.push_back(std::move(room));
      ++index;
    }
    ++floor;
  }
  if (env.rooms.empty()) reader.Fail(pointer, "has no rooms");
  if (!reader.ok()) return Unexpected(reader.ToError());
  return env;
}

}  // namespace

std::string_view DomainName(DomainKind kind) {
  return kind == DomainKind::kDrone ? "drone" : "tabletop";
}

bool IsValidId(std::string_view id) {
  if (id.empty() || id.size() > 128) return false;
  if (!(id[0] == '_' || (id[0] >= 'a' && id[0] <= 'z'))) return false;
  for (char c : id) {
    if (!(c == '_' || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) {
      return false;
    }
  }
  return true;
}

std::vector<std::string> Environment::ActionIds() const {
  std::vector<std::string> ids;
  if (kind == DomainKind::kDrone) {
    for (const Room& r : rooms) ids.push_back(r.id);
  } else {
    for (const Block& b : blocks) ids.push_back(b.id);
  }
  return ids;
}

int Environment::ActionIndex(std::string_view id) const {
  const std::size_t n =
      kind == DomainKind::kDrone ? rooms.size() : blocks.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& candidate =
        kind == DomainKind::kDrone ? rooms[i].id : blocks[i].id;
    if (candidate == id) return static_cast<int>(i);
  }
  return -1;
}

const Box* Environment::FindBox(std::string_view id) const {
  for (const Box& b : boxes) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

Result<Environment> ParseEnvironment(const json& value,
                                     const std::string& pointer) {
  EnvReader reader(pointer);
  if (value.is_object() && value.contains("env_data")) {
    ObjectReader top(value, pointer);
    const json* env_data = top.Raw("env_data", true);
    auto domain = top.String("domain", false);
    reader.Absorb(top.Finish());
    if (domain && *domain != "drone") {
      reader.Fail(pointer + "/domain", "env_data describes a drone building");
    }
    if (!reader.ok()) return Unexpected(reader.ToError());
    return ParseEnvData(*env_data, reader);
  }

  ObjectReader top(value, pointer);
  auto domain = top.String("domain", true);
  Environment env;
  std::set<std::string> seen;
  if (domain && *domain == "drone") {
    env.kind = DomainKind::kDrone;
    const json* rooms = top.Raw("rooms", true);
    if (auto start =
            reader.ReadVec3(top.Raw("start", false), pointer + "/start")) {
      env.start = *start;
    }
    if (rooms != nullptr && (!rooms->is_array() || rooms->empty())) {
      reader.Fail(pointer + "/rooms", "must be a non-empty array of rooms");
    } else if (rooms != nullptr) {
      for (std::size_t i = 0; i < rooms->size(); ++i) {
        const std::string rp = pointer + "/rooms/" + std::to_string(i);
        ObjectReader r((*rooms)[i], rp);
        Room room;
        auto id = r.String("id", true);
        reader.CheckId(id, rp + "/id", seen);
        if (id) room.id = *id;
        if (auto floor = r.Integer("floor", 0, 1000)) room.floor = int(*floor);
        if (auto p =
                reader.ReadVec3(r.Raw("position", true), rp + "/position")) {
          room.position = *p;
        }
        if (auto s =
                reader.ReadVec3(r.Raw("size", false), rp + "/size", true)) {
          room.size = *s;
        }
        room.aliases = Phrases(r, "aliases");
        room.names = Phrases(r, "names");
        reader.Absorb(r.Finish());
        env.rooms.push_back(std::move(room));
      }
    }
  } else if (domain && *domain == "tabletop") {
    env.kind = DomainKind::kTabletop;
    const json* blocks = top.Raw("blocks", true);
    const json* boxes = top.Raw("boxes", true);
    if (const json* arm = top.Raw("arm", false)) {
      ObjectReader a(*arm, pointer + "/arm");
      if (auto base =
              reader.ReadVec3(a.Raw("base", false), pointer + "/arm/base")) {
        env.arm.base = *base;
      }
      if (const json* joints = a.Raw("joints", false)) {
        if (!joints->is_array() || joints->size() != 7) {
          reader.Fail(pointer + "/arm/joints", "must be an array of 7 angles");
        } else {
          for (std::size_t j = 0; j < 7; ++j) {
            const json& q = (*joints)[j];
            if (!q.is_number() || !std::isfinite(q.get<double>()) ||
                std::fabs(q.get<double>()) > 2 * std::numbers::pi) {
              reader.Fail(pointer + "/arm/joints/" + std::to_string(j),
                          "must be a finite angle in [-2pi, 2pi] (radians)");
            } else {
              env.arm.joints[j] = q.get<double>();
            }
          }
        }
      }
      reader.Absorb(a.Finish());
    }
    if (boxes != nullptr && (!boxes->is_array() || boxes->empty())) {
      reader.Fail(pointer + "/boxes", "must be a non-empty array of boxes");
    } else if (boxes != nullptr) {
      for (std::size_t i = 0; i < boxes->size(); ++i) {
        const std::string bp = pointer + "/boxes/" + std::to_string(i);
        ObjectReader r((*boxes)[i], bp);
        Box box;
        auto id = r.String("id", true);
        reader.CheckId(id, bp + "/id", seen);
        if (id) box.id = *id;
        if (auto p =
                reader.ReadVec3(r.Raw("position", true), bp + "/position")) {
          box.position = *p;
        }
        if (auto s =
                reader.ReadVec3(r.Raw("size", false), bp + "/size", true)) {
          box.size = *s;
        }
        box.aliases = Phrases(r, "aliases");
        box.names = Phrases(r, "names");
        reader.Absorb(r.Finish());
        env.boxes.push_back(std::move(box));
      }
    }
    if (blocks != nullptr && (!blocks->is_array() || blocks->empty())) {
      reader.Fail(pointer + "/blocks", "must be a non-empty array of blocks");
    } else if (blocks != nullptr) {
      for (std::size_t i = 0; i < blocks->size(); ++i) {
        const std::string bp = pointer + "/blocks/" + std::to_string(i);
        ObjectReader r((*blocks)[i], bp);
        Block block;
        auto id = r.String("id", true);
        reader.CheckId(id, bp + "/id", seen);
        if (id) block.id = *id;
        if (auto p =
                reader.ReadVec3(r.Raw("position", true), bp + "/position")) {
          block.position = *p;
        }
        if (auto c = r.String("color", false)) block.color = *c;
        if (auto rack = r.String("rack", false)) block.rack = *rack;
        if (auto t = r.String("target", true)) {
          block.target = *t;
          if (env.FindBox(*t) == nullptr) {
            reader.Fail(bp + "/target", "unknown box '" + *t + "'");
          }
        }
        block.aliases = Phrases(r, "aliases");
        block.names = Phrases(r, "names");
        reader.Absorb(r.Finish());
        env.blocks.push_back(std::move(block));
      }
    }
  } else if (domain) {
    top.Fail("domain", "must be \"drone\" or \"tabletop\"");
  }
  reader.Absorb(top.Finish());
  if (!reader.ok()) return Unexpected(reader.ToError());
  return env;
}

json EnvironmentToJson(const Environment& env) {
  json out;
  out["domain"] = std::string(DomainName(env.kind));
  if (env.kind == DomainKind::kDrone) {
    json rooms = json::array();
    for (const Room& r : env.rooms) {
      rooms.push_back({{"id", r.id},
                       {"floor", r.floor},
                       {"position", r.position},
                       {"size", r.size},
                       {"aliases", r.aliases},
                       {"names", r.names}});
    }
    out["rooms"] = std::move(rooms);
    out["start"] = env.start;
  } else {
    json blocks = json::array(), boxes = json::array();
    for (const Block& b : env.blocks) {
      blocks.push_back({{"id", b.id},
                        {"position", b.position},
                        {"color", b.color},
                        {"rack", b.rack},
                        {"target", b.target},
                        {"aliases", b.aliases},
                        {"names", b.names}});
    }
    for (const Box& b : env.boxes) {
      boxes.push_back({{"id", b.id},
                       {"position", b.position},
                       {"size", b.size},
                       {"aliases", b.aliases},
                       {"names", b.names}});
    }
    out["blocks"] = std::move(blocks);
    out["boxes"] = std::move(boxes);
    out["arm"] = {{"base", env.arm.base}, {"joints", env.arm.joints}};
  }
  return out;
}

}  // namespace selp::domain
