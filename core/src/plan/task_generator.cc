#include "selp/plan/task_generator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "task_phrasing.h"

namespace selp::plan {
namespace {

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

const char* kColors[] = {"red", "green", "blue", "yellow"};

// Different seed spaces for the two splits, so layouts never coincide.
std::uint64_t LayoutSeed(Split split, std::uint64_t seed, int layout,
                         domain::DomainKind domain) {
  std::uint64_t h = seed * 0x9e3779b97f4a7c15ULL + layout;
  h ^= (split == Split::kTrain ? 0x5151ULL : 0xa3a3ULL) << 40;
  h ^= (domain == domain::DomainKind::kDrone ? 1ULL : 2ULL) << 56;
  h ^= h >> 31;
  return h * 0xbf58476d1ce4e5b9ULL;
}

double Jitter(std::mt19937_64& rng, double amplitude) {
  return (static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2 - 1) * amplitude;
}

domain::Environment DroneLayout(std::mt19937_64& rng) {
  domain::Environment env;
  env.kind = domain::DomainKind::kDrone;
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
      domain::Room room;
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

domain::Environment TabletopLayout(std::mt19937_64& rng) {
  domain::Environment env;
  env.kind = domain::DomainKind::kTabletop;
  const double box_azimuth[] = {100, 140, -140, -100};
  std::vector<int> box_of_color = {0, 1, 2, 3};
  std::shuffle(box_of_color.begin(), box_of_color.end(), rng);
  for (int b = 0; b < 4; ++b) {
    const double a = box_azimuth[b] * std::numbers::pi / 180;
    domain::Box box;
    box.id = "box_" + std::to_string(b + 1);
    box.position = {0.45 * std::cos(a), 0.45 * std::sin(a), 0.0};
    env.boxes.push_back(box);
  }
  // 16 blocks, colours permuted over the 16 rack slots.
  std::vector<int> colors;
  for (int c = 0; c < 4; ++c) colors.insert(colors.end(), 4, c);
  std::shuffle(colors.begin(), colors.end(), rng);
  const double rack_azimuth[] = {65, 25, -25, -65};
  int count[4] = {0, 0, 0, 0};
  for (int r = 0; r < 4; ++r) {
    const double a = rack_azimuth[r] * std::numbers::pi / 180;
    const double cx = 0.55 * std::cos(a), cy = 0.55 * std::sin(a);
    const double tx = -std::sin(a), ty = std::cos(a);  // rack tangent
    for (int slot = 0; slot < 4; ++slot) {
      const int color = colors[r * 4 + slot];
      const double offset = (slot - 1.5) * 0.07;
      domain::Block block;
      block.color = kColors[color];
      block.id = block.color + "_block_" + std::to_string(++count[color]);
      block.rack = "rack_" + std::to_string(r + 1);
      block.position = {cx + tx * offset + Jitter(rng, 0.005),
                        cy + ty * offset + Jitter(rng, 0.005), 0.12};
      block.target = env.boxes[box_of_color[color]].id;
      block.aliases = {block.color + " block"};
      env.blocks.push_back(block);
    }
  }
  return env;
}

// One constraint over goals (a, b) or a non-goal item c: its pattern and
// formula from `rng` (the structure stream), its English from `phrasing`.
GeneratedConstraint MakeConstraint(std::mt19937_64& rng,
                                   std::mt19937_64& phrasing, bool drone,
                                   const std::vector<std::string>& goals,
                                   const std::vector<std::string>& others) {
  std::vector<std::string> g = goals;
  std::shuffle(g.begin(), g.end(), rng);
  const std::string& a = g[0];
  const std::string& b = g[1];
  const std::string c = others.empty() ? g[1] : others[rng() % others.size()];
  GeneratedConstraint out;
  switch (rng() % (drone ? 7 : 5)) {
    case 0:
      out = {"ordered_visit", "!" + b + " U " + a, ""};
      break;
    case 1:
      out = {"response", "G(" + a + " -> F " + b + ")", ""};
      break;
    case 2:
      out = {"sequenced_visit", "F(" + a + " & F " + b + ")", ""};
      break;
    case 3:
      out = {"global_avoidance", "G !" + c, ""};
      break;
    case 4:
      out = {"future_avoidance", "!" + c + " U " + a, ""};
      break;
    case 5:
      out = {"no_immediate", "G(" + a + " -> N !" + b + ")", ""};
      break;
    default:
      out = {"visit_once", "G(" + a + " -> N G !" + a + ")", ""};
      break;
  }
  const int n = internal::NumPhrasings(out.pattern, drone);
  out.phrasing = static_cast<int>(phrasing() % static_cast<unsigned>(n));
  out.text =
      internal::PhraseConstraint(out.pattern, drone, {a, b, c}, out.phrasing);
  return out;
}

}  // namespace

domain::Environment GenerateLayout(domain::DomainKind domain, Split split,
                                   std::uint64_t seed, int layout) {
  std::mt19937_64 rng(LayoutSeed(split, seed, layout, domain));
  return domain == domain::DomainKind::kDrone ? DroneLayout(rng)
                                              : TabletopLayout(rng);
}

GeneratedTask GenerateTask(const TaskOptions& options, int index) {
  const int layout = index % std::max(1, options.layouts);
  GeneratedTask task;
  task.env =
      GenerateLayout(options.domain, options.split, options.seed, layout);
  const bool drone = options.domain == domain::DomainKind::kDrone;
  task.layout_id = std::string(drone ? "drone" : "tabletop") +
                   (options.split == Split::kTrain ? "-train-" : "-test-") +
                   std::to_string(layout);
  task.id = task.layout_id + "-task-" + std::to_string(index);
  std::mt19937_64 rng(
      LayoutSeed(options.split, options.seed + 7919, index, options.domain));
  std::vector<std::string> items = task.env.ActionIds();
  std::shuffle(items.begin(), items.end(), rng);
  const int goals =
      drone ? 4 + static_cast<int>(rng() % 4) : 3 + static_cast<int>(rng() % 4);
  task.goals.assign(items.begin(), items.begin() + goals);
  const std::vector<std::string> others(items.begin() + goals, items.end());
  for (std::size_t i = 0; i < task.goals.size(); ++i) {
    task.main_formula += (i ? " & F " : "F ") + task.goals[i];
  }
  // The phrasings come from their own stream: `rng` must draw exactly what
  // it drew before phrasings existed (the planner weights are trained on
  // these tasks).
  std::mt19937_64 phrasing(
      LayoutSeed(options.split, options.seed + 104729, index, options.domain) ^
      0x7068726173650000ULL);
  task.main_phrasing = static_cast<int>(
      phrasing() % static_cast<unsigned>(internal::NumMainPhrasings(drone)));
  task.main_text =
      internal::PhraseMainTask(task.goals, drone, task.main_phrasing);
  const int span = options.max_constraints - options.min_constraints + 1;
  const int count =
      options.min_constraints + static_cast<int>(rng() % std::max(1, span));
  task.formula = task.main_formula;
  for (int i = 0; i < count; ++i) {
    GeneratedConstraint c =
        MakeConstraint(rng, phrasing, drone, task.goals, others);
    task.formula += " & (" + c.formula + ")";
    task.constraints.push_back(std::move(c));
  }
  return task;
}

}  // namespace selp::plan
