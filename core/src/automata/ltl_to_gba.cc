#include "ltl_to_gba.h"

#include <algorithm>
#include <bit>
#include <iterator>
#include <utility>

#include "selp/common/check.h"
#include "selp/ltl/nnf.h"
#include "selp/ltl/printer.h"

namespace selp::automata::internal {
namespace {

using ltl::Formula;
using ltl::Op;

// Memory bound: expansions and edges together may hold this many words
// (a term costs one plus its obligations and postponements) per state of
// the budget, plus a floor so that tiny budgets still work.
constexpr std::size_t kTermsPerState = 16;
constexpr std::size_t kTermsFloor = 4096;
constexpr std::size_t kMaxProps = 64;

bool Conflict(const Cube& a, const Cube& b) {
  return ((a.pos & b.neg) | (a.neg & b.pos)) != 0;
}

// Does `a` subsume `b` (weaker label, fewer obligations and postponements)?
// Then every word `b` leads to an accepting run on is also accepted via `a`.
template <class T>
bool Subsumes(const T& a, const T& b) {
  return (a.cube.pos & ~b.cube.pos) == 0 && (a.cube.neg & ~b.cube.neg) == 0 &&
         a.next.size() <= b.next.size() &&
         a.promises.size() <= b.promises.size() &&
         std::includes(b.next.begin(), b.next.end(), a.next.begin(),
                       a.next.end()) &&
         std::includes(b.promises.begin(), b.promises.end(), a.promises.begin(),
                       a.promises.end());
}

void SortedUnion(const std::vector<std::uint32_t>& a,
                 const std::vector<std::uint32_t>& b,
                 std::vector<std::uint32_t>& out) {
  out.clear();
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(),
                 std::back_inserter(out));
}

}  // namespace

std::size_t Tableau::VecHash::operator()(
    const std::vector<std::uint32_t>& v) const {
  std::uint64_t h = 0x84222325cbf29ce4ULL ^ v.size();
  for (std::uint32_t x : v) {
    h ^= x;
    h *= 0x100000001b3ULL;
    h ^= h >> 29;
  }
  return static_cast<std::size_t>(h);
}

Tableau::Tableau(const Budget& budget)
    : budget_(budget), poller_(budget_.stop, 1024) {}

Result<std::unique_ptr<Tableau>> Tableau::Create(
    const std::vector<Formula>& formulas, const Budget& budget) {
  std::unique_ptr<Tableau> t(new Tableau(budget));
  for (Formula f : formulas) {
    SELP_THROW_UNLESS(f, "null formula");
    std::vector<std::string> p = ltl::Propositions(f);
    t->props_.insert(t->props_.end(), p.begin(), p.end());
  }
  std::sort(t->props_.begin(), t->props_.end());
  t->props_.erase(std::unique(t->props_.begin(), t->props_.end()),
                  t->props_.end());
  if (t->props_.size() > kMaxProps) {
    return MakeError(ErrorCode::kInvalidArgument, "automata.budget_exceeded",
                     "Büchi automata are limited to " +
                         std::to_string(kMaxProps) + " propositions, got " +
                         std::to_string(t->props_.size()));
  }
  for (Formula f : formulas) {
    t->pos_.push_back(ltl::LtlNegationNormalForm(t->factory_, f, false));
    t->neg_.push_back(ltl::LtlNegationNormalForm(t->factory_, f, true));
  }
  // The factory makes no more nodes from here on: index by id.
  const std::size_t n = t->factory_.num_nodes();
  t->by_id_.resize(n);
  t->bit_.assign(n, -1);
  t->mark_.assign(n, -1);
  t->expansion_.resize(n);
  t->expanded_.assign(n, false);
  std::int32_t marks = 0;
  auto index = [&](Formula g) {
    t->by_id_[g.id()] = g;
    if (g.op() == Op::kAtom) {
      auto it = std::lower_bound(t->props_.begin(), t->props_.end(), g.name());
      t->bit_[g.id()] = static_cast<std::int32_t>(it - t->props_.begin());
    }
    const bool eventuality = g.op() == Op::kFinally || g.op() == Op::kUntil ||
                             g.op() == Op::kStrongRelease;
    if (eventuality && t->mark_[g.id()] < 0) t->mark_[g.id()] = marks++;
  };
  for (std::size_t i = 0; i < formulas.size(); ++i) {
    ltl::ForEachNode(t->pos_[i], index);
    ltl::ForEachNode(t->neg_[i], index);
  }
  t->marks_ = MarkSets(static_cast<std::size_t>(marks));
  return t;
}

