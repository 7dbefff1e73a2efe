// Emptiness of transition-based generalised Büchi automata explored on the
// fly: Couvreur's SCC algorithm (FM'99), iterative, with an accepting lasso
// rebuilt by breadth-first searches. Private to automata/.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "selp/automata/buchi.h"
#include "selp/common/check.h"
#include "selp/common/error.h"
#include "selp/common/stop_token.h"

namespace selp::automata::internal {

/// One transition; `acc` indexes the graph's mark sets.
struct GbaEdge {
  std::uint32_t dst;
  Cube label;
  std::uint32_t acc;
};

/// A lasso as the cubes of the transitions taken.
struct CubeLasso {
  std::vector<Cube> prefix;
  std::vector<Cube> cycle;
};

// The mark sets of a graph as dense bit vectors of `words` 64-bit words.
class MarkSets {
 public:
  MarkSets() : MarkSets(0) {}
  explicit MarkSets(std::size_t num_marks)
      : num_marks_(num_marks), words_((num_marks + 63) / 64) {
    all_.assign(words_, ~std::uint64_t{0});
    if (num_marks % 64 != 0)
      all_.back() = (std::uint64_t{1} << (num_marks % 64)) - 1;
  }
  std::size_t num_marks() const { return num_marks_; }
  std::size_t words() const { return words_; }
  const std::uint64_t* all() const { return all_.data(); }
  // The set of every mark except `missing` (sorted, each < num_marks).
  std::uint32_t AllBut(const std::vector<std::uint32_t>& missing) {
    auto [it, fresh] = by_missing_.try_emplace(
        missing, static_cast<std::uint32_t>(missing_.size()));
    if (fresh) {
      const std::size_t at = sets_.size();
      sets_.insert(sets_.end(), all_.begin(), all_.end());
      for (std::uint32_t m : missing) {
        sets_[at + m / 64] &= ~(std::uint64_t{1} << (m % 64));
      }
      missing_.push_back(missing);
    }
    return it->second;
  }
  // The marks set `id` lacks (as given to AllBut).
  const std::vector<std::uint32_t>& Missing(std::uint32_t id) const {
    return missing_[id];
  }
  const std::uint64_t* Get(std::uint32_t id) const {
    return words_ == 0 ? nullptr : sets_.data() + std::size_t{id} * words_;
  }

