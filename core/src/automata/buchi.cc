#include "selp/automata/buchi.h"

#include <algorithm>
#include <deque>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "selp/common/check.h"
#include "selp/ltl/printer.h"
#include "selp/ltl/trace_eval.h"

#include "gba_emptiness.h"
#include "ltl_to_gba.h"

namespace selp::automata {
namespace {

using internal::CubeLasso;
using internal::GbaEdge;
using internal::MarkSets;
using internal::Tableau;

// The step of a lasso read on a transition labelled `cube`: its positive
// literals true, every other proposition false.
std::vector<std::string> StepOf(const std::vector<std::string>& props,
                                Cube cube) {
  std::vector<std::string> step;
  for (std::size_t i = 0; i < props.size(); ++i) {
    if ((cube.pos >> i) & 1) step.push_back(props[i]);
  }
  return step;
}

// The same word, written shorter: u·x (v·x)^ω = u (x·v)^ω, and a cycle
// w^k (k > 1) is w.
void Normalise(Lasso& lasso) {
  Trace& u = lasso.prefix;
  Trace& v = lasso.cycle;
  while (!u.empty() && u.back() == v.back()) {
    std::rotate(v.rbegin(), v.rbegin() + 1, v.rend());
    u.pop_back();
  }
  for (std::size_t period = 1; period < v.size(); ++period) {
    if (v.size() % period != 0) continue;
    bool repeats = true;
    for (std::size_t i = period; i < v.size() && repeats; ++i) {
      repeats = v[i] == v[i - period];
    }
    if (repeats) {
      v.resize(period);
      break;
    }
  }
}

Lasso ToLasso(const CubeLasso& raw, const std::vector<std::string>& props) {
  Lasso lasso;
  for (Cube c : raw.prefix) lasso.prefix.push_back(StepOf(props, c));
  for (Cube c : raw.cycle) lasso.cycle.push_back(StepOf(props, c));
  Normalise(lasso);
  return lasso;
}

std::uint64_t LetterOf(const std::vector<std::string>& props,
                       const std::vector<std::string>& step) {
  std::uint64_t letter = 0;
  for (const std::string& name : step) {
    auto it = std::lower_bound(props.begin(), props.end(), name);
    if (it != props.end() && *it == name) {
      letter |= std::uint64_t{1} << (it - props.begin());
    }
  }
  return letter;
}

bool Matches(Cube cube, std::uint64_t letter) {
  return (cube.pos & ~letter) == 0 && (cube.neg & letter) == 0;
}

// An explicit automaton as a graph for internal::FindLasso, alone or in
// product with the word letters[0..loop) · letters[loop..]^ω (state
// q * n + i: automaton state q reading position i).
class ExplicitGraph {
 public:
  ExplicitGraph(const BuchiAutomaton& automaton,
                std::vector<std::uint64_t> letters, std::size_t loop,
                const Budget& budget)
      : automaton_(automaton),
        letters_(std::move(letters)),
        loop_(loop),
        width_(std::max<std::size_t>(1, letters_.size())),
        budget_(budget),
        marks_(automaton.num_marks()) {
    acc_.resize(automaton.num_states());
    for (State q = 0; q < automaton.num_states(); ++q) {
      for (const BuchiAutomaton::Edge& e : automaton.edges(q)) {
        std::vector<std::uint32_t> missing;
        for (std::uint32_t m = 0; m < automaton.num_marks(); ++m) {
          if (!std::binary_search(e.marks.begin(), e.marks.end(), m)) {
            missing.push_back(m);
          }
        }
        acc_[q].push_back(marks_.AllBut(missing));
      }
    }
  }

  bool Fits() const {
    return automaton_.num_states() <=
           std::numeric_limits<std::uint32_t>::max() / width_;
  }

  Result<std::span<const GbaEdge>> Successors(std::uint32_t s) {
    auto it = edges_.find(s);
    if (it != edges_.end()) return std::span<const GbaEdge>(it->second);
    if (edges_.size() >= budget_.max_states) {
      return internal::OverBudget(budget_.max_states);
    }
    const State q = static_cast<State>(s / width_);
    const std::size_t i = s % width_;
    const std::size_t next = i + 1 < width_ ? i + 1 : loop_;
    std::vector<GbaEdge> out;
    const auto& edges = automaton_.edges(q);
    for (std::size_t k = 0; k < edges.size(); ++k) {
      if (!letters_.empty() && !Matches(edges[k].label, letters_[i])) continue;
      const std::size_t dst =
          std::size_t{edges[k].dst} * width_ + (letters_.empty() ? 0 : next);
      out.push_back(
          {static_cast<std::uint32_t>(dst), edges[k].label, acc_[q][k]});
    }
    auto [pos, fresh] = edges_.emplace(s, std::move(out));
    return std::span<const GbaEdge>(pos->second);
  }

  std::span<const GbaEdge> Known(std::uint32_t s) const {
    auto it = edges_.find(s);
    if (it == edges_.end()) return {};
    return it->second;
  }

  const MarkSets& marks() const { return marks_; }