Result<void> Tableau::Charge(const Terms& terms) {
  for (const Term& t : terms) {
    stored_terms_ += 1 + t.next.size() + t.promises.size();
  }
  const std::size_t cap = kTermsPerState * budget_.max_states + kTermsFloor;
  if (stored_terms_ > cap) return OverBudget(budget_.max_states);
  return {};
}

void Tableau::AddObligation(Formula f, std::vector<std::uint32_t>& next) const {
  auto add = [&](Formula g) {
    if (g.op() == Op::kTrue) return;
    auto it = std::lower_bound(next.begin(), next.end(), g.id());
    if (it == next.end() || *it != g.id()) next.insert(it, g.id());
  };
  if (f.op() == Op::kAnd) {
    for (Formula c : f.children()) add(c);  // `&` is flat
  } else {
    add(f);
  }
}

Result<void> Tableau::Simplify(Terms& terms) {
  if (terms.size() < 2) return {};
  auto weight = [](const Term& t) {
    return std::popcount(t.cube.pos | t.cube.neg) + t.next.size() +
           t.promises.size();
  };
  // A term can only be subsumed by one of no greater weight, so one pass in
  // weight order against the kept terms suffices (duplicates included).
  std::stable_sort(
      terms.begin(), terms.end(),
      [&](const Term& a, const Term& b) { return weight(a) < weight(b); });
  Terms kept;
  kept.reserve(terms.size());
  for (Term& t : terms) {
    bool subsumed = false;
    for (const Term& k : kept) {
      if (poller_.Tick()) {
        return Unexpected(budget_.stop.StopError("automata"));
      }
      if (Subsumes(k, t)) {
        subsumed = true;
        break;
      }
    }
    if (!subsumed) kept.push_back(std::move(t));
  }
  terms = std::move(kept);
  return {};
}

Result<Tableau::Terms> Tableau::Product(const Terms& a, const Terms& b) {
  Terms out;
  for (const Term& x : a) {
    for (const Term& y : b) {
      if (poller_.Tick()) {
        return Unexpected(budget_.stop.StopError("automata"));
      }
      if (Conflict(x.cube, y.cube)) continue;
      Term t;
      t.cube = {x.cube.pos | y.cube.pos, x.cube.neg | y.cube.neg};
      SortedUnion(x.next, y.next, t.next);
      SortedUnion(x.promises, y.promises, t.promises);
      out.push_back(std::move(t));
    }
    if (out.size() > budget_.max_states) return OverBudget(budget_.max_states);
  }
  if (auto ok = Simplify(out); !ok) return Unexpected(ok.error());
  return out;
}

