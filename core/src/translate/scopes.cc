// The scopes of the property specification patterns (docs/translate.md,
// "Scopes"): a property stated "before r", "after q", "between q and r" or
// "after q until r" holds on that part of the trace only. The formulas are
// the published mappings of Dwyer, Avrunin and Corbett's pattern catalogue,
// written once per body shape: universality and absence (G x), existence
// (F x), precedence (x W y) and response (G (x -> F y)).
#include <algorithm>

#include "selp/ltl/formula.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"

#include "formula_text.h"
#include "readers.h"

namespace selp::translate::internal {
namespace {

// A placeholder's verb: "between q holds and r holds", "after q occurs".
bool IsScopeVerb(const std::string& w) {
  static const Words k = {"holds",    "hold",     "is",      "true",
                          "occurs",   "occur",    "happens", "happen",
                          "becomes",  "become",   "has",     "held",
                          "occurred", "happened", "does",    "been"};
  return std::find(k.begin(), k.end(), w) != k.end();
}

// Reads "<placeholder> <verbs>" at w[*i]; the placeholder, or empty.
std::string PlaceholderAt(const Words& w, std::size_t* i,
                          std::span<const std::string> placeholders) {
  if (*i >= w.size() || std::find(placeholders.begin(), placeholders.end(),
                                  w[*i]) == placeholders.end()) {
    return "";
  }
  std::string p = w[(*i)++];
  while (*i < w.size() && IsScopeVerb(w[*i])) ++*i;
  return p;
}

// The scope phrase starting at w[*i] ("between q and r", "after q until
// r", and with `single` also "before r", "after q"); *i moves past it.
std::optional<Scope> ScopeAt(const Words& w, std::size_t* i, bool single,
                             std::span<const std::string> placeholders) {
  std::size_t k = *i;
  if (k >= w.size()) return std::nullopt;
  const std::string& head = w[k++];
  Scope s;
  if (head == "between") {
    s.kind = Scope::Kind::kBetween;
    s.q = PlaceholderAt(w, &k, placeholders);
    if (s.q.empty() || k >= w.size() || w[k++] != "and") return std::nullopt;
    s.r = PlaceholderAt(w, &k, placeholders);
  } else if (head == "after" || head == "from") {
    s.q = PlaceholderAt(w, &k, placeholders);
    if (s.q.empty()) return std::nullopt;
    if (k < w.size() && w[k] == "and") ++k;
    if (k < w.size() && w[k] == "until") {
      ++k;
      s.kind = Scope::Kind::kAfterUntil;
      s.r = PlaceholderAt(w, &k, placeholders);
    } else if (single && head == "after") {
      s.kind = Scope::Kind::kAfter;
    } else {
      return std::nullopt;
    }
  } else if (head == "before" && single) {
    s.kind = Scope::Kind::kBefore;
    s.r = PlaceholderAt(w, &k, placeholders);
  } else {
    return std::nullopt;
  }
  if (s.kind != Scope::Kind::kAfter && s.r.empty()) return std::nullopt;
  if (s.q == s.r) return std::nullopt;
  *i = k;
  return s;
}

bool NamesOne(const Words& w, std::span<const std::string> placeholders) {
  return std::any_of(w.begin(), w.end(), [&](const std::string& x) {
    return std::find(placeholders.begin(), placeholders.end(), x) !=
           placeholders.end();
  });
}

// The shapes a scope knows how to restrict.
struct Shape {
  enum class Kind { kUniversality, kExistence, kPrecedence, kResponse } kind;
  std::string x, y;  // G x, F x, x W y, G (x -> F y)
};

// `interval`: the scope is closed by r, so a plain state, "p is false
// between q and r", holds throughout it.
std::optional<Shape> ShapeOf(ltl::Formula f, bool interval) {
  using ltl::Op;
  auto text = [](ltl::Formula g) { return ltl::ToString(g); };
  if (f.is_boolean()) {
    if (!interval) return std::nullopt;
    return Shape{Shape::Kind::kUniversality, text(f), ""};
  }
  const bool unary = f.num_children() == 1;
  if (unary && f.op() == Op::kGlobally && f.child(0).is_boolean()) {
    return Shape{Shape::Kind::kUniversality, text(f.child(0)), ""};
  }
  if (unary && f.op() == Op::kFinally && f.child(0).is_boolean()) {
    return Shape{Shape::Kind::kExistence, text(f.child(0)), ""};
  }
  if (f.op() == Op::kWeakUntil && f.child(0).is_boolean() &&
      f.child(1).is_boolean()) {
    return Shape{Shape::Kind::kPrecedence, text(f.child(0)), text(f.child(1))};
  }
  if (unary && f.op() == Op::kGlobally && f.child(0).op() == Op::kImplies) {
    const ltl::Formula cause = f.child(0).child(0);
    const ltl::Formula effect = f.child(0).child(1);
    if (cause.is_boolean() && effect.op() == Op::kFinally &&
        effect.child(0).is_boolean()) {
      return Shape{Shape::Kind::kResponse, text(cause), text(effect.child(0))};
    }
  }
  return std::nullopt;
}

// The shape on the stretch before r: up to r when r comes (`weak`: also
// when it never does).
std::string BeforeR(const Shape& s, const std::string& r, bool weak) {
  auto until = [&](const std::string& a, const std::string& b) {
    return weak ? W(a, b) : U(a, b);
  };
  const std::string not_r = Not(r);
  switch (s.kind) {
    case Shape::Kind::kUniversality:
      return until(s.x, r);
    case Shape::Kind::kExistence:
      // An existence is owed before r, whether r comes or not.
      return U(not_r, And({s.x, not_r}));
    case Shape::Kind::kPrecedence:
      return until(s.x, Or({s.y, r}));
    case Shape::Kind::kResponse:
      return until(Implies(s.x, U(not_r, And({s.y, not_r}))), r);
  }
  return "";
}

}  // namespace

std::optional<Scope> TakeScope(Words& words,
                               std::span<const std::string> placeholders) {
  // Fronted, up to its comma: "between q and r, p never holds".
  std::size_t i = 0;
  if (auto s = ScopeAt(words, &i, true, placeholders)) {
    const bool comma = i < words.size() && words[i] == ",";
    if (comma) ++i;
    const bool paired =
        s->kind == Scope::Kind::kBetween || s->kind == Scope::Kind::kAfterUntil;
    Words rest(words.begin() + static_cast<std::ptrdiff_t>(i), words.end());
    if ((comma || paired) && NamesOne(rest, placeholders)) {
      words = std::move(rest);
      return s;
    }
  }
  // Closing: "p is false between q and r", "p holds after q until r".
  std::size_t end = words.size();
  while (end > 0 && words[end - 1] == ",") --end;
  for (std::size_t k = 1; k < end; ++k) {
    std::size_t at = k;
    auto s = ScopeAt(words, &at, false, placeholders);
    if (!s || at != end) continue;
    Words rest(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(k));
    while (!rest.empty() && rest.back() == ",") rest.pop_back();
    if (!NamesOne(rest, placeholders)) return std::nullopt;
    words = std::move(rest);
    return s;
  }
  return std::nullopt;
}

std::optional<std::string> Scoped(const Scope& scope, const std::string& body) {
  ltl::FormulaFactory factory;
  auto parsed = ltl::ParseFormula(factory, body);
  if (!parsed) return std::nullopt;
  const std::optional<Shape> shape =
      ShapeOf(*parsed, scope.kind == Scope::Kind::kBetween ||
                           scope.kind == Scope::Kind::kAfterUntil);
  if (!shape) return std::nullopt;
  const std::string& q = scope.q;
  const std::string& r = scope.r;
  switch (scope.kind) {
    case Scope::Kind::kBefore:
      return Implies(F(r), BeforeR(*shape, r, false));
    case Scope::Kind::kAfter:
      // From the first q on; a G-shaped body holds after every q alike.
      if (shape->kind == Shape::Kind::kUniversality ||
          shape->kind == Shape::Kind::kResponse) {
        return G(Implies(q, body));
      }
      return Or({G(Not(q)), F(And({q, body}))});
    case Scope::Kind::kBetween:
      return G(Implies(And({q, Not(r), F(r)}), BeforeR(*shape, r, false)));
    case Scope::Kind::kAfterUntil:
      return G(Implies(And({q, Not(r)}), BeforeR(*shape, r, true)));
  }
  return std::nullopt;
}

}  // namespace selp::translate::internal
