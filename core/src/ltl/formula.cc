#include "selp/ltl/formula.h"

#include <algorithm>
#include <unordered_map>
#include <utility>

#include "selp/common/check.h"

namespace selp::ltl {
namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

std::uint64_t Mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64-style finaliser over the running value.
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  return h;
}

std::uint64_t HashNode(Op op, std::string_view name,
                       const std::vector<Formula>& children) {
  std::uint64_t h = kFnvOffset;
  for (unsigned char c : name) h = (h ^ c) * kFnvPrime;
  h = Mix(h, static_cast<std::uint64_t>(op) + 1);
  for (Formula c : children) h = Mix(h, c.hash());
  return h;
}

bool IsTemporal(Op op) {
  switch (op) {
    case Op::kNext:
    case Op::kWeakNext:
    case Op::kFinally:
    case Op::kGlobally:
    case Op::kUntil:
    case Op::kRelease:
    case Op::kWeakUntil:
    case Op::kStrongRelease:
      return true;
    default:
      return false;
  }
}

bool IsLiteral(Formula f) {
  return f.op() == Op::kAtom || f.is_constant() ||
         (f.op() == Op::kNot && f.child(0).op() == Op::kAtom);
}

int SortClass(Formula f) {
  if (IsLiteral(f)) return 0;
  return f.is_boolean() ? 1 : 2;
}

}  // namespace

std::string_view OpName(Op op) {
  switch (op) {
    case Op::kFalse:
      return "false";
    case Op::kTrue:
      return "true";
    case Op::kAtom:
      return "atomic proposition";
    case Op::kNot:
      return "not";
    case Op::kAnd:
      return "and";
    case Op::kOr:
      return "or";
    case Op::kXor:
      return "xor";
    case Op::kImplies:
      return "implies";
    case Op::kEquiv:
      return "equivalent";
    case Op::kNext:
      return "next";
    case Op::kWeakNext:
      return "weak next";
    case Op::kFinally:
      return "finally";
    case Op::kGlobally:
      return "globally";
    case Op::kUntil:
      return "until";
    case Op::kRelease:
      return "release";
    case Op::kWeakUntil:
      return "weak until";
    case Op::kStrongRelease:
      return "strong release";
  }
  return "?";
}

int CompareFormulas(Formula a, Formula b) {
  if (a == b) return 0;
  const int ca = SortClass(a), cb = SortClass(b);
  if (ca != cb) return ca < cb ? -1 : 1;
  if (ca == 0) {
    // Literals: by proposition name, the positive one first.
    Formula aa = a.op() == Op::kNot ? a.child(0) : a;
    Formula bb = b.op() == Op::kNot ? b.child(0) : b;
    if (aa.op() != bb.op()) return aa.op() < bb.op() ? -1 : 1;
    if (int c = aa.name().compare(bb.name()); c != 0) return c < 0 ? -1 : 1;
    return a.op() == Op::kNot ? 1 : -1;
  }
  if (a.op() != b.op()) return a.op() < b.op() ? -1 : 1;
  const auto ka = a.children(), kb = b.children();
  const std::size_t n = std::min(ka.size(), kb.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (int c = CompareFormulas(ka[i], kb[i]); c != 0) return c;
  }
  if (ka.size() != kb.size()) return ka.size() < kb.size() ? -1 : 1;
  SELP_DEMAND(false);  // structurally equal nodes are interned once
  return 0;
}

bool FormulaFactory::NodeEq::operator()(const FormulaNode* a,
                                        const FormulaNode* b) const {
  return a->op == b->op && a->name == b->name && a->children == b->children;
}

FormulaFactory::FormulaFactory() = default;
FormulaFactory::~FormulaFactory() = default;

std::size_t FormulaFactory::num_nodes() const {
  std::lock_guard lock(mutex_);
  return nodes_.size();
}

Formula FormulaFactory::Intern(Op op, std::string name,
                               std::vector<Formula> children) {
  auto node = std::make_unique<FormulaNode>();
  node->op = op;
  node->hash = HashNode(op, name, children);
  node->name = std::move(name);
  std::uint32_t height = 0;
  bool boolean = !IsTemporal(op);
  for (Formula c : children) {
    height = std::max(height, c.height());
    boolean = boolean && c.is_boolean();
  }
  node->height = height + 1;
  node->boolean = boolean;
  node->children = std::move(children);

  std::lock_guard lock(mutex_);
  if (auto it = table_.find(node.get()); it != table_.end()) {
    return Formula(*it);
  }
  node->id = static_cast<std::uint32_t>(nodes_.size());
  const FormulaNode* raw = node.get();
  nodes_.push_back(std::move(node));
  table_.insert(raw);
  return Formula(raw);
}

