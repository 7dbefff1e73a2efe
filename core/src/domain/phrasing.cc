#include "phrasing.h"

#include <algorithm>
#include <functional>
#include <map>

namespace selp::domain::internal {
namespace {

// "the server room" for id server_room.
std::string The(const std::string& id) {
  std::string out = id;
  std::replace(out.begin(), out.end(), '_', ' ');
  return "the " + out;
}

using Render = std::function<std::string(
    const std::string& a, const std::string& b, const std::string& c)>;
using Table = std::map<std::string, std::vector<Render>>;

// Drone: a and b are rooms of the task, c is a room it need not visit.
const Table& DroneTable() {
  static const Table table = {
      {"ordered_visit",
       {[](auto& a, auto& b, auto&) { return "visit " + a + " before " + b; },
        [](auto& a, auto& b, auto&) {
          return "do not enter " + b + " until you have visited " + a;
        },
        [](auto& a, auto& b, auto&) {
          return b + " must not be visited before " + a;
        },
        [](auto& a, auto& b, auto&) {
          return "you may enter " + b + " only after visiting " + a;
        }}},
      {"response",
       {[](auto& a, auto& b, auto&) {
          return "whenever you visit " + a + ", visit " + b + " afterwards";
        },
        [](auto& a, auto& b, auto&) {
          return "every time you enter " + a + ", go to " + b +
                 " at some point later";
        },
        [](auto& a, auto& b, auto&) {
          return "if you fly to " + a + ", you must visit " + b + " later on";
        }}},
      {"sequenced_visit",
       {[](auto& a, auto& b, auto&) {
          return "visit " + a + " and later " + b;
        },
        [](auto& a, auto& b, auto&) {
          return "first reach " + a + ", then reach " + b;
        },
        [](auto& a, auto& b, auto&) {
          return "go to " + b + " at some point after you have been to " + a;
        },
        [](auto& a, auto& b, auto&) {
          return "fly to " + a + " and afterwards to " + b;
        }}},
      {"global_avoidance",
       {[](auto&, auto&, auto& c) { return "never enter " + c; },
        [](auto&, auto&, auto& c) { return "stay out of " + c; },
        [](auto&, auto&, auto& c) { return "avoid " + c + " at all times"; },
        [](auto&, auto&, auto& c) { return "do not fly into " + c; }}},
      {"future_avoidance",
       {[](auto& a, auto&, auto& c) {
          return "stay out of " + c + " until you reach " + a;
        },
        [](auto& a, auto&, auto& c) {
          return "do not enter " + c + " before you have visited " + a;
        },
        [](auto& a, auto&, auto& c) {
          return "avoid " + c + " until you have been to " + a;
        }}},
      {"no_immediate",
       {[](auto& a, auto& b, auto&) {
          return "do not fly to " + b + " right after " + a;
        },
        [](auto& a, auto& b, auto&) {
          return "never go directly from " + a + " to " + b;
        },
        [](auto& a, auto& b, auto&) {
          return "after " + a + ", do not head straight to " + b;
        }}},
      {"visit_once",
       {[](auto& a, auto&, auto&) { return "enter " + a + " at most once"; },
        [](auto& a, auto&, auto&) {
          return "visit " + a + " no more than once";
        },
        [](auto& a, auto&, auto&) {
          return "do not go back to " + a + " after your first visit";
        }}},
  };
  return table;
}

// Tabletop: a and b are blocks to put away, c is a block to leave alone.
const Table& TabletopTable() {
  static const Table table = {
      {"ordered_visit",
       {[](auto& a, auto& b, auto&) { return "move " + a + " before " + b; },
        [](auto& a, auto& b, auto&) {
          return "do not move " + b + " until " + a + " is in its box";
        },
        [](auto& a, auto& b, auto&) {
          return b + " may only be moved after " + a;
        },
        [](auto& a, auto& b, auto&) {
          return "put away " + a + " before you touch " + b;
        }}},
      {"response",
       {[](auto& a, auto& b, auto&) {
          return "whenever you move " + a + ", move " + b + " afterwards";
        },
        [](auto& a, auto& b, auto&) {
          return "every time " + a + " is moved, " + b + " must be moved later";
        },
        [](auto& a, auto& b, auto&) {
          return "if you pick up " + a + ", put away " + b +
                 " at some later point";
        }}},
      {"sequenced_visit",
       {[](auto& a, auto& b, auto&) { return "move " + a + " and later " + b; },
        [](auto& a, auto& b, auto&) {
          return "first put away " + a + ", then " + b;
        },
        [](auto& a, auto& b, auto&) {
          return "put away " + b + " at some point after " + a;
        }}},
      {"global_avoidance",
       {[](auto&, auto&, auto& c) { return "do not touch " + c; },
        [](auto&, auto&, auto& c) { return "never move " + c; },
        [](auto&, auto&, auto& c) { return "do not pick up " + c; },
        [](auto&, auto&, auto& c) { return "avoid " + c; }}},
      {"future_avoidance",
       {[](auto& a, auto&, auto& c) {
          return "do not move " + c + " until " + a + " is in its box";
        },
        [](auto& a, auto&, auto& c) {
          return "do not touch " + c + " before " + a + " has been put away";
        },
        [](auto& a, auto&, auto& c) {
          return "avoid " + c + " until you have moved " + a;
        }}},
  };
  return table;
}

const std::vector<Render>& RendersOf(const std::string& pattern, bool drone) {
  static const std::vector<Render> kNone;
  const Table& table = drone ? DroneTable() : TabletopTable();
  auto it = table.find(pattern);
  return it == table.end() ? kNone : it->second;
}

std::string List(const std::vector<std::string>& goals) {
  std::string out;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    out += (i == 0                  ? ""
            : i + 1 == goals.size() ? " and "
                                    : ", ") +
           The(goals[i]);
  }
  return out;
}

}  // namespace

int NumPhrasings(const std::string& pattern, bool drone) {
  return static_cast<int>(RendersOf(pattern, drone).size());
}

std::string PhraseConstraint(const std::string& pattern, bool drone,
                             const ConstraintArgs& args, int variant) {
  const std::vector<Render>& renders = RendersOf(pattern, drone);
  if (renders.empty()) return pattern;
  const Render& r = renders[static_cast<std::size_t>(variant) % renders.size()];
  return r(The(args.a), The(args.b), The(args.c));
}

int NumMainPhrasings(bool /*drone*/) { return 4; }

std::string PhraseMainTask(const std::vector<std::string>& goals, bool drone,
                           int variant) {
  const std::string list = List(goals);
  if (drone) {
    switch (variant % 4) {
      case 0:
        return "visit " + list;
      case 1:
        return "go to " + list + " in any order";
      case 2:
        return "fly to " + list;
      default:
        return "make sure the drone reaches " + list;
    }
  }
  switch (variant % 4) {
    case 0:
      return "put away " + list;
    case 1:
      return "move " + list + " into their boxes";
    case 2:
      return "pack " + list + " into the matching boxes";
    default:
      return "sort " + list + " into their target boxes";
  }
}

}  // namespace selp::domain::internal