 private:
  const BuchiAutomaton& automaton_;
  std::vector<std::uint64_t> letters_;
  std::size_t loop_;
  std::size_t width_;
  const Budget& budget_;
  MarkSets marks_;
  std::vector<std::vector<std::uint32_t>> acc_;  // per automaton edge
  // Node-based, so the edge vectors never move.
  std::unordered_map<std::uint32_t, std::vector<GbaEdge>> edges_;
};

void AppendQuoted(std::ostringstream& out, const std::string& text) {
  out << '"';
  for (char c : text) {
    if (c == '"' || c == '\\') out << '\\';
    out << c;
  }
  out << '"';
}

std::string HoaLabel(Cube cube, std::size_t num_props) {
  if (cube.pos == 0 && cube.neg == 0) return "t";
  std::string label;
  for (std::size_t i = 0; i < num_props; ++i) {
    const bool pos = (cube.pos >> i) & 1, neg = (cube.neg >> i) & 1;
    if (!pos && !neg) continue;
    if (!label.empty()) label += '&';
    if (neg) label += '!';
    label += std::to_string(i);
  }
  return label;
}

Error WitnessMismatch(ltl::Formula a, ltl::Formula b, const Lasso& lasso) {
  return Error{ErrorCode::kInternal,
               "the distinguishing lasso " + LassoToString(lasso) +
                   " does not separate " + ltl::ToString(a) + " and " +
                   ltl::ToString(b),
               "automata.internal",
               {}};
}

}  // namespace

bool EvaluateLasso(ltl::Formula f, const Lasso& lasso) {
  return ltl::HoldsLtlOnLasso(f, lasso.prefix, lasso.cycle);
}

std::string LassoToString(const Lasso& lasso) {
  auto step = [](const std::vector<std::string>& props) {
    std::string s = "{";
    for (std::size_t i = 0; i < props.size(); ++i) {
      if (i > 0) s += ", ";
      s += props[i];
    }
    return s + "}";
  };
  std::string out;
  for (const auto& s : lasso.prefix) out += step(s) + "; ";
  out += "cycle{";
  for (std::size_t i = 0; i < lasso.cycle.size(); ++i) {
    if (i > 0) out += "; ";
    out += step(lasso.cycle[i]);
  }
  return out + "}";
}

BuchiAutomaton::BuchiAutomaton(std::vector<std::string> props,
                               std::size_t num_marks,
                               std::vector<std::vector<Edge>> edges,
                               std::vector<std::string> state_names)
    : props_(std::move(props)),
      num_marks_(num_marks),
      edges_(std::move(edges)),
      state_names_(std::move(state_names)) {
  SELP_THROW_UNLESS(props_.size() <= 64, "at most 64 propositions");
  SELP_THROW_UNLESS(!edges_.empty(), "an automaton has an initial state");
  state_names_.resize(edges_.size());
  for (const auto& out : edges_) {
    for (const Edge& e : out) {
      SELP_THROW_UNLESS(e.dst < edges_.size(), "edge to a missing state");
    }
  }
}

std::size_t BuchiAutomaton::num_edges() const {
  std::size_t n = 0;
  for (const auto& out : edges_) n += out.size();
  return n;
}

Result<BuchiAutomaton> LtlToBuchi(ltl::Formula f, const Budget& budget) {
  auto tableau = Tableau::Create({f}, budget);
  if (!tableau) return Unexpected(tableau.error());
  Tableau& t = **tableau;
  auto initial = t.Conjunction({{0, false}});
  if (!initial) return Unexpected(initial.error());
  // States are numbered in discovery order, so this visits them all
  // breadth-first, the initial one being 0.
  for (std::uint32_t s = 0; s < t.num_states(); ++s) {
    auto edges = t.Successors(s);
    if (!edges) return Unexpected(edges.error());
  }
  // Keep only the marks some transition lacks; renumber them densely.
  const MarkSets& marks = t.marks();
  std::vector<std::int64_t> renumber(marks.num_marks(), -1);
  std::size_t used = 0;
  for (std::uint32_t s = 0; s < t.num_states(); ++s) {
    for (const GbaEdge& e : t.Known(s)) {
      for (std::uint32_t m : marks.Missing(e.acc)) {
        if (renumber[m] < 0) renumber[m] = 0;
      }
    }
  }
  for (auto& r : renumber) {
    if (r == 0) r = static_cast<std::int64_t>(used++);
  }
  std::vector<std::vector<BuchiAutomaton::Edge>> edges(t.num_states());
  std::vector<std::string> names;
  for (std::uint32_t s = 0; s < t.num_states(); ++s) {
    for (const GbaEdge& e : t.Known(s)) {
      BuchiAutomaton::Edge out{e.dst, e.label, {}};
      const auto& missing = marks.Missing(e.acc);
      for (std::uint32_t m = 0; m < marks.num_marks(); ++m) {
        if (renumber[m] < 0) continue;
        if (std::binary_search(missing.begin(), missing.end(), m)) continue;
        out.marks.push_back(static_cast<std::uint32_t>(renumber[m]));
      }
      std::sort(out.marks.begin(), out.marks.end());
      edges[s].push_back(std::move(out));
    }
    names.push_back(t.StateName(s));
  }
  return BuchiAutomaton(t.props(), used, std::move(edges), std::move(names));
}

std::string BuchiToHoa(const BuchiAutomaton& automaton,
                       const std::string& name) {
  std::ostringstream out;
  out << "HOA: v1\n";
  if (!name.empty()) {
    out << "name: ";
    AppendQuoted(out, name);
    out << "\n";
  }
  out << "States: " << automaton.num_states() << "\n";
  out << "Start: " << automaton.initial() << "\n";
  out << "AP: " << automaton.props().size();
  for (const std::string& p : automaton.props()) {
    out << ' ';
    AppendQuoted(out, p);
  }
  out << "\n";
  const std::size_t m = automaton.num_marks();
  if (m == 0) {
    out << "acc-name: all\nAcceptance: 0 t\n";
  } else {
    out << (m == 1 ? std::string("acc-name: Buchi\n")
                   : "acc-name: generalized-Buchi " + std::to_string(m) + "\n");
    out << "Acceptance: " << m << ' ';
    for (std::size_t i = 0; i < m; ++i) {
      out << (i ? "&" : "") << "Inf(" << i << ")";
    }
    out << "\n";
  }
  out << "properties: trans-labels explicit-labels trans-acc\n";
  out << "--BODY--\n";
  for (State s = 0; s < automaton.num_states(); ++s) {
    out << "State: " << s << ' ';
    AppendQuoted(out, automaton.state_name(s));
    out << "\n";
    for (const BuchiAutomaton::Edge& e : automaton.edges(s)) {
      out << '[' << HoaLabel(e.label, automaton.props().size()) << "] "
          << e.dst;
      if (!e.marks.empty()) {
        out << " {";
        for (std::size_t i = 0; i < e.marks.size(); ++i) {
          out << (i ? " " : "") << e.marks[i];
        }
        out << '}';
      }
      out << "\n";
    }
  }
  out << "--END--\n";
  return out.str();
}

Result<bool> BuchiAcceptsLasso(const BuchiAutomaton& automaton,
                               const Lasso& lasso, const Budget& budget) {
  SELP_THROW_UNLESS(!lasso.cycle.empty(), "the cycle of a lasso is non-empty");
  std::vector<std::uint64_t> letters;
  for (const auto& step : lasso.prefix) {
    letters.push_back(LetterOf(automaton.props(), step));
  }
  for (const auto& step : lasso.cycle) {
    letters.push_back(LetterOf(automaton.props(), step));
  }
  ExplicitGraph graph(automaton, std::move(letters), lasso.prefix.size(),
                      budget);
  if (!graph.Fits()) return internal::OverBudget(budget.max_states);
  auto found = internal::FindLasso(graph, 0, budget);
  if (!found) return Unexpected(found.error());
  return found->has_value();
}

Result<std::optional<Lasso>> FindAcceptingLasso(const BuchiAutomaton& automaton,
                                                const Budget& budget) {
  ExplicitGraph graph(automaton, {}, 0, budget);
  auto found = internal::FindLasso(graph, automaton.initial(), budget);
  if (!found) return Unexpected(found.error());
  if (!found->has_value()) return std::optional<Lasso>{};
  return std::optional<Lasso>{ToLasso(**found, automaton.props())};
}

Result<std::optional<Lasso>> LtlSatisfiable(ltl::Formula f,
                                            const Budget& budget) {
  auto tableau = Tableau::Create({f}, budget);
  if (!tableau) return Unexpected(tableau.error());
  auto initial = (*tableau)->Conjunction({{0, false}});
  if (!initial) return Unexpected(initial.error());
  auto found = internal::FindLasso(**tableau, *initial, budget);
  if (!found) return Unexpected(found.error());
  if (!found->has_value()) return std::optional<Lasso>{};
  return std::optional<Lasso>{ToLasso(**found, (*tableau)->props())};
}

Result<LtlEquivalenceResult> CheckLtlEquivalence(ltl::Formula a, ltl::Formula b,
                                                 const Budget& budget) {
  if (a == b) return LtlEquivalenceResult{true, std::nullopt};
  auto tableau = Tableau::Create({a, b}, budget);
  if (!tableau) return Unexpected(tableau.error());
  // a & !b, then !a & b: one tableau, so expansions are shared.
  for (bool negate_a : {false, true}) {
    auto initial = (*tableau)->Conjunction({{0, negate_a}, {1, !negate_a}});
    if (!initial) return Unexpected(initial.error());
    auto found = internal::FindLasso(**tableau, *initial, budget);
    if (!found) return Unexpected(found.error());
    if (!found->has_value()) continue;
    Lasso witness = ToLasso(**found, (*tableau)->props());
    // Cheap insurance: the witness must separate the formulas.
    if (EvaluateLasso(a, witness) == EvaluateLasso(b, witness)) {
      return Unexpected(WitnessMismatch(a, b, witness));
    }
    return LtlEquivalenceResult{false, std::move(witness)};
  }
  return LtlEquivalenceResult{true, std::nullopt};
}

}  // namespace selp::automata