Result<Tableau::Terms> Tableau::ExpandNode(Formula g) {
  auto of = [&](std::size_t i) -> const Terms& {
    return expansion_[g.child(i).id()];
  };
  // `g` itself as the next obligation, postponing its eventuality or not.
  auto again = [&](bool postpone) {
    Term t;
    t.next = {g.id()};
    if (postpone) t.promises = {static_cast<std::uint32_t>(mark_[g.id()])};
    return Terms{std::move(t)};
  };
  auto join = [&](Terms a, Result<Terms> b) -> Result<Terms> {
    if (!b) return Unexpected(b.error());
    a.insert(a.end(), std::make_move_iterator(b->begin()),
             std::make_move_iterator(b->end()));
    if (auto ok = Simplify(a); !ok) return Unexpected(ok.error());
    return a;
  };
  switch (g.op()) {
    case Op::kTrue:
      return Terms{Term{}};
    case Op::kFalse:
      return Terms{};
    case Op::kAtom: {
      Term t;
      t.cube.pos = std::uint64_t{1} << bit_[g.id()];
      return Terms{std::move(t)};
    }
    case Op::kNot: {  // NNF: only on atoms
      Term t;
      t.cube.neg = std::uint64_t{1} << bit_[g.child(0).id()];
      return Terms{std::move(t)};
    }
    case Op::kAnd: {
      Terms acc = of(0);
      for (std::size_t i = 1; i < g.num_children(); ++i) {
        auto next = Product(acc, of(i));
        if (!next) return Unexpected(next.error());
        acc = std::move(*next);
      }
      return acc;
    }
    case Op::kOr: {
      Terms acc;
      for (std::size_t i = 0; i < g.num_children(); ++i) {
        acc.insert(acc.end(), of(i).begin(), of(i).end());
      }
      if (auto ok = Simplify(acc); !ok) return Unexpected(ok.error());
      return acc;
    }
    case Op::kNext: {
      Term t;
      AddObligation(g.child(0), t.next);
      return Terms{std::move(t)};
    }
    case Op::kFinally:  // F c = c | X F c, postponing
      return join(of(0), again(true));
    case Op::kGlobally:  // G c = c & X G c
      return Product(of(0), again(false));
    case Op::kUntil:  // a U b = b | (a & X(a U b)), postponing
      return join(of(1), Product(of(0), again(true)));
    case Op::kWeakUntil:  // a W b = b | (a & X(a W b))
      return join(of(1), Product(of(0), again(false)));
    case Op::kRelease: {  // a R b = (a & b) | (b & X(a R b))
      auto both = Product(of(0), of(1));
      if (!both) return Unexpected(both.error());
      return join(std::move(*both), Product(of(1), again(false)));
    }
    case Op::kStrongRelease: {  // a M b = (a & b) | (b & X(a M b)), postp.
      auto both = Product(of(0), of(1));
      if (!both) return Unexpected(both.error());
      return join(std::move(*both), Product(of(1), again(true)));
    }
    default:
      break;
  }
  SELP_THROW_UNLESS(false, "not in negation normal form", ltl::OpName(g.op()));
  return Terms{};
}

Result<const Tableau::Terms*> Tableau::Expand(Formula f) {
  // Post-order over the part of f's DAG below the obligation, without
  // entering `X` (its operand is for the next step) or expanded nodes.
  struct Frame {
    Formula g;
    std::size_t next;
  };
  std::vector<Frame> stack;
  if (!expanded_[f.id()]) stack.push_back({f, 0});
  while (!stack.empty()) {
    Frame& top = stack.back();
    const Formula g = top.g;
    const bool descend = g.op() != Op::kNext && g.op() != Op::kNot;
    if (descend && top.next < g.num_children()) {
      const Formula c = g.child(top.next++);
      if (!expanded_[c.id()]) stack.push_back({c, 0});
      continue;
    }
    stack.pop_back();
    if (expanded_[g.id()]) continue;
    auto terms = ExpandNode(g);
    if (!terms) return Unexpected(terms.error());
    if (auto ok = Charge(*terms); !ok) return Unexpected(ok.error());
    expansion_[g.id()] = std::move(*terms);
    expanded_[g.id()] = true;
  }
  return &expansion_[f.id()];
}

