#include "support/ltl_oracles.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <regex>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "selp/ltl/printer.h"

#include "support/test_data.h"

namespace selp::testing {
namespace {

using ltl::Formula;
using ltl::Op;

// ---------------------------------------------------------------------------
// Boolean gates (transition labels) as a small expression DAG.

class Gates {
 public:
  enum class Kind { kTrue, kFalse, kVar, kNot, kAnd, kOr };

  int Add(Kind kind, int var = -1, int a = -1, int b = -1) {
    nodes_.push_back({kind, var, a, b});
    return static_cast<int>(nodes_.size()) - 1;
  }

  // Brute force over the variables the gate mentions (a handful).
  bool Satisfiable(int g) const {
    std::vector<int> vars;
    Collect(g, vars);
    std::sort(vars.begin(), vars.end());
    vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
    if (vars.size() > 20) return true;  // never happens for our formulas
    for (std::uint64_t m = 0; m < (std::uint64_t{1} << vars.size()); ++m) {
      std::map<int, bool> value;
      for (std::size_t i = 0; i < vars.size(); ++i) {
        value[vars[i]] = (m >> i) & 1;
      }
      if (Eval(g, value)) return true;
    }
    return false;
  }

 private:
  struct Node {
    Kind kind;
    int var, a, b;
  };
  void Collect(int g, std::vector<int>& vars) const {
    const Node& n = nodes_[g];
    if (n.kind == Kind::kVar) vars.push_back(n.var);
    if (n.a >= 0) Collect(n.a, vars);
    if (n.b >= 0) Collect(n.b, vars);
  }
  bool Eval(int g, const std::map<int, bool>& value) const {
    const Node& n = nodes_[g];
    switch (n.kind) {
      case Kind::kTrue:
        return true;
      case Kind::kFalse:
        return false;
      case Kind::kVar:
        return value.at(n.var);
      case Kind::kNot:
        return !Eval(n.a, value);
      case Kind::kAnd:
        return Eval(n.a, value) && Eval(n.b, value);
      case Kind::kOr:
        return Eval(n.a, value) || Eval(n.b, value);
    }
    return false;
  }
  std::vector<Node> nodes_;
};

// A state-based generalised Büchi automaton: a run is accepting iff it
// visits, for every set 0..num_sets-1, a state of the set infinitely often.
struct Gba {
  std::vector<int> initial;
  std::vector<std::vector<std::pair<int, int>>> edges;  // (dst, gate)
  std::vector<std::vector<int>> sets;                   // per state
  int num_sets{0};
  Gates gates;

