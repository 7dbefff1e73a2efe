#include "support/mona_oracle.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "support/test_data.h"

namespace selp::testing {
namespace {

using ltl::Formula;
using ltl::Op;

constexpr double kMonaTimeoutSeconds = 20.0;
// Full alphabets beyond this many propositions are not enumerated.
constexpr std::size_t kMaxFullAlphabetProps = 16;

// ---------------------------------------------------------------------------
// Encoding: one MONA predicate `S<k>(var1 x)` per distinct subformula node,
// meaning "the subformula holds at position x" (docs/ltl.md §6). Sharing
// predicates keeps the program linear in the DAG size and avoids recursion.

class Encoder {
 public:
  explicit Encoder(std::vector<std::string> props) : props_(std::move(props)) {
    for (std::size_t i = 0; i < props_.size(); ++i) var_of_[props_[i]] = i;
  }

  // Defines predicates for every node of `f` (once) and returns the call
  // "S<k>(0)" for its root.
  std::string Root(Formula f) {
    ltl::ForEachNode(f, [&](Formula g) { Define(g); });
    return Pred(f) + "(0)";
  }

  std::string Program(const std::string& main) const {
    std::ostringstream out;
    out << "m2l-str;\n";
    if (!props_.empty()) {
      out << "var2 ";
      for (std::size_t i = 0; i < props_.size(); ++i) {
        out << (i ? ", " : "") << "P" << i;
      }
      out << ";\n";
    }
    for (const std::string& line : preds_) out << line << "\n";
    out << main << ";\n";
    return out.str();
  }

 private:
  std::string Pred(Formula f) const {
    return "S" + std::to_string(name_of_.at(f.node()));
  }
  std::string Call(Formula f, const char* var) const {
    return Pred(f) + "(" + var + ")";
  }
  // "ex1 y: x <= y & <now(y)> & all1 z: x <= z < y => <keep(z)>".
  static std::string UntilShape(const std::string& now_y,
                                const std::string& keep_z) {
    return "(ex1 y: x <= y & " + now_y + " & (all1 z: (x <= z & z < y) => " +
           keep_z + "))";
  }

  void Define(Formula f) {
    if (name_of_.count(f.node())) return;
    std::string body;
    auto kid = [&](std::size_t i, const char* var) {
      return Call(f.child(i), var);
    };
    auto nary = [&](const char* sep) {
      std::string s = "(";
      for (std::size_t i = 0; i < f.num_children(); ++i) {
        if (i) s += sep;
        s += kid(i, "x");
      }
      return s + ")";
    };
    switch (f.op()) {
      case Op::kTrue:
        body = "true";
        break;
      case Op::kFalse:
        body = "false";
        break;
      case Op::kAtom:
        body = "(x in P" + std::to_string(var_of_.at(f.name())) + ")";
        break;
      case Op::kNot:
        body = "~" + kid(0, "x");
        break;
      case Op::kAnd:
        body = nary(" & ");
        break;
      case Op::kOr:
        body = nary(" | ");
        break;
      case Op::kXor:
        body = "~(" + kid(0, "x") + " <=> " + kid(1, "x") + ")";
        break;
      case Op::kImplies:
        body = "(" + kid(0, "x") + " => " + kid(1, "x") + ")";
        break;
      case Op::kEquiv:
        body = "(" + kid(0, "x") + " <=> " + kid(1, "x") + ")";
        break;
      case Op::kNext:  // strong
        body = "(ex1 y: y = x + 1 & " + kid(0, "y") + ")";
        break;
      case Op::kWeakNext:
        body = "(x = max($) | (ex1 y: y = x + 1 & " + kid(0, "y") + "))";
        break;
      case Op::kFinally:
        body = "(ex1 y: x <= y & " + kid(0, "y") + ")";
        break;
      case Op::kGlobally:
        body = "(all1 y: x <= y => " + kid(0, "y") + ")";
        break;
      case Op::kUntil:  // f U g
        body = UntilShape(kid(1, "y"), kid(0, "z"));
        break;
      case Op::kRelease:  // f R g = !(!f U !g)
        body = "~" + UntilShape("~" + kid(1, "y"), "~" + kid(0, "z"));
        break;
      case Op::kWeakUntil:  // f W g = (f U g) | G f
        body = "(" + UntilShape(kid(1, "y"), kid(0, "z")) +
               " | (all1 y: x <= y => " + kid(0, "y") + "))";
        break;
      case Op::kStrongRelease:  // f M g = g U (f & g)
        body = UntilShape("(" + kid(0, "y") + " & " + kid(1, "y") + ")",
                          kid(1, "z"));
        break;
    }
    const std::size_t k = name_of_.size();
    name_of_.emplace(f.node(), k);
    preds_.push_back("pred S" + std::to_string(k) + "(var1 x) = " + body + ";");
  }

