/// @file
/// Writes DFAs and generalised Büchi automata as HOA v1 (readable by Spot's
/// autfilt), Graphviz DOT and JSON, or only their sizes (AutomatonStats).
/// Edge labels are Boolean formulas over the alphabet's propositions; over
/// the one-hot alphabet they are read under the one-hot constraint (a label
/// names the letters, `a | b`, or the letters left out, `!c & !d`), and in
/// HOA that constraint is stated once as the alias `@onehot`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "selp/automata/buchi.h"
#include "selp/automata/dfa.h"
#include "selp/common/error.h"
#include "selp/common/stop_token.h"

namespace selp::automata {

/// Bounds on writing one export, checked while it is written: its size and
/// a deadline or cancellation.
struct ExportLimits {
  std::size_t max_bytes{std::numeric_limits<std::size_t>::max()};
  StopToken stop{};
};

/// HOA v1 with state-based acceptance (`Acceptance: 1 Inf(0)` read as
/// finite acceptance, Spot's `--to-finite` convention), `name` quoted.
/// Every edge is one (source, destination) pair. Over the one-hot alphabet
/// the header defines `Alias: @onehot` (exactly one proposition true, as
/// full cubes) and a label is `@onehot&3` / `@onehot&(1|4)` /
/// `@onehot&!2`, so that valuations outside the alphabet match no edge.
std::string ToHoa(const Dfa& dfa, const std::string& name = "");
std::string ToDot(const Dfa& dfa, const std::string& name = "");
/// DOT meant to be laid out and looked at (automata/draw.h): `name` as the
/// title, accepting states double circles, the sink and the edges into it
/// grey and dashed. Over a one-hot alphabet a label lists the actions
/// ("a, b"; "any"; "not a, b" when most actions are on the edge); over other
/// alphabets it is the Boolean formula of ToDot. Long labels are wrapped.
std::string ToPictureDot(const Dfa& dfa, const std::string& name = "");
/// Distinct (source, destination) pairs: the edges a picture draws.
std::size_t NumDrawnEdges(const Dfa& dfa);
/// `{"states", "initial", "accepting": [...], "props", "alphabet",
///   "transitions": [{"from", "to", "label", "letters": [[props...]...]}]}`
/// (edges to the rejecting sink included; `states` counts the sink).
std::string ToJson(const Dfa& dfa);

/// The bounded forms: automata.response_budget_exceeded once the text would
/// pass `limits.max_bytes`, or the stop token's error.
[[nodiscard]] Result<std::string> ToHoa(const Dfa& dfa, const std::string& name,
                                        const ExportLimits& limits);
[[nodiscard]] Result<std::string> ToDot(const Dfa& dfa, const std::string& name,
                                        const ExportLimits& limits);
[[nodiscard]] Result<std::string> ToJson(const Dfa& dfa,
                                         const ExportLimits& limits);

/// Sizes of an automaton, in the manner of Spot's `autfilt --stats`.
struct AutomatonStats {
  std::size_t states{0};
  /// Edges as the exports write them: DFA, one per (source, destination);
  /// Büchi, one per tableau transition.
  std::size_t edges{0};
  /// (state, letter) pairs with a transition, letters counted over the
  /// alphabet (Spot's `%t`); for a Büchi automaton over 2^AP, empty when
  /// the count passes 2^53.
  std::optional<std::uint64_t> transitions;
  /// DFA: accepting states. Büchi: 0 (acceptance is on transitions).
  std::size_t accepting{0};
  /// Büchi: acceptance marks (generalized-Buchi n). DFA: 1 (Büchi-marked
  /// final states in HOA).
  std::size_t acceptance_sets{0};
  std::size_t props{0};
  /// Letters of the alphabet; for 2^AP, empty past 2^53.
  std::optional<std::uint64_t> letters;
};

[[nodiscard]] AutomatonStats Stats(const Dfa& dfa);
[[nodiscard]] AutomatonStats Stats(const BuchiAutomaton& automaton);

/// A generalised Büchi automaton (LtlToBuchi) written in the same forms as
/// a DFA. HOA: BuchiToHoa (transition-based `Inf(0)&...&Inf(n-1)`), bounded.
/// DOT: edges labelled `label {marks}`. JSON: `{"states", "initial",
/// "props", "alphabet": "full", "acceptance": "Inf(0)&Inf(1)",
/// "acceptance_sets", "obligations": [...], "transitions": [{"from", "to",
/// "label", "marks"}]}`.
[[nodiscard]] Result<std::string> BuchiToHoa(const BuchiAutomaton& automaton,
                                             const std::string& name,
                                             const ExportLimits& limits);
[[nodiscard]] Result<std::string> BuchiToDot(const BuchiAutomaton& automaton,
                                             const std::string& name,
                                             const ExportLimits& limits);
[[nodiscard]] Result<std::string> BuchiToJson(const BuchiAutomaton& automaton,
                                              const ExportLimits& limits);

/// The same automaton over `props` (a sorted superset of its propositions,
/// at most 64): cubes renumbered, the new propositions unconstrained.
[[nodiscard]] Result<BuchiAutomaton> WithProps(
    const BuchiAutomaton& automaton, const std::vector<std::string>& props);

}  // namespace selp::automata