  int AddState() {
    edges.emplace_back();
    sets.emplace_back();
    return static_cast<int>(edges.size()) - 1;
  }
};

// Non-empty iff a reachable SCC with a cycle meets every acceptance set.
// Edges with unsatisfiable gates are dropped first. Iterative Tarjan.
bool NonEmpty(const Gba& a) {
  const int n = static_cast<int>(a.edges.size());
  std::vector<std::vector<int>> succ(n);
  for (int s = 0; s < n; ++s) {
    for (auto [d, g] : a.edges[s]) {
      if (a.gates.Satisfiable(g)) succ[s].push_back(d);
    }
  }
  std::vector<int> index(n, -1), low(n, 0);
  std::vector<bool> on_stack(n, false);
  std::vector<int> stack;
  int counter = 0;
  for (int root : a.initial) {
    if (index[root] >= 0) continue;
    std::vector<std::pair<int, std::size_t>> call{{root, 0}};
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = true;
    while (!call.empty()) {
      auto& [v, i] = call.back();
      if (i < succ[v].size()) {
        const int w = succ[v][i++];
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = true;
          call.push_back({w, 0});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const int done = v;
      call.pop_back();
      if (!call.empty()) {
        low[call.back().first] = std::min(low[call.back().first], low[done]);
      }
      if (low[done] != index[done]) continue;
      std::vector<int> scc;
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        scc.push_back(w);
      } while (w != done);
      bool cycle = scc.size() > 1 ||
                   std::count(succ[done].begin(), succ[done].end(), done) > 0;
      if (!cycle) continue;
      std::vector<bool> met(a.num_sets, false);
      for (int s : scc) {
        for (int k : a.sets[s]) met[k] = true;
      }
      if (std::all_of(met.begin(), met.end(), [](bool b) { return b; })) {
        return true;
      }
    }
  }
  return false;
}

// ---------------------------------------------------------------------------
// Formulas for the tools.

bool UsesNext(Formula f) {
  bool next = false;
  ltl::ForEachNode(f, [&](Formula g) {
    next = next || g.op() == Op::kNext || g.op() == Op::kWeakNext;
  });
  return next;
}

// Rebuilds `f` in `factory` with atoms renamed p0, p1, ... by sorted name.
Formula Renamed(ltl::FormulaFactory& factory, Formula f) {
  const std::vector<std::string> props = ltl::Propositions(f);
  std::unordered_map<const ltl::FormulaNode*, Formula> done;
  Formula result;
  ltl::ForEachNode(f, [&](Formula g) {
    Formula made;
    if (g.op() == Op::kAtom) {
      auto it = std::lower_bound(props.begin(), props.end(), g.name());
      made = factory.Atom("p" + std::to_string(it - props.begin()));
    } else {
      std::vector<Formula> kids;
      for (Formula c : g.children()) kids.push_back(done.at(c.node()));
      made = factory.Make(g.op(), std::move(kids));
    }
    done.emplace(g.node(), made);
    result = made;
  });
  return result;
}

// ---------------------------------------------------------------------------
// lbt: LBTT output ("<n> <sets>", then per state "<id> <initial> <sets> -1",
// its edges "<dst> <prefix gate>" and "-1").

class Tokens {
 public:
  explicit Tokens(const std::string& text) {
    std::istringstream in(text);
    for (std::string t; in >> t;) tokens_.push_back(t);
  }
  bool Next(std::string& t) {
    if (at_ >= tokens_.size()) return false;
    t = tokens_[at_++];
    return true;
  }

