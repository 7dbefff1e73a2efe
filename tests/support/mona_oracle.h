// An independent LTLf oracle built on MONA (Debian package `mona`): the
// formula is encoded in first-order logic over finite strings (`m2l-str`),
// MONA builds a DFA, and this side parses and normalises it into the
// minimal complete DFA of the formula's language of NON-EMPTY traces
// (docs/ltl.md §6). Project convention: `X` is the strong next, `N` the weak
// next.
//
// Every call runs one `mona` process (bounded to 20 s) on a temporary file.
// Results are std::nullopt when mona is missing, times out or fails, or when
// its output cannot be read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "selp/ltl/formula.h"
#include "selp/ltl/trace_eval.h"

namespace selp::testing {

/// A minimal complete DFA read from MONA and normalised: MONA's pre-initial
/// state dropped, the empty trace rejected, completed with a rejecting sink
/// where needed, unreachable states dropped, minimised (Moore) over
/// `letters` and numbered breadth-first from the initial state.
struct MonaDfa {
  /// Number of states of the minimal complete DFA (incl. rejecting sink).
  std::size_t states{0};
  /// The formula's propositions (sorted); bit i of a letter is props[i].
  std::vector<std::string> props;
  /// The alphabet the DFA was minimised over, as masks over `props` (for
  /// the full alphabet, 0 .. 2^|props|-1; for one-hot alphabets, possibly
  /// repeated masks, e.g. 0 for every proposition the formula ignores).
  std::vector<std::uint64_t> letters;
  std::size_t initial{0};
  std::vector<bool> accepting;
  /// delta[s * letters.size() + l]: successor of s on letters[l].
  std::vector<std::size_t> delta;
  /// "Automaton has N states" as MONA printed it (before normalisation).
  std::size_t mona_states{0};

  [[nodiscard]] std::size_t Step(std::size_t s, std::size_t letter) const {
    return delta[s * letters.size() + letter];
  }
  /// Does the DFA accept `trace` (names not in `props` are ignored)? False
  /// for the empty trace, and when a step's valuation is not a letter of
  /// the alphabet (one-hot alphabets).
  [[nodiscard]] bool Accepts(const ltl::NamedTrace& trace) const;
  /// Length of a shortest accepted (non-empty) trace, or nullopt if the
  /// language is empty.
  [[nodiscard]] std::optional<std::size_t> ShortestAcceptedLength() const;
};

/// True if `mona` is on PATH.
bool HaveMona();

/// The MONA program (m2l-str, one `var2 P<i>` per proposition of `f` in
/// sorted order, one predicate per distinct subformula) whose models are
/// the strings satisfying `f` at position 0. Exposed for debugging.
std::string MonaProgram(ltl::Formula f);

/// The minimal complete DFA of `f` over the full alphabet 2^AP(f).
std::optional<MonaDfa> MonaLtlfDfa(ltl::Formula f);

/// The minimal complete DFA of `f` restricted to one-hot letters: one
/// letter per entry of `props` (in that order), where exactly that
/// proposition is true. Propositions of `f` not in `props` are false at
/// every step; entries of `props` not in `f` make all of f's atoms false.
std::optional<MonaDfa> MonaLtlfDfaOneHot(ltl::Formula f,
                                         const std::vector<std::string>& props);

/// Do `a` and `b` accept the same non-empty finite traces? Encodes
/// `(ex1 p: p = 0) & ~(A <=> B)` and checks its emptiness.
std::optional<bool> MonaEquivalent(ltl::Formula a, ltl::Formula b);

/// Is `f` satisfied by some non-empty finite trace?
std::optional<bool> MonaSatisfiable(ltl::Formula f);

}  // namespace selp::testing