  std::vector<std::string> props_;
  std::map<std::string, std::size_t> var_of_;
  std::unordered_map<const ltl::FormulaNode*, std::size_t> name_of_;
  std::vector<std::string> preds_;
};

std::vector<std::string> UnionProps(Formula a, Formula b) {
  std::vector<std::string> props = ltl::Propositions(a);
  for (std::string& p : ltl::Propositions(b)) props.push_back(std::move(p));
  std::sort(props.begin(), props.end());
  props.erase(std::unique(props.begin(), props.end()), props.end());
  return props;
}

// ---------------------------------------------------------------------------
// Running MONA and reading its DFA.

struct MonaLine {
  std::string bits;  // one of 0/1/X per free variable
  std::size_t target{0};
};

struct RawDfa {
  std::vector<std::string> free_vars;
  std::size_t initial{0};
  std::size_t num_states{0};
  std::vector<int> status;  // +1 accepting, -1 rejecting, 0 don't care
  std::vector<std::vector<MonaLine>> lines;
};

std::optional<std::string> RunMona(const std::string& program) {
  if (!HaveMona()) return std::nullopt;
  std::string path =
      (std::filesystem::temp_directory_path() / "selp_mona_XXXXXX.mona")
          .string();
  const int fd = ::mkstemps(path.data(), 5);
  if (fd < 0) return std::nullopt;
  ::close(fd);
  {
    std::ofstream out(path);
    out << program;
    if (!out) {
      std::filesystem::remove(path);
      return std::nullopt;
    }
  }
  CommandResult result =
      RunCommand({"mona", "-q", "-w", path}, "", kMonaTimeoutSeconds);
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  if (result.exit_code != 0) return std::nullopt;
  return result.output;
}

std::vector<std::string> Words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> words;
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

bool ParseIndex(const std::string& s, std::size_t& out) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  out = std::stoul(s);
  return true;
}

std::optional<RawDfa> ParseMona(const std::string& output) {
  RawDfa dfa;
  bool have_vars = false, have_initial = false, have_count = false;
  std::vector<std::pair<std::vector<std::size_t>, int>> status_lists;
  std::istringstream in(output);
  std::string line;
  auto after = [&](const std::string& prefix, std::string& rest) {
    if (line.rfind(prefix, 0) != 0) return false;
    rest = line.substr(prefix.size());
    return true;
  };
  std::vector<std::pair<std::size_t, MonaLine>> transitions;
  std::string rest;
  while (std::getline(in, line)) {
    if (after("DFA for formula with free variables:", rest)) {
      dfa.free_vars = Words(rest);
      have_vars = true;
    } else if (after("Initial state:", rest)) {
      auto w = Words(rest);
      if (w.size() != 1 || !ParseIndex(w[0], dfa.initial)) return std::nullopt;
      have_initial = true;
    } else if (after("Accepting states:", rest) ||
               after("Rejecting states:", rest) ||
               after("Don't-care states:", rest)) {
      const int st = line[0] == 'A' ? 1 : line[0] == 'R' ? -1 : 0;
      std::vector<std::size_t> ids;
      for (const std::string& w : Words(rest)) {
        std::size_t id = 0;
        if (!ParseIndex(w, id)) return std::nullopt;
        ids.push_back(id);
      }
      status_lists.emplace_back(std::move(ids), st);
    } else if (after("Automaton has ", rest)) {
      auto w = Words(rest);
      if (w.empty() || !ParseIndex(w[0], dfa.num_states)) return std::nullopt;
      have_count = true;
    } else if (after("State ", rest)) {
      // "State i: <bits> -> state j" (bits empty without free variables).
      const std::size_t colon = rest.find(':');
      const std::size_t arrow = rest.find("-> state ");
      if (colon == std::string::npos || arrow == std::string::npos ||
          arrow < colon) {
        return std::nullopt;
      }
      std::size_t from = 0;
      MonaLine t;
      auto bits = Words(rest.substr(colon + 1, arrow - colon - 1));
      if (bits.size() > 1) return std::nullopt;
      t.bits = bits.empty() ? "" : bits[0];
      auto target = Words(rest.substr(arrow + 9));
      if (!ParseIndex(rest.substr(0, colon), from) || target.size() != 1 ||
          !ParseIndex(target[0], t.target)) {
        return std::nullopt;
      }
      transitions.emplace_back(from, std::move(t));
    }
  }
  if (!have_vars || !have_initial || !have_count || dfa.num_states == 0) {
    return std::nullopt;
  }
  dfa.status.assign(dfa.num_states, 0);
  for (const auto& [ids, st] : status_lists) {
    for (std::size_t id : ids) {
      if (id >= dfa.num_states) return std::nullopt;
      dfa.status[id] = st;
    }
  }
  dfa.lines.resize(dfa.num_states);
  for (auto& [from, t] : transitions) {
    if (from >= dfa.num_states || t.target >= dfa.num_states ||
        t.bits.size() != dfa.free_vars.size()) {
      return std::nullopt;
    }
    dfa.lines[from].push_back(std::move(t));
  }
  if (dfa.initial >= dfa.num_states) return std::nullopt;
  return dfa;
}

// ---------------------------------------------------------------------------
// Normalisation.

struct Table {
  std::size_t initial{0};
  std::vector<bool> accepting;
  std::vector<std::size_t> delta;  // states x letters
};

// Moore minimisation (all states assumed reachable), then breadth-first
// renumbering from the initial state.
Table Minimize(const Table& t, std::size_t num_letters) {
  const std::size_t n = t.accepting.size();
  std::vector<std::size_t> cls(n);
  for (std::size_t s = 0; s < n; ++s) cls[s] = t.accepting[s] ? 1 : 0;
  std::size_t num_classes = 0;
  while (true) {
    std::map<std::vector<std::size_t>, std::size_t> ids;
    std::vector<std::size_t> next(n);
    for (std::size_t s = 0; s < n; ++s) {
      std::vector<std::size_t> sig{cls[s]};
      for (std::size_t l = 0; l < num_letters; ++l) {
        sig.push_back(cls[t.delta[s * num_letters + l]]);
      }
      next[s] = ids.emplace(std::move(sig), ids.size()).first->second;
    }
    cls = std::move(next);
    if (ids.size() == num_classes) break;
    num_classes = ids.size();
  }
  // Breadth-first numbering of the classes.
  std::vector<std::size_t> rep(num_classes, n);
  for (std::size_t s = 0; s < n; ++s) {
    if (rep[cls[s]] == n) rep[cls[s]] = s;
  }
  std::vector<std::size_t> order(num_classes, num_classes);
  std::deque<std::size_t> queue{cls[t.initial]};
  std::size_t count = 0;
  order[cls[t.initial]] = count++;
  Table out;
  std::vector<std::size_t> visit;
  while (!queue.empty()) {
    const std::size_t c = queue.front();
    queue.pop_front();
    visit.push_back(c);
    for (std::size_t l = 0; l < num_letters; ++l) {
      const std::size_t d = cls[t.delta[rep[c] * num_letters + l]];
      if (order[d] == num_classes) {
        order[d] = count++;
        queue.push_back(d);
      }
    }
  }
  out.initial = 0;
  out.accepting.assign(count, false);
  out.delta.assign(count * num_letters, 0);
  for (std::size_t c : visit) {
    out.accepting[order[c]] = t.accepting[rep[c]];
    for (std::size_t l = 0; l < num_letters; ++l) {
      out.delta[order[c] * num_letters + l] =
          order[cls[t.delta[rep[c] * num_letters + l]]];
    }
  }
  return out;
}

// Reads MONA's DFA over `letters` (masks over `props`), normalised.
std::optional<MonaDfa> Normalize(const RawDfa& raw,
                                 const std::vector<std::string>& props,
                                 std::vector<std::uint64_t> letters) {
  // Column c of a transition line is the free variable free_vars[c] =
  // "P<k>", i.e. props[k]; MONA may leave out variables it dropped.
  std::vector<int> column_prop(raw.free_vars.size(), -1);
  for (std::size_t c = 0; c < raw.free_vars.size(); ++c) {
    const std::string& v = raw.free_vars[c];
    std::size_t k = 0;
    if (v.size() < 2 || v[0] != 'P' || !ParseIndex(v.substr(1), k) ||
        k >= props.size()) {
      return std::nullopt;
    }
    column_prop[c] = static_cast<int>(k);
  }
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  auto successor = [&](std::size_t s, std::uint64_t mask) {
    for (const MonaLine& line : raw.lines[s]) {
      bool match = true;
      for (std::size_t c = 0; c < line.bits.size() && match; ++c) {
        const char b = line.bits[c];
        if (b == 'X') continue;
        const bool value = (mask >> column_prop[c]) & 1;
        match = (b == '1') == value;
      }
      if (match) return line.target;
    }
    return kNone;
  };
  // MONA's state `initial` is a pre-initial state left on a dummy letter;
  // its successor is the state of the empty string.
  const auto& pre = raw.lines[raw.initial];
  if (pre.empty()) return std::nullopt;
  const std::size_t empty_state = pre.front().target;
  for (const MonaLine& line : pre) {
    if (line.target != empty_state) return std::nullopt;
  }

  // Explore from a fresh initial state (rejecting: traces are non-empty)
  // with the empty-string state's transitions. Ids: 0 = fresh initial,
  // 1 = sink (added if some letter has no transition), then MONA states.
  const std::size_t k = letters.size();
  std::vector<std::size_t> id_of(raw.num_states, kNone);
  std::vector<std::size_t> mona_of;  // new id -> MONA state (kNone: special)
  Table table;
  auto add = [&](std::size_t mona_state, bool accepting) {
    mona_of.push_back(mona_state);
    table.accepting.push_back(accepting);
    table.delta.resize(table.delta.size() + k, kNone);
    return mona_of.size() - 1;
  };
  add(kNone, false);  // 0: fresh initial
  add(kNone, false);  // 1: sink
  for (std::size_t l = 0; l < k; ++l) table.delta[1 * k + l] = 1;
  std::deque<std::size_t> queue{0};
  while (!queue.empty()) {
    const std::size_t s = queue.front();
    queue.pop_front();
    const std::size_t from = s == 0 ? empty_state : mona_of[s];
    for (std::size_t l = 0; l < k; ++l) {
      const std::size_t m = successor(from, letters[l]);
      std::size_t d = 1;
      if (m != kNone) {
        if (id_of[m] == kNone) {
          // Reached after at least one letter: the status must be known.
          if (raw.status[m] == 0) return std::nullopt;
          id_of[m] = add(m, raw.status[m] > 0);
          queue.push_back(id_of[m]);
        }
        d = id_of[m];
      }
      table.delta[s * k + l] = d;
    }
  }
  // The sink may be unreachable; drop it by minimising the reachable part
  // only: remap through a reachability pass.
  std::vector<bool> reach(table.accepting.size(), false);
  std::deque<std::size_t> q2{0};
  reach[0] = true;
  while (!q2.empty()) {
    const std::size_t s = q2.front();
    q2.pop_front();
    for (std::size_t l = 0; l < k; ++l) {
      const std::size_t d = table.delta[s * k + l];
      if (!reach[d]) {
        reach[d] = true;
        q2.push_back(d);
      }
    }
  }
  Table compact;
  std::vector<std::size_t> remap(table.accepting.size(), kNone);
  for (std::size_t s = 0; s < table.accepting.size(); ++s) {
    if (reach[s]) {
      remap[s] = compact.accepting.size();
      compact.accepting.push_back(table.accepting[s]);
    }
  }
  compact.delta.resize(compact.accepting.size() * k);
  for (std::size_t s = 0; s < table.accepting.size(); ++s) {
    if (!reach[s]) continue;
    for (std::size_t l = 0; l < k; ++l) {
      compact.delta[remap[s] * k + l] = remap[table.delta[s * k + l]];
    }
  }
  compact.initial = remap[0];
  Table minimal = Minimize(compact, k);

  MonaDfa dfa;
  dfa.states = minimal.accepting.size();
  dfa.props = props;
  dfa.letters = std::move(letters);
  dfa.initial = minimal.initial;
  dfa.accepting = std::move(minimal.accepting);
  dfa.delta = std::move(minimal.delta);
  dfa.mona_states = raw.num_states;
  return dfa;
}

std::optional<MonaDfa> Solve(const std::string& program,
                             const std::vector<std::string>& props,
                             std::vector<std::uint64_t> letters) {
  std::optional<std::string> output = RunMona(program);
  if (!output) return std::nullopt;
  std::optional<RawDfa> raw = ParseMona(*output);
  if (!raw) return std::nullopt;
  return Normalize(*raw, props, std::move(letters));
}

std::optional<std::vector<std::uint64_t>> FullLetters(std::size_t num_props) {
  if (num_props > kMaxFullAlphabetProps) return std::nullopt;
  std::vector<std::uint64_t> letters(std::size_t{1} << num_props);
  for (std::size_t l = 0; l < letters.size(); ++l) letters[l] = l;
  return letters;
}

}  // namespace

