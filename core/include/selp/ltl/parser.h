/// @file
/// Parses LTL formulas written in Spot's infix syntax (all of its synonyms,
/// precedence and associativity, atom rules, bounded sugar, comments), plus
/// the weak next `N` / `WX`, and the prefix notation of the Lang2LTL / SELP
/// datasets (`& F a F b`, `i` implies, `e` iff). Errors are values located by
/// byte offset; the parser never recurses on the input, so any nesting depth
/// is safe (and bounded by ParseOptions::max_depth). Depends on ltl/formula.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "selp/common/error.h"
#include "selp/ltl/formula.h"

namespace selp::ltl {

enum class Syntax {
  kAuto,    // infix; if that fails and prefix succeeds, prefix
  kInfix,   // Spot's syntax
  kPrefix,  // Lang2LTL / SELP prefix notation
};

struct ParseOptions {
  Syntax syntax{Syntax::kAuto};
  /// Longest accepted input, in bytes.
  std::size_t max_length{1u << 20};
  /// Longest accepted formula as printed (ToString), in bytes: bounded
  /// operators expand to much more than they say (`G[:500] G[:500] a`), and
  /// with the default limits every accepted formula's text re-parses.
  std::size_t max_printed_length{1u << 20};
  /// Deepest accepted formula (height of the syntax tree after parsing).
  /// The text itself may not nest deeper either: at most max_depth pending
  /// operators and max_depth open parentheses at any point.
  std::uint32_t max_depth{10000};
};

/// Parses `text`. On failure the Error has code kInvalidArgument, a reason
/// among ltl.parse.{empty, unexpected_token, unexpected_end, missing_operand,
/// unclosed_parenthesis, unmatched_parenthesis, unclosed_string,
/// unclosed_comment, invalid_character, bad_bound, unsupported, too_long,
/// too_deep}, and one violation whose span locates the problem (byte offsets
/// into `text`).
[[nodiscard]] Result<Formula> ParseFormula(FormulaFactory& factory,
                                           std::string_view text,
                                           const ParseOptions& options = {});

}  // namespace selp::ltl
