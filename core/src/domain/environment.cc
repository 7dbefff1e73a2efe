#include "selp/domain/environment.h"

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "selp/common/json_request.h"
#include "selp/domain/domain.h"

#include "builtin_domains.h"

namespace selp::domain {
namespace {

using nlohmann::json;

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
            internal::AtriumSlot(floor, index, static_cast<int>(rooms.size()));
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

std::string_view DomainName(DomainKind kind) { return kind.name(); }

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
  return DomainOf(*this).ActionIds(*this);
}

int Environment::ActionIndex(std::string_view id) const {
  const std::vector<std::string> ids = ActionIds();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == id) return static_cast<int>(i);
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
  auto name = top.String("domain", true);
  Environment env;
  if (name) {
    if (const Domain* domain = FindDomain(*name)) {
      env.kind = domain->kind();
      domain->Parse(top, reader, env);
    } else {
      top.Fail("domain", "must be " + KnownDomains());
    }
  }
  reader.Absorb(top.Finish());
  if (!reader.ok()) return Unexpected(reader.ToError());
  return env;
}

json EnvironmentToJson(const Environment& env) {
  const Domain& domain = DomainOf(env);
  json out;
  out["domain"] = std::string(domain.name());
  domain.ToJson(env, out);
  return out;
}

}  // namespace selp::domain