bool MonaDfa::Accepts(const ltl::NamedTrace& trace) const {
  if (trace.empty()) return false;
  std::size_t s = initial;
  for (const auto& step : trace) {
    std::uint64_t mask = 0;
    for (const std::string& name : step) {
      auto it = std::find(props.begin(), props.end(), name);
      if (it != props.end()) mask |= std::uint64_t{1} << (it - props.begin());
    }
    auto l = std::find(letters.begin(), letters.end(), mask);
    if (l == letters.end()) return false;
    s = Step(s, static_cast<std::size_t>(l - letters.begin()));
  }
  return accepting[s];
}

std::optional<std::size_t> MonaDfa::ShortestAcceptedLength() const {
  std::vector<std::size_t> dist(states, static_cast<std::size_t>(-1));
  std::deque<std::size_t> queue{initial};
  dist[initial] = 0;
  while (!queue.empty()) {
    const std::size_t s = queue.front();
    queue.pop_front();
    if (accepting[s] && dist[s] > 0) return dist[s];
    for (std::size_t l = 0; l < letters.size(); ++l) {
      const std::size_t d = Step(s, l);
      if (dist[d] == static_cast<std::size_t>(-1)) {
        dist[d] = dist[s] + 1;
        queue.push_back(d);
      }
    }
  }
  return std::nullopt;
}

