// The tabletop domain: a 7-DOF arm moving blocks from racks into boxes
// (docs/environments.md, docs/simulation.md). Everything core/ knows about
// it; its physics and picture are sim/src/tabletop.cc and sim/src/svg.cc.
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
using namespace motion;

constexpr int kMaxBlocks = 56;  // the mask shares 64 bits with `last`
constexpr int kLastShift = 56;
constexpr DomainState kMaskBits = (DomainState{1} << kLastShift) - 1;

const char* kColors[] = {"red", "green", "blue", "yellow"};

double Jitter(std::mt19937_64& rng, double amplitude) {
  return (static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2 - 1) * amplitude;
}

double Distance(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Where a block goes: its target box's floor centre, resting on it.
Vec3 PlaceCentre(const Environment& env, const Block& block) {
  const Box* box = env.FindBox(block.target);
  if (box == nullptr) return block.position;
  return {box->position[0], box->position[1],
          box->position[2] + kDefaultBlockEdge / 2};
}

struct ArmState {
  Vec3 position;
  Mat3 rotation;
};

// The carrot time of the 8 phases' tool path plus the fixed holds and a
// calibrated settling time per moving phase.
double MoveSteps(const Environment& env, const ArmState& start,
                 const Block& block, ArmState* end) {
  const auto phases = MovePhases(env.arm.base, block.position,
                                 PlaceCentre(env, block), kDefaultBlockEdge);
  ArmState state = start;
  double steps = 0;
  for (const ArmPhase& phase : phases) {
    if (phase.hold_steps > 0) {
      steps += phase.hold_steps;
      continue;
    }
    const Mat3 rotation = ToolDown(phase.yaw);
    const double length =
        phase.arc ? ArcLength(state.position, phase.target, env.arm.base)
                  : Distance(state.position, phase.target);
    const double angle = RotationAngle(state.rotation, rotation);
    steps +=
        kControlHz * PhaseDuration(length, angle) + CostModel::kArmPhaseOffset;
    state = {phase.target, rotation};
  }
  if (end != nullptr) *end = state;
  return steps;
}

class TabletopDomain final : public Domain {
 public:
  std::string_view name() const override { return "tabletop"; }
  std::string_view action_noun() const override { return "block"; }
  std::string_view action_noun_plural() const override { return "blocks"; }

  void Parse(ObjectReader& top, EnvReader& reader,
             Environment& env) const override {
    const std::string& pointer = reader.root();
    std::set<std::string> seen;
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
  }

  void ToJson(const Environment& env, json& out) const override {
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

  std::vector<std::string> ActionIds(const Environment& env) const override {
    std::vector<std::string> ids;
    for (const Block& b : env.blocks) ids.push_back(b.id);
    return ids;
  }

  // Each block moves at most once: the state is the bit mask of moved
  // blocks, with the last block + 1 in the top byte.
  int max_actions() const override { return kMaxBlocks; }
  std::string_view rules_text() const override {
    return "each block moved at most once";
  }
  int LastAction(DomainState d) const override {
    return static_cast<int>(d >> kLastShift) - 1;
  }
  bool Feasible(DomainState d, int action) const override {
    return ((d >> action) & 1) == 0;
  }
  DomainState Next(DomainState d, int action) const override {
    return ((d & kMaskBits) | (DomainState{1} << action)) |
           (static_cast<DomainState>(action + 1) << kLastShift);
  }
  DomainState FutureKey(DomainState d) const override { return d & kMaskBits; }
  // A moved block never moves again.
  std::uint64_t RemainingActions(DomainState d) const override {
    return ~(d & kMaskBits);
  }

  std::vector<double> StepCosts(const Environment& env) const override {
    const std::size_t n = env.blocks.size();
    std::vector<double> cost((n + 1) * n, 0.0);
    const ToolPose initial = IiwaToolPose(env.arm.base, env.arm.joints);
    const ArmState start{initial.position, initial.rotation};
    std::vector<ArmState> after(n);
    for (std::size_t to = 0; to < n; ++to) {
      cost[to] = MoveSteps(env, start, env.blocks[to], &after[to]);
    }
    for (std::size_t from = 0; from < n; ++from) {
      for (std::size_t to = 0; to < n; ++to) {
        cost[(from + 1) * n + to] =
            MoveSteps(env, after[from], env.blocks[to], nullptr);
      }
    }
    return cost;
  }

  std::uint64_t seed_tag() const override { return 2; }

  // 16 blocks on 4 racks with 4 boxes.
  Environment GenerateLayout(std::mt19937_64& rng) const override {
    Environment env;
    env.kind = DomainKind::kTabletop;
    const double box_azimuth[] = {100, 140, -140, -100};
    std::vector<int> box_of_color = {0, 1, 2, 3};
    std::shuffle(box_of_color.begin(), box_of_color.end(), rng);
    for (int b = 0; b < 4; ++b) {
      const double a = box_azimuth[b] * std::numbers::pi / 180;
      Box box;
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
        Block block;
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
  int min_goals() const override { return 3; }
  int goal_choices() const override { return 4; }
  const std::vector<std::string>& constraint_patterns() const override {
    static const std::vector<std::string> patterns = {
        "ordered_visit", "response", "sequenced_visit", "global_avoidance",
        "future_avoidance"};
    return patterns;
  }

  int NumPhrasings(const std::string& pattern) const override {
    return internal::NumPhrasings(pattern, false);
  }
  std::string PhraseConstraint(const std::string& pattern,
                               const ConstraintArgs& args,
                               int variant) const override {
    return internal::PhraseConstraint(pattern, false, args, variant);
  }
  int NumMainPhrasings() const override {
    return internal::NumMainPhrasings(false);
  }
  std::string PhraseMainTask(const std::vector<std::string>& goals,
                             int variant) const override {
    return internal::PhraseMainTask(goals, false, variant);
  }
};

}  // namespace

std::unique_ptr<const Domain> MakeTabletopDomain() {
  return std::make_unique<TabletopDomain>();
}

}  // namespace selp::domain::internal