void Tableau::Reduce(std::vector<std::uint32_t>& obligations) const {
  if (obligations.size() < 2) return;
  auto has = [&](Formula g) {
    return std::binary_search(obligations.begin(), obligations.end(), g.id());
  };
  // Removing by these rules never removes a formula that justified its own
  // removal (they only go from G x down to x and from x up to its parents),
  // so the conjunction is unchanged.
  std::vector<std::uint32_t> implied;
  for (std::uint32_t id : obligations) {
    const Formula f = by_id_[id];
    if (f.op() == Op::kGlobally) {
      const Formula c = f.child(0);
      if (c.op() == Op::kAnd) {
        for (Formula d : c.children()) {
          if (has(d)) implied.push_back(d.id());
        }
      } else if (has(c)) {
        implied.push_back(c.id());
      }
    }
    const bool eventual = f.op() == Op::kFinally || f.op() == Op::kUntil ||
                          f.op() == Op::kWeakUntil;
    if (eventual && has(f.child(f.num_children() - 1))) implied.push_back(id);
  }
  if (implied.empty()) return;
  std::sort(implied.begin(), implied.end());
  std::vector<std::uint32_t> kept;
  std::set_difference(obligations.begin(), obligations.end(), implied.begin(),
                      implied.end(), std::back_inserter(kept));
  obligations = std::move(kept);
}

Result<std::uint32_t> Tableau::Intern(std::vector<std::uint32_t> obligations) {
  auto it = state_of_.find(obligations);
  if (it != state_of_.end()) return it->second;
  if (states_.size() >= budget_.max_states) {
    return OverBudget(budget_.max_states);
  }
  const auto id = static_cast<std::uint32_t>(states_.size());
  state_of_.emplace(obligations, id);
  states_.push_back(std::move(obligations));
  edges_.emplace_back();
  done_.push_back(false);
  return id;
}

Result<std::uint32_t> Tableau::Conjunction(
    const std::vector<std::pair<std::size_t, bool>>& conjuncts) {
  std::vector<std::uint32_t> obligations;
  for (const auto& [i, negate] : conjuncts) {
    AddObligation(negate ? neg_.at(i) : pos_.at(i), obligations);
  }
  Reduce(obligations);
  return Intern(std::move(obligations));
}

Result<std::span<const GbaEdge>> Tableau::Successors(std::uint32_t s) {
  if (done_[s]) return std::span<const GbaEdge>(edges_[s]);
  // The expansion of the conjunction of the obligations.
  Terms terms{Term{}};
  const std::vector<std::uint32_t> obligations = states_[s];
  for (std::uint32_t f : obligations) {
    auto e = Expand(by_id_[f]);
    if (!e) return Unexpected(e.error());
    auto next = Product(terms, **e);
    if (!next) return Unexpected(next.error());
    terms = std::move(*next);
    if (terms.empty()) break;
  }
  if (terms.size() > 1) {
    for (Term& t : terms) Reduce(t.next);
    if (auto ok = Simplify(terms); !ok) return Unexpected(ok.error());
  } else if (terms.size() == 1) {
    Reduce(terms[0].next);
  }
  if (auto ok = Charge(terms); !ok) return Unexpected(ok.error());
  std::vector<GbaEdge> edges;
  edges.reserve(terms.size());
  for (Term& t : terms) {
    auto dst = Intern(std::move(t.next));
    if (!dst) return Unexpected(dst.error());
    edges.push_back({*dst, t.cube, marks_.AllBut(t.promises)});
  }
  edges_[s] = std::move(edges);
  done_[s] = true;
  return std::span<const GbaEdge>(edges_[s]);
}

std::span<const GbaEdge> Tableau::Known(std::uint32_t s) const {
  if (s >= done_.size() || !done_[s]) return {};
  return edges_[s];
}

std::string Tableau::StateName(std::uint32_t s) {
  std::vector<Formula> parts;
  for (std::uint32_t f : states_[s]) parts.push_back(by_id_[f]);
  return ltl::ToString(factory_.And(std::move(parts)));
}

}  // namespace selp::automata::internal