Formula FormulaFactory::True() { return Intern(Op::kTrue, "", {}); }
Formula FormulaFactory::False() { return Intern(Op::kFalse, "", {}); }

Formula FormulaFactory::Atom(std::string_view name) {
  SELP_THROW_UNLESS(!name.empty());
  return Intern(Op::kAtom, std::string(name), {});
}

Formula FormulaFactory::Not(Formula f) {
  switch (f.op()) {
    case Op::kNot:
      return f.child(0);
    case Op::kTrue:
      return False();
    case Op::kFalse:
      return True();
    default:
      return Intern(Op::kNot, "", {f});
  }
}

Formula FormulaFactory::Next(Formula f) {
  // Strong next: X 0 = 0. (X 1 is "a next step exists", not 1.)
  if (f.op() == Op::kFalse) return f;
  return Intern(Op::kNext, "", {f});
}

Formula FormulaFactory::WeakNext(Formula f) {
  // Weak next: N 1 = 1. (N 0 is "this is the last step".)
  if (f.op() == Op::kTrue) return f;
  return Intern(Op::kWeakNext, "", {f});
}

Formula FormulaFactory::Finally(Formula f) {
  if (f.is_constant() || f.op() == Op::kFinally) return f;
  return Intern(Op::kFinally, "", {f});
}

Formula FormulaFactory::Globally(Formula f) {
  if (f.is_constant() || f.op() == Op::kGlobally) return f;
  return Intern(Op::kGlobally, "", {f});
}

Formula FormulaFactory::MakeNary(Op op, std::vector<Formula> operands) {
  const Op absorbing = op == Op::kAnd ? Op::kFalse : Op::kTrue;
  const Op neutral = op == Op::kAnd ? Op::kTrue : Op::kFalse;
  std::vector<Formula> flat;
  flat.reserve(operands.size());
  for (Formula f : operands) {
    SELP_THROW_UNLESS(f, "null operand");
    if (f.op() == absorbing) return f;
    if (f.op() == neutral) continue;
    if (f.op() == op) {
      flat.insert(flat.end(), f.children().begin(), f.children().end());
    } else {
      flat.push_back(f);
    }
  }
  std::sort(flat.begin(), flat.end(),
            [](Formula a, Formula b) { return CompareFormulas(a, b) < 0; });
  flat.erase(std::unique(flat.begin(), flat.end()), flat.end());
  if (flat.empty()) return Intern(neutral, "", {});
  if (flat.size() == 1) return flat.front();
  return Intern(op, "", std::move(flat));
}

Formula FormulaFactory::And(std::vector<Formula> operands) {
  return MakeNary(Op::kAnd, std::move(operands));
}

Formula FormulaFactory::Or(std::vector<Formula> operands) {
  return MakeNary(Op::kOr, std::move(operands));
}

namespace {
void SortPair(Formula& a, Formula& b) {
  if (CompareFormulas(b, a) < 0) std::swap(a, b);
}
}  // namespace

Formula FormulaFactory::Xor(Formula a, Formula b) {
  if (a == b) return False();
  if (a.op() == Op::kFalse) return b;
  if (b.op() == Op::kFalse) return a;
  if (a.op() == Op::kTrue) return Not(b);
  if (b.op() == Op::kTrue) return Not(a);
  SortPair(a, b);
  return Intern(Op::kXor, "", {a, b});
}

Formula FormulaFactory::Equiv(Formula a, Formula b) {
  if (a == b) return True();
  if (a.op() == Op::kTrue) return b;
  if (b.op() == Op::kTrue) return a;
  if (a.op() == Op::kFalse) return Not(b);
  if (b.op() == Op::kFalse) return Not(a);
  SortPair(a, b);
  return Intern(Op::kEquiv, "", {a, b});
}

Formula FormulaFactory::Implies(Formula a, Formula b) {
  if (a.op() == Op::kTrue) return b;
  if (a.op() == Op::kFalse || b.op() == Op::kTrue || a == b) return True();
  if (b.op() == Op::kFalse) return Not(a);
  return Intern(Op::kImplies, "", {a, b});
}

Formula FormulaFactory::Until(Formula a, Formula b) {
  if (b.is_constant() || a.op() == Op::kFalse || a == b) return b;
  return Intern(Op::kUntil, "", {a, b});
}

