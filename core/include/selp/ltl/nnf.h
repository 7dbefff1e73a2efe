/// @file
/// Negation normal form under infinite-trace (LTL) semantics, and Spot's
/// syntactic co-safety class. Under LTL semantics `X` and `N` coincide and
/// are self-dual (`!X f = X !f`), so these functions are NOT suitable for
/// LTLf, where `!X f = N !f`. Depends on ltl/formula.h only.
#pragma once

#include "selp/ltl/formula.h"

namespace selp::ltl {

/// The LTL negation normal form of `f` (or of `!f` when `negate`), built in
/// `factory` (`f` may come from another factory). The result contains only
/// constants, atoms, negated atoms, `&`, `|`, `X`, `F`, `G`, `U`, `R`, `W`
/// and `M`: `N` becomes `X`, `->`, `<->` and `xor` are expanded, and
/// negations are pushed to the atoms (`!(a U b) = !a R !b`,
/// `!(a W b) = !a M !b`, ...). Shared subformulas stay shared, so the
/// result has at most a constant times as many distinct nodes as `f`
/// (xor and equivalence use both polarities of their operands). Iterative:
/// any nesting depth is safe.
Formula LtlNegationNormalForm(FormulaFactory& factory, Formula f,
                              bool negate = false);

/// True if the LTL negation normal form of `f` uses no temporal operator
/// other than `X` (or `N`), `F`, `U` and `M` (Spot's "syntactic guarantee"
/// class): every word satisfying such a formula has a finite good prefix,
/// all of whose infinite extensions satisfy it. Decided on polarities,
/// without building the normal form.
bool IsSyntacticallyCoSafe(Formula f);

}  // namespace selp::ltl
