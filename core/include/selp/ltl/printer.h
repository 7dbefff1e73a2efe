/// @file
/// Prints formulas deterministically. The default style is Spot's infix
/// syntax, parenthesised as Spot's printer does (an operand that is itself a
/// binary or n-ary operator is always parenthesised: `c | (a & b)`), with
/// atoms quoted when they would not re-lex as themselves, so
/// `ParseFormula(ToString(f)) == f` for every formula. The weak next prints
/// as `N` followed by a space or a parenthesis (`N a`, `N(a | b)`). Other
/// styles exist for cross-checking with external tools (spin, lbt).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "selp/ltl/formula.h"

namespace selp::ltl {

enum class PrintStyle {
  kSpot,        // Spot syntax: `a & (b | Xc)`, `G(a -> F b)`
  kFullParens,  // every operand parenthesised (like `ltlfilt -p`)
  kSpin,        // spin: && || ! -> <-> [] <> U V X; W/M/xor rewritten
  kLbt,         // lbt prefix; atoms must already be named p0, p1, ...
};

/// Prints `f`. `N` (weak next) prints as `N`; in kSpin style it becomes
/// `X` (spin has no weak next; only meaningful for infinite traces).
std::string ToString(Formula f, PrintStyle style = PrintStyle::kSpot);

/// ToString(f, style) if it is at most `max_bytes` long, else nullopt, found
/// without printing much past `max_bytes` (shared subformulas can make the
/// text exponentially longer than the formula's node count).
std::optional<std::string> ToStringWithin(Formula f, std::size_t max_bytes,
                                          PrintStyle style = PrintStyle::kSpot);

/// Whether `name` can be printed without quotes and re-parse as that atom.
bool IsBareAtom(std::string_view name);

}  // namespace selp::ltl
