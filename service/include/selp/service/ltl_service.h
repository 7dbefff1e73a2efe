/// @file
/// The LTL endpoints as JSON-in, JSON-out functions: `/equivalent`,
/// `/automaton`, and the CLI's `selp ltl parse|equiv|dfa|vote`. The daemon
/// and the CLI's --jsonl modes call these, so both speak the same bodies.
/// Errors carry JSON Pointers into the request.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "selp/automata/dfa.h"
#include "selp/automata/dfa_cache.h"
#include "selp/common/error.h"
#include "selp/draw/automaton_svg.h"
#include "selp/ltl/parser.h"
#include "selp/voting/equivalence_vote.h"

namespace selp::service {

struct LtlLimits {
  ltl::ParseOptions parse{};
  automata::Budget budget{};
  /// Most candidates one vote may have.
  std::size_t max_candidates{10000};
  /// Largest /automaton answer (JSON plus HOA or DOT text), checked while
  /// it is written: automata.response_budget_exceeded beyond.
  std::size_t max_response_bytes{std::size_t{64} << 20};
  /// Shared automata (/plan, /automaton); null: build every time.
  automata::DfaCache* cache{nullptr};
  /// Largest automaton /automaton draws (format svg).
  draw::DrawBudget draw{};
};

/// A request's `semantics`: "ltlf" (the default) or "ltl" (infinite
/// traces); anything else is voting.unknown_semantics at /semantics.
[[nodiscard]] Result<voting::Semantics> SemanticsFrom(
    const std::optional<std::string>& name);

/// "ltlf" or "ltl", as requests spell it.
std::string SemanticsName(voting::Semantics semantics);

/// {formula, syntax?: "auto"|"infix"|"prefix"} -> {formula, props}
[[nodiscard]] Result<nlohmann::json> LtlParse(const nlohmann::json& body,
                                              const LtlLimits& limits);

/// {a, b, semantics?: "ltlf"} -> {equivalent, witness, semantics}: the
/// witness is null when equivalent, else a shortest trace [[props]...]
/// accepted by exactly one (ltlf), or a lasso {prefix: [[props]...],
/// cycle: [[props]...]} (ltl: the cycle repeats forever).
[[nodiscard]] Result<nlohmann::json> LtlEquivalent(const nlohmann::json& body,
                                                   const LtlLimits& limits);

/// {formula, props?, alphabet?: "full"|"onehot",
///  format?: "json"|"hoa"|"dot"|"svg"|"stats", semantics?: "ltlf"|"ltl"}
/// -> {formula, semantics, states, initial, accepting, sink, props,
///     alphabet, transitions, hoa? | dot? | svg?}; an automaton over
/// limits.draw asked for as svg is automaton.too_large_to_draw. `stats`:
/// {formula, semantics, props, alphabet, stats: {states, edges,
/// transitions, accepting, acceptance_sets, props, letters, build_ms}}.
/// semantics "ltl": the generalised Büchi automaton (full alphabet; no svg)
/// {formula, semantics, states, initial, props, alphabet, acceptance,
///  acceptance_sets, obligations, transitions: [{from, to, label, marks}],
///  hoa? | dot?}.
[[nodiscard]] Result<nlohmann::json> LtlAutomaton(const nlohmann::json& body,
                                                  const LtlLimits& limits);

/// {candidates: [..], semantics?: "ltlf"} -> {formula, votes: [{formula,
/// count, members}], confidence, syntax_errors: [{index, candidate, reason,
/// detail, position?}], semantics}
[[nodiscard]] Result<nlohmann::json> LtlVote(const nlohmann::json& body,
                                             const LtlLimits& limits);

}  // namespace selp::service
