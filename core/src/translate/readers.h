// The embedded translator's two readers (private to selp_translate): the
// pattern grammar over a whole command and the compositional reader over
// its clauses. Both return alternative readings with heuristic scores; the
// learned scorer (translator_scorer.h) ranks their union.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "formula_text.h"

namespace selp::translate::internal {

struct Reading {
  std::string formula;
  /// Heuristic log-score of the reader; higher is better.
  double score{0};
  std::string pattern;
};
using Readings = std::vector<Reading>;

/// The pattern grammar (the Lang2LTL mission patterns from cue words and
/// placeholder order). Empty when no pattern matches.
Readings ReadPatterns(std::string_view lifted_text,
                      std::span<const std::string> placeholders);

/// The compositional reader: splits the command into clauses at its
/// connectives, gives each clause a meaning and composes the meanings by
/// the connectives. `clauses` is the number of clauses it found and
/// `dangling` the number of clauses that name no placeholder (a sign the
/// split went wrong). `spec` says every clause reads as property English
/// (states, no motion). Empty readings when the command does not parse.
struct Composition {
  Readings readings;
  int clauses{0};
  int dangling{0};
  bool spec{false};
  /// Opened by a denying frame ("it is not true that …"), which the
  /// grammar's patterns do not read.
  bool denied_frame{false};
};
Composition ReadClauses(std::string_view lifted_text,
                        std::span<const std::string> placeholders);

/// A command's statements, to translate apart and conjoin: its sentences
/// ("go to a. avoid b at all times."), unless one continues the sentence
/// before it ("then go to b", "do not touch c on your way"), and a clause
/// opening with its own frame after "and" ("..., and it is always the
/// case that ..."). A statement that names no placeholder joins its
/// neighbour; one statement when there is nothing to split.
std::vector<std::string> SplitStatements(
    std::string_view lifted_text, std::span<const std::string> placeholders);

/// A command with its speaker's self-correction carried out: "go to a, no
/// wait, b first" -> "go to a, but b first"; "go to a, sorry, I meant b"
/// -> "go to b"; "go to a, then b, no wait, b first, then a" -> "go to b
/// first, then a". The text itself when it has none.
std::string WithoutSelfCorrections(std::string_view lifted_text,
                                   std::span<const std::string> placeholders);

/// A command with a statement its speaker restates ("a is never followed
/// by b; that is, whenever a holds, b is false in the next state", ", i.e.
/// …", ", in other words …") read as the restatement, which names every
/// placeholder the statement did. The text itself when it has none.
std::string WithoutRestatedClauses(std::string_view lifted_text,
                                   std::span<const std::string> placeholders);

/// A scope of the property specification patterns (scopes.cc): the part
/// of the trace a property speaks of. `q` opens it, `r` closes it.
struct Scope {
  enum class Kind { kBefore, kAfter, kBetween, kAfterUntil } kind{};
  std::string q, r;
};
/// Takes a scope phrase off the front ("between q and r, ...", "after q,
/// ...", "before r, ...") or the end ("... after q until r") of `words`.
std::optional<Scope> TakeScope(Words& words,
                               std::span<const std::string> placeholders);
/// `body` restricted to `scope`; nullopt unless the body has the shape of
/// a universality or absence, existence, precedence or response.
std::optional<std::string> Scoped(const Scope& scope, const std::string& body);

}  // namespace selp::translate::internal
