/// @file
/// Direct evaluators of the LTLf definition (De Giacomo & Vardi 2013) on a
/// finite, non-empty trace, and of the LTL definition on an ultimately
/// periodic infinite word (a lasso), by dynamic programming over positions.
/// They share nothing with the automata code, so they serve as their
/// independent oracles (and as the plan checker's cross-check).
#pragma once

#include <string>
#include <vector>

#include "selp/ltl/formula.h"

namespace selp::ltl {

/// For each step, the names of the propositions true there.
using NamedTrace = std::vector<std::vector<std::string>>;

/// Does `trace` (non-empty) satisfy `f` at position 0 under LTLf semantics
/// (`X` strong next, `N` weak next)? Throws std::exception if trace is empty.
bool HoldsLtlf(Formula f, const NamedTrace& trace);

/// Does the infinite word `prefix` · `cycle`^ω satisfy `f` at position 0
/// under LTL semantics (`X` and `N` both mean "at the next step")? `prefix`
/// may be empty. Throws std::exception if `cycle` is empty.
bool HoldsLtlOnLasso(Formula f, const NamedTrace& prefix,
                     const NamedTrace& cycle);

}  // namespace selp::ltl