bool HaveMona() { return HaveProgram("mona"); }

std::string MonaProgram(ltl::Formula f) {
  Encoder encoder(ltl::Propositions(f));
  const std::string root = encoder.Root(f);
  return encoder.Program(root);
}

std::optional<MonaDfa> MonaLtlfDfa(ltl::Formula f) {
  std::vector<std::string> props = ltl::Propositions(f);
  auto letters = FullLetters(props.size());
  if (!letters) return std::nullopt;
  return Solve(MonaProgram(f), props, std::move(*letters));
}

std::optional<MonaDfa> MonaLtlfDfaOneHot(
    ltl::Formula f, const std::vector<std::string>& props) {
  std::vector<std::string> formula_props = ltl::Propositions(f);
  if (formula_props.size() > 64 || props.empty()) return std::nullopt;
  std::vector<std::uint64_t> letters;
  for (const std::string& p : props) {
    auto it = std::find(formula_props.begin(), formula_props.end(), p);
    letters.push_back(it == formula_props.end()
                          ? 0
                          : std::uint64_t{1} << (it - formula_props.begin()));
  }
  return Solve(MonaProgram(f), formula_props, std::move(letters));
}

std::optional<bool> MonaEquivalent(ltl::Formula a, ltl::Formula b) {
  std::vector<std::string> props = UnionProps(a, b);
  auto letters = FullLetters(props.size());
  if (!letters) return std::nullopt;
  Encoder encoder(props);
  const std::string ra = encoder.Root(a);
  const std::string rb = encoder.Root(b);
  // Non-empty traces only: the empty string is a don't-care for MONA.
  auto dfa =
      Solve(encoder.Program("(ex1 p: p = 0) & ~(" + ra + " <=> " + rb + ")"),
            props, std::move(*letters));
  if (!dfa) return std::nullopt;
  return !dfa->ShortestAcceptedLength().has_value();
}

std::optional<bool> MonaSatisfiable(ltl::Formula f) {
  std::vector<std::string> props = ltl::Propositions(f);
  auto letters = FullLetters(props.size());
  if (!letters) return std::nullopt;
  Encoder encoder(props);
  const std::string root = encoder.Root(f);
  auto dfa = Solve(encoder.Program("(ex1 p: p = 0) & " + root), props,
                   std::move(*letters));
  if (!dfa) return std::nullopt;
  return dfa->ShortestAcceptedLength().has_value();
}

}  // namespace selp::testing
