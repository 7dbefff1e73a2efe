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

}  // namespace

bool HoldsLtlf(Formula f, const NamedTrace& trace) {
  SELP_THROW_UNLESS(f, "null formula");
  SELP_THROW_UNLESS(!trace.empty(), "LTLf traces are non-empty");
  // One vector per distinct node, children before parents (no recursion on
  // the formula's depth).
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
    EvalNode(order[k], trace, kids, values[k]);
  }
  return values.back()[0];  // the root is visited last
}

}  // namespace selp::ltl