Formula FormulaFactory::Release(Formula a, Formula b) {
  if (b.is_constant() || a.op() == Op::kTrue || a == b) return b;
  return Intern(Op::kRelease, "", {a, b});
}

Formula FormulaFactory::WeakUntil(Formula a, Formula b) {
  // f W 1 = 1, 0 W f = f, f W f = f, 1 W f = 1.
  if (b.op() == Op::kTrue || a.op() == Op::kFalse || a == b) return b;
  if (a.op() == Op::kTrue) return a;
  return Intern(Op::kWeakUntil, "", {a, b});
}

Formula FormulaFactory::StrongRelease(Formula a, Formula b) {
  // f M 0 = 0, 0 M f = 0, f M f = f, 1 M f = f.
  if (b.op() == Op::kFalse || a.op() == Op::kTrue || a == b) return b;
  if (a.op() == Op::kFalse) return a;
  return Intern(Op::kStrongRelease, "", {a, b});
}

Formula FormulaFactory::Make(Op op, std::vector<Formula> operands) {
  auto arity = [&](std::size_t n) {
    SELP_THROW_UNLESS(operands.size() == n, OpName(op), operands.size());
  };
  switch (op) {
    case Op::kTrue:
      arity(0);
      return True();
    case Op::kFalse:
      arity(0);
      return False();
    case Op::kAtom:
      SELP_THROW_UNLESS(false, "use Atom(name)");
      break;
    case Op::kNot:
      arity(1);
      return Not(operands[0]);
    case Op::kNext:
      arity(1);
      return Next(operands[0]);
    case Op::kWeakNext:
      arity(1);
      return WeakNext(operands[0]);
    case Op::kFinally:
      arity(1);
      return Finally(operands[0]);
    case Op::kGlobally:
      arity(1);
      return Globally(operands[0]);
    case Op::kAnd:
      return And(std::move(operands));
    case Op::kOr:
      return Or(std::move(operands));
    case Op::kXor:
      arity(2);
      return Xor(operands[0], operands[1]);
    case Op::kImplies:
      arity(2);
      return Implies(operands[0], operands[1]);
    case Op::kEquiv:
      arity(2);
      return Equiv(operands[0], operands[1]);
    case Op::kUntil:
      arity(2);
      return Until(operands[0], operands[1]);
    case Op::kRelease:
      arity(2);
      return Release(operands[0], operands[1]);
    case Op::kWeakUntil:
      arity(2);
      return WeakUntil(operands[0], operands[1]);
    case Op::kStrongRelease:
      arity(2);
      return StrongRelease(operands[0], operands[1]);
  }
  SELP_THROW_UNLESS(false, "unknown operator");
  return {};
}

Formula FormulaFactory::Import(Formula f) {
  std::unordered_map<const FormulaNode*, Formula> done;
  Formula result;
  ForEachNode(f, [&](Formula g) {
    Formula made;
    if (g.op() == Op::kAtom) {
      made = Atom(g.name());
    } else {
      std::vector<Formula> kids;
      kids.reserve(g.num_children());
      for (Formula c : g.children()) kids.push_back(done.at(c.node()));
      made = Make(g.op(), std::move(kids));
    }
    done.emplace(g.node(), made);
    result = made;
  });
  return result;
}

void ForEachNode(Formula f, const std::function<void(Formula)>& visit) {
  // Iterative post-order: formulas may be thousands of levels deep.
  std::unordered_set<const FormulaNode*> seen;
  std::vector<std::pair<Formula, std::size_t>> stack{{f, 0}};
  seen.insert(f.node());
  while (!stack.empty()) {
    auto& [g, next] = stack.back();
    if (next < g.num_children()) {
      Formula c = g.child(next++);
      if (seen.insert(c.node()).second) stack.emplace_back(c, 0);
      continue;
    }
    Formula done = g;
    stack.pop_back();
    visit(done);
  }
}

std::vector<Formula> TopLevelConjuncts(Formula f) {
  if (f.op() != Op::kAnd) return {f};
  return {f.children().begin(), f.children().end()};
}

std::vector<std::string> Propositions(Formula f) {
  std::vector<std::string> names;
  ForEachNode(f, [&](Formula g) {
    if (g.op() == Op::kAtom) names.push_back(g.name());
  });
  std::sort(names.begin(), names.end());
  return names;
}

bool MentionsAtom(Formula f, std::string_view name) {
  bool found = false;
  ForEachNode(f, [&](Formula g) {
    found = found || (g.op() == Op::kAtom && g.name() == name);
  });
  return found;
}

}  // namespace selp::ltl
