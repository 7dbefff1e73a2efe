// The drone domain: a drone visiting the rooms of a building
// (docs/environments.md, docs/simulation.md). Everything core/ knows about
// it; its physics and picture are sim/src/drone.cc and sim/src/svg.cc.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "selp/domain/cost_model.h"
#include "selp/domain/domain.h"

#include "builtin_domains.h"
#include "phrasing.h"

namespace selp::domain::internal {
namespace {

using nlohmann::json;

const std::vector<std::string>& RoomNames() {
  static const std::vector<std::string> names = {
      "kitchen",     "library",      "office",     "lab",
      "lounge",      "storage",      "gym",        "studio",
      "bathroom",    "bedroom",      "hallway",    "pantry",
      "server_room", "meeting_room", "workshop",   "garage",
      "laundry",     "nursery",      "archive",    "cafeteria",
      "classroom",   "reception",    "balcony",    "attic",
      "cellar",      "chapel",       "clinic",     "foyer",
      "gallery",     "greenhouse",   "music_room", "observatory",
      "study",       "terrace",      "theater",    "vault",
      "wardrobe",    "yoga_room",    "lobby",      "control_room"};
  return names;
}

double Jitter(std::mt19937_64& rng, double amplitude) {
  return (static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2 - 1) * amplitude;
}

double DroneLegSteps(const Vec3& from, const Vec3& to) {
  using namespace motion;
  const double dx = to[0] - from[0], dy = to[1] - from[1], dz = to[2] - from[2];
  const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double t = TrapezoidDuration(length, kDroneMaxSpeed, kDroneMaxAccel);
  return std::max(1.0, kControlHz * t + CostModel::kDroneLegOffset);
}

class DroneDomain final : public Domain {
 public:
  std::string_view name() const override { return "drone"; }
  std::string_view action_noun() const override { return "room"; }
  std::string_view action_noun_plural() const override { return "rooms"; }

  void Parse(ObjectReader& top, EnvReader& reader,
             Environment& env) const override {
    const std::string& pointer = reader.root();
    std::set<std::string> seen;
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
  }

  void ToJson(const Environment& env, json& out) const override {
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
  }

  std::vector<std::string> ActionIds(const Environment& env) const override {
    std::vector<std::string> ids;
    for (const Room& r : env.rooms) ids.push_back(r.id);
    return ids;
  }

  // Rooms may be revisited, but not twice in a row: the state is the last
  // room + 1.
  std::string_view rules_text() const override {
    return "no room twice in a row";
  }
  int LastAction(DomainState d) const override {
    return static_cast<int>(d) - 1;
  }
  bool Feasible(DomainState d, int action) const override {
    return action != LastAction(d);
  }
  DomainState Next(DomainState, int action) const override {
    return static_cast<DomainState>(action + 1);
  }
  DomainState FutureKey(DomainState d) const override { return d; }

  // Per leg, the trapezoidal profile's time over the straight segment
  // between the rooms plus a calibrated arrival offset.
  std::vector<double> StepCosts(const Environment& env) const override {
    const std::size_t n = env.rooms.size();
    std::vector<double> cost((n + 1) * n, 0.0);
    for (std::size_t to = 0; to < n; ++to) {
      cost[to] = DroneLegSteps(env.start, env.rooms[to].position);
      for (std::size_t from = 0; from < n; ++from) {
        cost[(from + 1) * n + to] =
            DroneLegSteps(env.rooms[from].position, env.rooms[to].position);
      }
    }
    return cost;
  }

  std::uint64_t seed_tag() const override { return 1; }

  // A 3-4 storey atrium with 12 rooms.
  Environment GenerateLayout(std::mt19937_64& rng) const override {
    Environment env;
    env.kind = DomainKind::kDrone;
    std::vector<std::string> names = RoomNames();
    std::shuffle(names.begin(), names.end(), rng);
    const int floors = 3 + static_cast<int>(rng() % 2);
    const int per_floor = 12 / floors;
    constexpr double kSide = 2.0, kFloorHeight = 0.5;
    int next = 0;
    for (int f = 0; f < floors; ++f) {
      for (int j = 0; j < per_floor; ++j) {
        const double theta =
            2 * std::numbers::pi * (j + 0.5 * (f % 2)) / per_floor;
        const double c = std::cos(theta), s = std::sin(theta);
        const double scale = (kSide / 2) / std::max(std::fabs(c), std::fabs(s));
        Room room;
        room.id = names[next++];
        room.floor = f;
        room.position = {c * scale + Jitter(rng, 0.1),
                         s * scale + Jitter(rng, 0.1),
                         f * kFloorHeight + 0.5 * kFloorHeight};
        env.rooms.push_back(room);
      }
    }
    env.start = {Jitter(rng, 0.05), Jitter(rng, 0.05), 0.5};
    return env;
  }
  int min_goals() const override { return 4; }
  int goal_choices() const override { return 4; }
  const std::vector<std::string>& constraint_patterns() const override {
    static const std::vector<std::string> patterns = {
        "ordered_visit",    "response",         "sequenced_visit",
        "global_avoidance", "future_avoidance", "no_immediate",
        "visit_once"};
    return patterns;
  }

  int NumPhrasings(const std::string& pattern) const override {
    return internal::NumPhrasings(pattern, true);
  }
  std::string PhraseConstraint(const std::string& pattern,
                               const ConstraintArgs& args,
                               int variant) const override {
    return internal::PhraseConstraint(pattern, true, args, variant);
  }
  int NumMainPhrasings() const override {
    return internal::NumMainPhrasings(true);
  }
  std::string PhraseMainTask(const std::vector<std::string>& goals,
                             int variant) const override {
    return internal::PhraseMainTask(goals, true, variant);
  }
};

}  // namespace

// Side 2 m, floors 0.5 m apart, alternate floors rotated half a slot
// (docs/simulation.md, "Atrium building").
Vec3 AtriumSlot(int floor, int index, int rooms_on_floor) {
  constexpr double kSide = 2.0, kFloorHeight = 0.5;
  const double theta =
      2 * std::numbers::pi * (index + 0.5 * (floor % 2)) / rooms_on_floor;
  const double c = std::cos(theta), s = std::sin(theta);
  const double scale = (kSide / 2) / std::max(std::fabs(c), std::fabs(s));
  return {c * scale, s * scale, floor * kFloorHeight + 0.5 * kFloorHeight};
}

std::unique_ptr<const Domain> MakeDroneDomain() {
  return std::make_unique<DroneDomain>();
}

}  // namespace selp::domain::internal