 private:
  struct VecHash {
    std::size_t operator()(const std::vector<std::uint32_t>& v) const {
      std::size_t h = v.size();
      for (std::uint32_t x : v) h = h * 0x9e3779b97f4a7c15ULL + x;
      return h;
    }
  };
  std::size_t num_marks_;
  std::size_t words_;
  std::vector<std::uint64_t> all_;
  std::vector<std::uint64_t> sets_;
  std::vector<std::vector<std::uint32_t>> missing_;
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, VecHash>
      by_missing_;
};

inline tl::unexpected<Error> OverBudget(std::size_t max_states) {
  return MakeError(ErrorCode::kInvalidArgument, "automata.budget_exceeded",
                   "the automaton needs more than " +
                       std::to_string(max_states) +
                       " states (automaton budget)");
}

// Finds an accepting lasso from `initial` in `graph`, which provides
//   Result<std::span<const GbaEdge>> Successors(std::uint32_t s)
//       (computes them on first call; spans stay valid),
//   std::span<const GbaEdge> Known(std::uint32_t s)
//       (empty unless Successors(s) was called),
//   const MarkSets& marks() const.
// State numbers are dense enough to index vectors.
template <class Graph>
Result<std::optional<CubeLasso>> FindLasso(Graph& graph, std::uint32_t initial,
                                           const Budget& budget) {
  const MarkSets& marks = graph.marks();
  const std::size_t words = marks.words();
  const std::uint64_t* all = marks.all();
  auto covers = [&](const std::uint64_t* acc) {
    for (std::size_t w = 0; w < words; ++w) {
      if (acc[w] != all[w]) return false;
    }
    return true;
  };

  // number[s]: 0 unvisited, > 0 depth-first number of a live state, -1 for
  // states whose SCC is complete (and not accepting).
  std::vector<std::int64_t> number;
  auto num = [&](std::uint32_t s) -> std::int64_t& {
    if (s >= number.size()) number.resize(std::size_t{s} * 2 + 1, 0);
    return number[s];
  };
  struct Root {
    std::int64_t number;
    std::size_t live_at;  // position of the root in `live`
  };
  std::vector<Root> roots;
  std::vector<std::uint64_t> root_acc;  // words per root
  std::vector<std::uint64_t> arc_acc;   // mark set of the edge into a root
  struct Todo {
    std::uint32_t state;
    std::span<const GbaEdge> edges;
    std::size_t next;
  };
  std::vector<Todo> todo;
  std::vector<std::uint32_t> live;
  std::int64_t counter = 0;
  StopPoller poller(budget.stop, 256);

  // `via`: the mark set of the edge leading to `s`, if any. Read only after
  // Successors(), which may add mark sets (and move their storage).
  auto push = [&](std::uint32_t s,
                  std::optional<std::uint32_t> via) -> Result<void> {
    auto edges = graph.Successors(s);
    if (!edges) return Unexpected(edges.error());
    num(s) = ++counter;
    roots.push_back({counter, live.size()});
    root_acc.insert(root_acc.end(), words, 0);
    const std::uint64_t* arc = via ? marks.Get(*via) : nullptr;
    for (std::size_t w = 0; w < words; ++w) {
      arc_acc.push_back(arc ? arc[w] : 0);
    }
    live.push_back(s);
    todo.push_back({s, *edges, 0});
    return {};
  };

  std::optional<std::size_t> found;  // live position of the accepting root
  if (auto ok = push(initial, std::nullopt); !ok) {
    return Unexpected(ok.error());
  }
  while (!todo.empty() && !found) {
    if (poller.Tick()) return Unexpected(budget.stop.StopError("automata"));
    Todo& top = todo.back();
    if (top.next < top.edges.size()) {
      const GbaEdge& e = top.edges[top.next++];
      const std::int64_t n = num(e.dst);
      if (n == 0) {
        if (auto ok = push(e.dst, e.acc); !ok) {
          return Unexpected(ok.error());
        }
        continue;
      }
      if (n < 0) continue;
      // A cycle: merge every root above the destination into one SCC.
      std::vector<std::uint64_t> acc(words, 0);
      if (const std::uint64_t* a = marks.Get(e.acc)) {
        std::copy(a, a + words, acc.begin());
      }
      while (roots.back().number > n) {
        for (std::size_t w = 0; w < words; ++w) {
          acc[w] |= root_acc[root_acc.size() - words + w] |
                    arc_acc[arc_acc.size() - words + w];
        }
        roots.pop_back();
        root_acc.resize(root_acc.size() - words);
        arc_acc.resize(arc_acc.size() - words);
      }
      std::uint64_t* racc = root_acc.data() + root_acc.size() - words;
      for (std::size_t w = 0; w < words; ++w) racc[w] |= acc[w];
      if (covers(racc)) found = roots.back().live_at;
      continue;
    }
    const std::uint32_t s = top.state;
    todo.pop_back();
    if (roots.back().number == num(s)) {
      // `s` roots a complete, non-accepting SCC: retire its states.
      for (std::size_t i = roots.back().live_at; i < live.size(); ++i) {
        num(live[i]) = -1;
      }
      live.resize(roots.back().live_at);
      roots.pop_back();
      root_acc.resize(root_acc.size() - words);
      arc_acc.resize(arc_acc.size() - words);
    }
  }
  if (!found) return std::optional<CubeLasso>{};

  // The accepting SCC: every live state from the root on.
  std::unordered_map<std::uint32_t, bool> in_scc;
  for (std::size_t i = *found; i < live.size(); ++i) in_scc[live[i]] = true;
  auto member = [&](std::uint32_t s) { return in_scc.count(s) > 0; };

  // Breadth-first from `from` over known edges (restricted to the SCC when
  // `inside`) until `goal(edge)` holds for an edge leaving a dequeued state;
  // returns the edges of the path, the goal edge last.
  struct Step {
    std::uint32_t state;
    std::int64_t parent;  // index into `visits`
    const GbaEdge* edge;  // edge from the parent
  };
  auto search = [&](std::uint32_t from, bool inside,
                    auto goal) -> std::optional<std::vector<const GbaEdge*>> {
    std::vector<Step> visits{{from, -1, nullptr}};
    std::unordered_map<std::uint32_t, bool> seen{{from, true}};
    for (std::size_t v = 0; v < visits.size(); ++v) {
      for (const GbaEdge& e : graph.Known(visits[v].state)) {
        if (inside && !member(e.dst)) continue;
        if (goal(e)) {
          std::vector<const GbaEdge*> path{&e};
          for (std::int64_t p = static_cast<std::int64_t>(v); p > 0;
               p = visits[p].parent) {
            path.push_back(visits[p].edge);
          }
          std::reverse(path.begin(), path.end());
          return path;
        }
        if (seen.emplace(e.dst, true).second) {
          visits.push_back({e.dst, static_cast<std::int64_t>(v), &e});
        }
      }
    }
    return std::nullopt;
  };

  CubeLasso lasso;
  std::uint32_t start = initial;
  if (!member(initial)) {
    auto path =
        search(initial, false, [&](const GbaEdge& e) { return member(e.dst); });
    SELP_DEMAND(path.has_value());
    for (const GbaEdge* e : *path) lasso.prefix.push_back(e->label);
    start = path->back()->dst;
  }
  // Collect the marks greedily, nearest edge first, then close the cycle.
  std::vector<std::uint64_t> missing(all, all + words);
  auto any_missing = [&] {
    return std::any_of(missing.begin(), missing.end(),
                       [](std::uint64_t w) { return w != 0; });
  };
  std::uint32_t at = start;
  while (any_missing()) {
    auto path = search(at, true, [&](const GbaEdge& e) {
      const std::uint64_t* a = marks.Get(e.acc);
      for (std::size_t w = 0; w < words; ++w) {
        if (a[w] & missing[w]) return true;
      }
      return false;
    });
    SELP_DEMAND(path.has_value());
    for (const GbaEdge* e : *path) {
      lasso.cycle.push_back(e->label);
      const std::uint64_t* a = marks.Get(e->acc);
      for (std::size_t w = 0; w < words; ++w) missing[w] &= ~a[w];
    }
    at = path->back()->dst;
  }
  if (at != start || lasso.cycle.empty()) {
    auto path =
        search(at, true, [&](const GbaEdge& e) { return e.dst == start; });
    SELP_DEMAND(path.has_value());
    for (const GbaEdge* e : *path) lasso.cycle.push_back(e->label);
  }
  return std::optional<CubeLasso>{std::move(lasso)};
}

}  // namespace selp::automata::internal
