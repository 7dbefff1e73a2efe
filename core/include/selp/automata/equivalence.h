/// @file
/// LTLf equivalence (same language of non-empty finite traces over 2^AP)
/// with a shortest distinguishing trace, and canonical keys: equal keys iff
/// equivalent formulas, whatever propositions each mentions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "selp/automata/dfa.h"
#include "selp/ltl/formula.h"

namespace selp::automata {

/// A finite trace: for each step, the names of the propositions true there.
using Trace = std::vector<std::vector<std::string>>;

struct EquivalenceResult {
  bool equivalent{false};
  /// When not equivalent: a shortest trace accepted by exactly one side.
  std::optional<Trace> witness;
};

[[nodiscard]] Result<EquivalenceResult> CheckLtlfEquivalence(
    ltl::Formula a, ltl::Formula b, const Budget& budget = {});

/// A byte string identifying the LTLf language of `f`: the minimal DFA over
/// the propositions the language depends on, in canonical state order.
[[nodiscard]] Result<std::string> CanonicalKey(ltl::Formula f,
                                               const Budget& budget = {});

}  // namespace selp::automata
