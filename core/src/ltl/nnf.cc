#include "selp/ltl/nnf.h"

#include <unordered_map>
#include <utility>
#include <vector>

#include "selp/common/check.h"

namespace selp::ltl {

Formula LtlNegationNormalForm(FormulaFactory& factory, Formula f, bool negate) {
  SELP_THROW_UNLESS(f, "null formula");
  // Both polarities of every node, children before parents: one pass, no
  // recursion, and shared subformulas are converted once.
  struct Both {
    Formula pos, neg;
  };
  std::unordered_map<const FormulaNode*, Both> done;
  ForEachNode(f, [&](Formula g) {
    auto kid = [&](std::size_t i) -> const Both& {
      return done.at(g.child(i).node());
    };
    Both r;
    switch (g.op()) {
      case Op::kTrue:
        r = {factory.True(), factory.False()};
        break;
      case Op::kFalse:
        r = {factory.False(), factory.True()};
        break;
      case Op::kAtom: {
        Formula a = factory.Atom(g.name());
        r = {a, factory.Not(a)};
        break;
      }
      case Op::kNot:
        r = {kid(0).neg, kid(0).pos};
        break;
      case Op::kAnd:
      case Op::kOr: {
        std::vector<Formula> pos, neg;
        for (std::size_t i = 0; i < g.num_children(); ++i) {
          pos.push_back(kid(i).pos);
          neg.push_back(kid(i).neg);
        }
        if (g.op() == Op::kAnd) {
          r = {factory.And(std::move(pos)), factory.Or(std::move(neg))};
        } else {
          r = {factory.Or(std::move(pos)), factory.And(std::move(neg))};
        }
        break;
      }
      case Op::kXor:
      case Op::kEquiv: {
        const Both& a = kid(0);
        const Both& b = kid(1);
        Formula same =
            factory.Or(factory.And(a.pos, b.pos), factory.And(a.neg, b.neg));
        Formula differ =
            factory.Or(factory.And(a.pos, b.neg), factory.And(a.neg, b.pos));
        r = g.op() == Op::kXor ? Both{differ, same} : Both{same, differ};
        break;
      }
      case Op::kImplies:
        r = {factory.Or(kid(0).neg, kid(1).pos),
             factory.And(kid(0).pos, kid(1).neg)};
        break;
      case Op::kNext:
      case Op::kWeakNext: {
        // On infinite words there is always a next step: X 1 = 1.
        auto next = [&](Formula c) {
          return c.is_constant() ? c : factory.Next(c);
        };
        r = {next(kid(0).pos), next(kid(0).neg)};
        break;
      }
      case Op::kFinally:
        r = {factory.Finally(kid(0).pos), factory.Globally(kid(0).neg)};
        break;
      case Op::kGlobally:
        r = {factory.Globally(kid(0).pos), factory.Finally(kid(0).neg)};
        break;
      case Op::kUntil:  // !(a U b) = !a R !b
        r = {factory.Until(kid(0).pos, kid(1).pos),
             factory.Release(kid(0).neg, kid(1).neg)};
        break;
      case Op::kRelease:
        r = {factory.Release(kid(0).pos, kid(1).pos),
             factory.Until(kid(0).neg, kid(1).neg)};
        break;
      case Op::kWeakUntil:  // !(a W b) = !b U (!a & !b) = !a M !b
        r = {factory.WeakUntil(kid(0).pos, kid(1).pos),
             factory.StrongRelease(kid(0).neg, kid(1).neg)};
        break;
      case Op::kStrongRelease:  // !(a M b) = !b R (!a | !b) = !a W !b
        r = {factory.StrongRelease(kid(0).pos, kid(1).pos),
             factory.WeakUntil(kid(0).neg, kid(1).neg)};
        break;
    }
    done.emplace(g.node(), r);
  });
  const Both& root = done.at(f.node());
  return negate ? root.neg : root.pos;
}

bool IsSyntacticallyCoSafe(Formula f) {
  SELP_THROW_UNLESS(f, "null formula");
  // For every node: is the normal form of the node (pos) / of its negation
  // (neg) co-safe? Negation swaps F/G, U/R and M/W.
  struct Both {
    bool pos, neg;
  };
  std::unordered_map<const FormulaNode*, Both> done;
  ForEachNode(f, [&](Formula g) {
    auto kid = [&](std::size_t i) -> const Both& {
      return done.at(g.child(i).node());
    };
    auto all = [&](bool Both::*side) {
      for (std::size_t i = 0; i < g.num_children(); ++i) {
        if (!(kid(i).*side)) return false;
      }
      return true;
    };
    Both r{true, true};
    switch (g.op()) {
      case Op::kTrue:
      case Op::kFalse:
      case Op::kAtom:
        break;
      case Op::kNot:
        r = {kid(0).neg, kid(0).pos};
        break;
      case Op::kAnd:
      case Op::kOr:
      case Op::kNext:
      case Op::kWeakNext:
        r = {all(&Both::pos), all(&Both::neg)};
        break;
      case Op::kXor:
      case Op::kEquiv: {
        const bool both = all(&Both::pos) && all(&Both::neg);
        r = {both, both};
        break;
      }
      case Op::kImplies:
        r = {kid(0).neg && kid(1).pos, kid(0).pos && kid(1).neg};
        break;
      case Op::kFinally:
      case Op::kUntil:
      case Op::kStrongRelease:
        r = {all(&Both::pos), false};
        break;
      case Op::kGlobally:
      case Op::kRelease:
      case Op::kWeakUntil:
        r = {false, all(&Both::neg)};
        break;
    }
    done.emplace(g.node(), r);
  });
  return done.at(f.node()).pos;
}

}  // namespace selp::ltl
