/// @file
/// A direct evaluator of the LTLf definition (De Giacomo & Vardi 2013) on a
/// finite, non-empty trace, by dynamic programming over positions. It shares
/// nothing with the automata code, so it serves as their independent oracle
/// (and as the plan checker's cross-check).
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

}  // namespace selp::ltl
