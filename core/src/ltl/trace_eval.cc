#include "selp/ltl/trace_eval.h"

#include <algorithm>
#include <cstddef>
#include <unordered_map>
#include <vector>

#include "selp/common/check.h"

namespace selp::ltl {
namespace {

// The truth value of one subformula at every position 0..n-1.
using Bits = std::vector<bool>;

// Fills `out` for node `f` from its children's vectors. Temporal operators
// are computed backwards from the last position, with the value "one past
// the end" fixed by the operator (false for the strong ones).
void EvalNode(Formula f, const NamedTrace& trace,
              const std::vector<const Bits*>& kids, Bits& out) {
  const std::size_t n = trace.size();
  out.assign(n, false);
  auto kid = [&](std::size_t c, std::size_t i) -> bool {
    return (*kids[c])[i];
  };
  switch (f.op()) {
    case Op::kFalse:
      return;
    case Op::kTrue:
      out.assign(n, true);
      return;
    case Op::kAtom:
      for (std::size_t i = 0; i < n; ++i) {
        out[i] = std::find(trace[i].begin(), trace[i].end(), f.name()) !=
                 trace[i].end();
      }
      return;
    case Op::kNot:
      for (std::size_t i = 0; i < n; ++i) out[i] = !kid(0, i);
      return;
    case Op::kAnd:
    case Op::kOr: {
      const bool is_and = f.op() == Op::kAnd;
      for (std::size_t i = 0; i < n; ++i) {
        bool value = is_and;
        for (std::size_t c = 0; c < kids.size(); ++c) {
          if (kid(c, i) != is_and) {
            value = !is_and;
            break;
          }
        }
        out[i] = value;
      }
      return;
    }
    case Op::kXor:
      for (std::size_t i = 0; i < n; ++i) out[i] = kid(0, i) != kid(1, i);
      return;
    case Op::kImplies:
      for (std::size_t i = 0; i < n; ++i) out[i] = !kid(0, i) || kid(1, i);
      return;
    case Op::kEquiv:
      for (std::size_t i = 0; i < n; ++i) out[i] = kid(0, i) == kid(1, i);
      return;
    case Op::kNext:  // strong: a next position exists and f holds there
      for (std::size_t i = 0; i + 1 < n; ++i) out[i] = kid(0, i + 1);
      out[n - 1] = false;
      return;
    case Op::kWeakNext:  // weak: no next position, or f holds there
      for (std::size_t i = 0; i + 1 < n; ++i) out[i] = kid(0, i + 1);
      out[n - 1] = true;
      return;
    default:
      break;
  }
  // F, G, U, R, W, M: out[i] = now(i) || (keep(i) && out[i+1]) in the
  // "until" shape, or now(i) && (keep(i) || out[i+1]) in the "release"
  // shape, with out[n] given.
  const bool weak = f.op() == Op::kGlobally || f.op() == Op::kWeakUntil ||
                    f.op() == Op::kRelease;
  bool next = weak;  // out[i+1], starting with out[n]
  for (std::size_t i = n; i-- > 0;) {
    bool value = false;
    switch (f.op()) {
      case Op::kFinally:  // out[n] = false
        value = kid(0, i) || next;
        break;
      case Op::kGlobally:  // out[n] = true
        value = kid(0, i) && next;
        break;
      case Op::kUntil:  // f U g, out[n] = false
        value = kid(1, i) || (kid(0, i) && next);
        break;
      case Op::kWeakUntil:  // f W g, out[n] = true
        value = kid(1, i) || (kid(0, i) && next);
        break;
      case Op::kRelease:  // f R g = !(!f U !g), out[n] = true
        value = kid(1, i) && (kid(0, i) || next);
        break;
      case Op::kStrongRelease:  // f M g = g U (f & g), out[n] = false
        value = kid(1, i) && (kid(0, i) || next);
        break;
      default:
        SELP_THROW_UNLESS(false, "unknown operator", OpName(f.op()));
    }
    out[i] = value;
    next = value;
  }
}

// One subformula at every position 0..n-1 of the lasso u·v^ω, with
// n = |u| + |v|; the position after n-1 is |u| (the loop start).
void EvalLassoNode(Formula f, const NamedTrace& word, std::size_t loop,
                   const std::vector<const Bits*>& kids, Bits& out) {
  const std::size_t n = word.size();
  auto kid = [&](std::size_t c, std::size_t i) -> bool {
    return (*kids[c])[i];
  };
  switch (f.op()) {
    case Op::kNext:
    case Op::kWeakNext:  // infinite words: both mean "at the next step"
      out.assign(n, false);
      for (std::size_t i = 0; i < n; ++i) {
        out[i] = kid(0, i + 1 < n ? i + 1 : loop);
      }
      return;
    case Op::kFinally:
    case Op::kGlobally:
    case Op::kUntil:
    case Op::kRelease:
    case Op::kWeakUntil:
    case Op::kStrongRelease:
      break;
    default:  // Boolean operators: the same pointwise rules as for LTLf
      EvalNode(f, word, kids, out);
      return;
  }
  // Every remaining operator is a fixpoint of
  //   until shape:   out[i] = now(i) || (keep(i) && out[i+1])
  //   release shape: out[i] = now(i) && (keep(i) || out[i+1])
  // least for F, U, M and greatest for G, R, W.
  const bool unary = f.num_children() == 1;
  const bool until_shape = f.op() == Op::kFinally || f.op() == Op::kUntil ||
                           f.op() == Op::kWeakUntil;
  const bool least = f.op() == Op::kFinally || f.op() == Op::kUntil ||
                     f.op() == Op::kStrongRelease;
  auto now = [&](std::size_t i) { return kid(unary ? 0 : 1, i); };
  auto keep = [&](std::size_t i) {
    if (unary) return f.op() == Op::kFinally;  // F: keep 1; G: keep 0
    return kid(0, i);
  };
  auto step = [&](std::size_t i, bool next) {
    return until_shape ? now(i) || (keep(i) && next)
                       : now(i) && (keep(i) || next);
  };
  out.assign(n, false);
  // On the loop, start from the extreme value after its last position and
  // go round twice: the first round already gets the loop start right (its
  // witness, if any, lies within one round), the second propagates it.
  bool next = !least;
  for (int round = 0; round < 2; ++round) {
    for (std::size_t i = n; i-- > loop;) {
      next = step(i, next);
      out[i] = next;
    }
  }
  next = out[loop];
  for (std::size_t i = loop; i-- > 0;) {
    next = step(i, next);
    out[i] = next;
  }
}

// Evaluates every distinct node of `f` once, children before parents (no
// recursion on the formula's depth), with `eval(node, children's values,
// out)`; the root's value at position 0.
template <class EvalFn>
bool EvaluateBottomUp(Formula f, EvalFn eval) {
  std::vector<Formula> order;
  ForEachNode(f, [&](Formula g) { order.push_back(g); });
  std::unordered_map<const FormulaNode*, std::size_t> index;
  index.reserve(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    index.emplace(order[k].node(), k);
  }
  std::vector<Bits> values(order.size());
  std::vector<const Bits*> kids;
  for (std::size_t k = 0; k < order.size(); ++k) {
    kids.clear();
    for (Formula c : order[k].children()) {
      kids.push_back(&values[index.at(c.node())]);
    }
    eval(order[k], kids, values[k]);
  }
  return values.back()[0];  // the root is visited last
}

}  // namespace

bool HoldsLtlOnLasso(Formula f, const NamedTrace& prefix,
                     const NamedTrace& cycle) {
  SELP_THROW_UNLESS(f, "null formula");
  SELP_THROW_UNLESS(!cycle.empty(), "the cycle of a lasso is non-empty");
  NamedTrace word = prefix;
  word.insert(word.end(), cycle.begin(), cycle.end());
  return EvaluateBottomUp(
      f, [&](Formula g, const std::vector<const Bits*>& kids, Bits& out) {
        EvalLassoNode(g, word, prefix.size(), kids, out);
      });
}

bool HoldsLtlf(Formula f, const NamedTrace& trace) {
  SELP_THROW_UNLESS(f, "null formula");
  SELP_THROW_UNLESS(!trace.empty(), "LTLf traces are non-empty");
  return EvaluateBottomUp(
      f, [&](Formula g, const std::vector<const Bits*>& kids, Bits& out) {
        EvalNode(g, trace, kids, out);
      });
}

}  // namespace selp::ltl
