/// @file
/// Writes DFAs as HOA v1 (readable by Spot's autfilt), Graphviz DOT and
/// JSON. Edge labels are Boolean formulas over the alphabet's propositions.
#pragma once

#include <cstddef>
#include <limits>
#include <string>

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

}  // namespace selp::automata
