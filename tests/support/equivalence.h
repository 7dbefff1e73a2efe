#pragma once
// LTLf equivalence of two formulas given as text, for tests that compare a
// translation with its ground truth (false when either does not parse).

#include <string>

#include "selp/automata/equivalence.h"
#include "selp/ltl/parser.h"

namespace selp::testing {

inline bool EquivalentLtlf(const std::string& a, const std::string& b) {
  ltl::FormulaFactory factory;
  auto fa = ltl::ParseFormula(factory, a);
  auto fb = ltl::ParseFormula(factory, b);
  if (!fa || !fb) return false;
  auto eq = automata::CheckLtlfEquivalence(*fa, *fb);
  return eq && eq->equivalent;
}

}  // namespace selp::testing
