#include "selp/sim/scenarios.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace selp::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// std::mt19937_64 is fully specified; the conversions below are ours, so
// scenes are identical across standard libraries.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double Uniform(double lo, double hi) {
    const double u = double(engine_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }
  std::size_t Below(std::size_t n) { return std::size_t(engine_() % n); }
  template <class T>
  void Shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) {
      std::swap(v[i - 1], v[Below(i)]);
    }
  }

 private:
  std::mt19937_64 engine_;
};

domain::Vec3 Slot(int floor, int index, int per_floor) {
  constexpr double kSide = 2.0, kFloorHeight = 0.5;
  const double theta = 2 * kPi * (index + 0.5 * (floor % 2)) / per_floor;
  const double c = std::cos(theta), s = std::sin(theta);
  const double scale = (kSide / 2) / std::max(std::fabs(c), std::fabs(s));
  return {c * scale, s * scale, floor * kFloorHeight + 0.5 * kFloorHeight};
}

}  // namespace

domain::Environment GenerateAtriumBuilding(std::uint64_t seed, int floors,
                                           int rooms) {
  Rng rng(seed);
  floors = std::max(1, floors);
  rooms = std::max(floors, rooms);
  struct Place {
    int floor, index, per_floor;
  };
  std::vector<Place> places;
  for (int f = 0; f < floors; ++f) {
    const int per_floor = rooms / floors + (f < rooms % floors ? 1 : 0);
    for (int j = 0; j < per_floor; ++j) places.push_back({f, j, per_floor});
  }
  rng.Shuffle(places);
  domain::Environment env;
  env.kind = domain::DomainKind::kDrone;
  for (int i = 0; i < rooms; ++i) {
    const Place& p = places[std::size_t(i)];
    domain::Room room;
    room.id = "room" + std::to_string(i + 1);
    room.floor = p.floor;
    room.position = Slot(p.floor, p.index, p.per_floor);
    room.position[0] += rng.Uniform(-0.1, 0.1);
    room.position[1] += rng.Uniform(-0.1, 0.1);
    env.rooms.push_back(std::move(room));
  }
  env.start = {rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05),
               0.5 + rng.Uniform(-0.05, 0.05)};
  return env;
}

domain::Environment GenerateTabletopScene(std::uint64_t seed) {
  Rng rng(seed);
  const std::vector<std::string> colours{"red", "green", "blue", "yellow"};
  domain::Environment env;
  env.kind = domain::DomainKind::kTabletop;
  const double box_azimuth[4] = {100, 140, -140, -100};
  std::vector<int> box_colour{0, 1, 2, 3};
  rng.Shuffle(box_colour);
  std::vector<std::string> colour_box(4);
  for (int b = 0; b < 4; ++b) {
    domain::Box box;
    box.id = "box" + std::to_string(b + 1);
    const double a = box_azimuth[b] * kPi / 180;
    box.position = {0.45 * std::cos(a), 0.45 * std::sin(a), 0.0};
    box.aliases = {"the " + colours[std::size_t(box_colour[b])] + " box"};
    colour_box[std::size_t(box_colour[b])] = box.id;
    env.boxes.push_back(std::move(box));
  }
  std::vector<int> slot_colour;
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k < 4; ++k) slot_colour.push_back(c);
  }
  rng.Shuffle(slot_colour);
  const double rack_azimuth[4] = {65, 25, -25, -65};
  int count[4] = {0, 0, 0, 0};
  for (int r = 0; r < 4; ++r) {
    const double a = rack_azimuth[r] * kPi / 180;
    const double cx = 0.55 * std::cos(a), cy = 0.55 * std::sin(a);
    const double tx = -std::sin(a), ty = std::cos(a);  // rack tangent
    for (int s = 0; s < 4; ++s) {
      const int c = slot_colour[std::size_t(4 * r + s)];
      const double offset = (s - 1.5) * 0.07;
      domain::Block block;
      block.id = colours[std::size_t(c)] + std::to_string(++count[c]);
      block.color = colours[std::size_t(c)];
      block.rack = "rack" + std::to_string(r + 1);
      block.target = colour_box[std::size_t(c)];
      block.position = {cx + tx * offset + rng.Uniform(-0.005, 0.005),
                        cy + ty * offset + rng.Uniform(-0.005, 0.005), 0.12};
      env.blocks.push_back(std::move(block));
    }
  }
  // Declaration order by id, so action indices do not leak the layout.
  std::sort(env.blocks.begin(), env.blocks.end(),
            [](const domain::Block& a, const domain::Block& b) {
              return a.id < b.id;
            });
  return env;
}

std::vector<std::string> RandomPlan(const domain::Environment& env,
                                    std::uint64_t seed, int length) {
  Rng rng(seed);
  std::vector<std::string> ids = env.ActionIds();
  rng.Shuffle(ids);
  ids.resize(std::min(ids.size(), std::size_t(std::max(0, length))));
  return ids;
}

}  // namespace selp::sim
