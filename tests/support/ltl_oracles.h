// Independent infinite-trace LTL oracles built on Debian's `lbt` and `spin`
// (docs/ltl.md §6). Each translates the formula with the external tool
// (lbt: GPVW tableau to a state-based generalised Büchi automaton in LBTT
// format; spin: `spin -f` never claim), parses the automaton, and decides
// emptiness with its own small SCC check: no code is shared with
// selp::automata.
//
// Atoms are renamed p0, p1, ... (sorted by name) before the formula is
// printed for the tool. Every call is bounded by a timeout. Results are
// std::nullopt when the tool is missing, times out, crashes (lbt segfaults
// on some inputs) or prints something unreadable, and for spin when the
// formula uses X or N (Debian's spin is built without next).
#pragma once

#include <optional>
#include <string>

#include "selp/ltl/formula.h"

namespace selp::testing {

bool HaveLbt();
bool HaveSpin();

/// Seconds allowed per external call. lbt answers in milliseconds; spin's
/// translator sometimes blows up (docs/ltl.md §6), which is then a skip.
inline constexpr double kLbtTimeoutSeconds = 10.0;
inline constexpr double kSpinTimeoutSeconds = 2.0;

/// `f` with atoms renamed p0, p1, ... (by sorted name), printed in lbt's
/// prefix syntax or in spin's syntax. Exposed for messages.
std::string ForLbt(ltl::Formula f);
std::string ForSpin(ltl::Formula f);

/// Is `f` satisfiable over infinite words?
std::optional<bool> LbtSatisfiable(ltl::Formula f);
std::optional<bool> SpinSatisfiable(ltl::Formula f);

/// Same infinite-word language? Checks `a & !b` and `!a & b` separately
/// (smaller automata than the xor; avoids lbt's crash on some xors).
std::optional<bool> LbtEquivalent(ltl::Formula a, ltl::Formula b);
std::optional<bool> SpinEquivalent(ltl::Formula a, ltl::Formula b);

}  // namespace selp::testing