 private:
  std::vector<std::string> tokens_;
  std::size_t at_{0};
};

// Parses one prefix gate; -1 on malformed input. Gates are small, so the
// recursion is shallow.
int ParseLbtGate(Tokens& in, Gates& gates) {
  std::string t;
  if (!in.Next(t)) return -1;
  using K = Gates::Kind;
  if (t == "t") return gates.Add(K::kTrue);
  if (t == "f") return gates.Add(K::kFalse);
  if (t.size() > 1 && t[0] == 'p')
    return gates.Add(K::kVar, std::stoi(t.substr(1)));
  if (t == "!") {
    const int a = ParseLbtGate(in, gates);
    return a < 0 ? -1 : gates.Add(K::kNot, -1, a);
  }
  if (t == "&" || t == "|" || t == "i" || t == "e" || t == "^") {
    const int a = ParseLbtGate(in, gates);
    const int b = a < 0 ? -1 : ParseLbtGate(in, gates);
    if (b < 0) return -1;
    if (t == "&") return gates.Add(K::kAnd, -1, a, b);
    if (t == "|") return gates.Add(K::kOr, -1, a, b);
    if (t == "i") return gates.Add(K::kOr, -1, gates.Add(K::kNot, -1, a), b);
    const int same = gates.Add(K::kOr, -1, gates.Add(K::kAnd, -1, a, b),
                               gates.Add(K::kAnd, -1, gates.Add(K::kNot, -1, a),
                                         gates.Add(K::kNot, -1, b)));
    return t == "e" ? same : gates.Add(K::kNot, -1, same);
  }
  return -1;
}

std::optional<Gba> ParseLbtt(const std::string& text) {
  Tokens in(text);
  std::string t;
  Gba a;
  int n = 0;
  try {
    if (!in.Next(t)) return std::nullopt;
    n = std::stoi(t);
    if (!in.Next(t)) return std::nullopt;
    a.num_sets = std::stoi(t);
    std::map<int, int> state_of;
    auto state = [&](int id) {
      auto it = state_of.find(id);
      if (it != state_of.end()) return it->second;
      const int s = a.AddState();
      state_of.emplace(id, s);
      return s;
    };
    for (int k = 0; k < n; ++k) {
      if (!in.Next(t)) return std::nullopt;
      const int s = state(std::stoi(t));
      if (!in.Next(t)) return std::nullopt;
      if (t == "1") a.initial.push_back(s);
      while (in.Next(t) && t != "-1") a.sets[s].push_back(std::stoi(t));
      if (t != "-1") return std::nullopt;
      while (in.Next(t) && t != "-1") {
        const int dst = state(std::stoi(t));
        const int gate = ParseLbtGate(in, a.gates);
        if (gate < 0) return std::nullopt;
        a.edges[s].push_back({dst, gate});
      }
      if (t != "-1") return std::nullopt;
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return a;
}

// ---------------------------------------------------------------------------
// spin: never claims. States are labels (`accept*` ones accepting);
// `:: guard -> goto L` is an edge; `:: atomic { (guard) -> assert(...) }`
// accepts every continuation (an edge to a universal accepting state);
// `skip` is a true self-loop.

class GuardParser {
 public:
  GuardParser(const std::string& text, Gates& gates) : gates_(gates) {
    static const std::regex token(
        R"(\s*(\|\||&&|!|\(|\)|true|false|[01]|p\d+))");
    auto begin = std::sregex_iterator(text.begin(), text.end(), token);
    std::size_t covered = 0;
    for (auto it = begin; it != std::sregex_iterator(); ++it) {
      if (static_cast<std::size_t>(it->position()) != covered) {
        ok_ = false;
        return;
      }
      covered += it->length();
      tokens_.push_back((*it)[1]);
    }
    ok_ = text.find_first_not_of(" \t", covered) == std::string::npos;
  }

  int Parse() {
    if (!ok_) return -1;
    const int g = Or();
    return at_ == tokens_.size() ? g : -1;
  }

 private:
  using K = Gates::Kind;
  bool Peek(const char* t) const {
    return at_ < tokens_.size() && tokens_[at_] == t;
  }
  int Or() {
    int a = And();
    while (a >= 0 && Peek("||")) {
      ++at_;
      const int b = And();
      a = b < 0 ? -1 : gates_.Add(K::kOr, -1, a, b);
    }
    return a;
  }
  int And() {
    int a = Unary();
    while (a >= 0 && Peek("&&")) {
      ++at_;
      const int b = Unary();
      a = b < 0 ? -1 : gates_.Add(K::kAnd, -1, a, b);
    }
    return a;
  }
  int Unary() {
    if (at_ >= tokens_.size()) return -1;
    const std::string t = tokens_[at_++];
    if (t == "!") {
      const int a = Unary();
      return a < 0 ? -1 : gates_.Add(K::kNot, -1, a);
    }
    if (t == "(") {
      const int a = Or();
      if (a < 0 || !Peek(")")) return -1;
      ++at_;
      return a;
    }
    if (t == "1" || t == "true") return gates_.Add(K::kTrue);
    if (t == "0" || t == "false") return gates_.Add(K::kFalse);
    if (t[0] == 'p') return gates_.Add(K::kVar, std::stoi(t.substr(1)));
    return -1;
  }

  Gates& gates_;
  std::vector<std::string> tokens_;
  std::size_t at_{0};
  bool ok_{true};
};

std::optional<Gba> ParseNeverClaim(const std::string& text) {
  if (text.find("never") == std::string::npos) return std::nullopt;
  static const std::regex label(R"(^(\w+):$)");
  static const std::regex go(R"(^::\s*(.*\S)\s*->\s*goto\s+(\w+)$)");
  static const std::regex atomic(
      R"(^::\s*atomic\s*\{\s*(.*\S)\s*->\s*assert\(.*\)\s*\}$)");
  Gba a;
  a.num_sets = 1;
  std::map<std::string, int> state_of;
  std::vector<std::pair<int, std::pair<int, std::string>>> gotos;
  int current = -1;
  bool after_label = false;
  int universal = -1;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    line = line.substr(b, line.find_last_not_of(" \t") - b + 1);
    std::smatch m;
    if (std::regex_match(line, m, label)) {
      if (!after_label) current = a.AddState();
      if (a.initial.empty()) a.initial.push_back(current);
      state_of[m[1]] = current;
      if (m[1].str().rfind("accept", 0) == 0 && a.sets[current].empty()) {
        a.sets[current].push_back(0);
      }
      after_label = true;
      continue;
    }
    after_label = false;
    if (line.rfind("never", 0) == 0 || line == "}" || line == "do" ||
        line == "od;" || line == "if" || line == "fi;" || line == "false;" ||
        line.rfind("/*", 0) == 0) {
      continue;
    }
    if (current < 0) return std::nullopt;
    if (line == "skip") {
      a.edges[current].push_back({current, a.gates.Add(Gates::Kind::kTrue)});
      continue;
    }
    if (std::regex_match(line, m, atomic)) {
      const int g = GuardParser(m[1], a.gates).Parse();
      if (g < 0) return std::nullopt;
      if (universal < 0) {
        universal = a.AddState();
        a.sets[universal].push_back(0);
        a.edges[universal].push_back(
            {universal, a.gates.Add(Gates::Kind::kTrue)});
      }
      a.edges[current].push_back({universal, g});
      continue;
    }
    if (std::regex_match(line, m, go)) {
      const int g = GuardParser(m[1], a.gates).Parse();
      if (g < 0) return std::nullopt;
      gotos.push_back({current, {g, m[2]}});
      continue;
    }
    return std::nullopt;  // something this reader does not know
  }
  for (const auto& [from, edge] : gotos) {
    auto it = state_of.find(edge.second);
    if (it == state_of.end()) return std::nullopt;
    a.edges[from].push_back({it->second, edge.first});
  }
  if (a.initial.empty()) return std::nullopt;
  return a;
}

std::optional<bool> Satisfiable(Formula f, bool spin) {
  if (spin ? !HaveSpin() : !HaveLbt()) return std::nullopt;
  if (spin && UsesNext(f)) return std::nullopt;
  if (f.op() == Op::kFalse) return false;
  if (f.op() == Op::kTrue) return true;
  std::optional<Gba> a;
  if (spin) {
    CommandResult r =
        RunCommand({"spin", "-f", ForSpin(f)}, "", kSpinTimeoutSeconds);
    if (r.exit_code != 0) return std::nullopt;
    a = ParseNeverClaim(r.output);
  } else {
    CommandResult r = RunCommand({"lbt"}, ForLbt(f) + "\n", kLbtTimeoutSeconds);
    if (r.exit_code != 0) return std::nullopt;
    a = ParseLbtt(r.output);
  }
  if (!a) return std::nullopt;
  return NonEmpty(*a);
}

std::optional<bool> Equivalent(Formula a, Formula b, bool spin) {
  ltl::FormulaFactory factory;
  const Formula x = factory.Import(a), y = factory.Import(b);
  auto one = Satisfiable(factory.And(x, factory.Not(y)), spin);
  if (!one) return std::nullopt;
  if (*one) return false;
  auto other = Satisfiable(factory.And(factory.Not(x), y), spin);
  if (!other) return std::nullopt;
  return !*other;
}

}  // namespace

bool HaveLbt() {
  static const bool have = HaveProgram("lbt");
  return have;
}

bool HaveSpin() {
  static const bool have = HaveProgram("spin");
  return have;
}

std::string ForLbt(Formula f) {
  ltl::FormulaFactory factory;
  return ltl::ToString(Renamed(factory, f), ltl::PrintStyle::kLbt);
}

std::string ForSpin(Formula f) {
  ltl::FormulaFactory factory;
  return ltl::ToString(Renamed(factory, f), ltl::PrintStyle::kSpin);
}

std::optional<bool> LbtSatisfiable(Formula f) { return Satisfiable(f, false); }
std::optional<bool> SpinSatisfiable(Formula f) { return Satisfiable(f, true); }

std::optional<bool> LbtEquivalent(Formula a, Formula b) {
  return Equivalent(a, b, false);
}
std::optional<bool> SpinEquivalent(Formula a, Formula b) {
  return Equivalent(a, b, true);
}

}  // namespace selp::testing
