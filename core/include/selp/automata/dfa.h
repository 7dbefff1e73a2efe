/// @file
/// Deterministic finite automata over an explicit Alphabet, stored as a
/// dense transition table (states 0..n-1, letters 0..k-1). The LTLf
/// translation (ltlf_to_dfa.h) produces minimal, complete DFAs whose states
/// are numbered canonically (breadth-first from the initial state, letters
/// in alphabet order), so two equivalent formulas give identical tables.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "selp/automata/alphabet.h"
#include "selp/common/error.h"
#include "selp/common/stop_token.h"

namespace selp::automata {

using State = std::uint32_t;

/// Limits for every automaton construction.
struct Budget {
  /// Most states any intermediate or final automaton may have.
  std::size_t max_states{1'000'000};
  /// Most bytes of one transition table (states x letters x 4): a full
  /// alphabet over n propositions has 2^n letters, so the state limit alone
  /// does not bound memory.
  std::size_t max_table_bytes{std::size_t{128} << 20};
  /// Deadline / cancellation, polled during construction.
  StopToken stop{};

  /// The most states a table over `letters` letters may have under both
  /// limits.
  [[nodiscard]] std::size_t StateLimit(std::size_t letters) const;
};

/// automata.budget_exceeded for a table over `letters` letters that would
/// outgrow `budget.StateLimit(letters)` states.
[[nodiscard]] Error BudgetError(const Budget& budget, std::size_t letters);

/// Thread safety: immutable after construction; safe to share.
class Dfa {
 public:
  Dfa() = default;
  /// `delta[s * alphabet.size() + l]` is the successor of s on letter l.
  Dfa(Alphabet alphabet, State initial, std::vector<bool> accepting,
      std::vector<State> delta);

  [[nodiscard]] const Alphabet& alphabet() const { return alphabet_; }
  [[nodiscard]] std::size_t num_states() const { return accepting_.size(); }
  [[nodiscard]] std::size_t num_letters() const { return alphabet_.size(); }
  [[nodiscard]] State initial() const { return initial_; }
  [[nodiscard]] bool IsAccepting(State s) const { return accepting_[s]; }
  [[nodiscard]] State Step(State s, std::size_t letter) const {
    return delta_[s * alphabet_.size() + letter];
  }
  /// True if an accepting state is reachable from `s` (including s itself).
  [[nodiscard]] bool IsLive(State s) const { return distance_[s] >= 0; }
  /// Fewest letters from `s` to an accepting state, or -1 when dead.
  [[nodiscard]] int DistanceToAccepting(State s) const { return distance_[s]; }
  /// The rejecting sink (a dead state), if the automaton has one.
  [[nodiscard]] std::optional<State> sink() const;
  /// Accepts `word` (letter indices)? The empty word is never accepted
  /// (LTLf traces are non-empty), whatever the initial state says.
  [[nodiscard]] bool Accepts(const std::vector<std::size_t>& word) const;
  /// Number of (state, letter) pairs whose successor is not the sink.
  [[nodiscard]] std::size_t num_transitions() const;
  [[nodiscard]] const std::vector<State>& table() const { return delta_; }
  [[nodiscard]] const std::vector<bool>& accepting() const {
    return accepting_;
  }

 private:
  Alphabet alphabet_;
  State initial_{0};
  std::vector<bool> accepting_;
  std::vector<State> delta_;
  std::vector<int> distance_;
};

/// The minimal DFA of the same language, with states in canonical
/// breadth-first order. Unreachable states are dropped.
[[nodiscard]] Result<Dfa> Minimize(const Dfa& dfa, const Budget& budget = {});

/// The product automaton accepting the intersection (`conjunction` true) or
/// union of both languages, restricted to reachable states, minimised.
/// Both must be over the same alphabet.
[[nodiscard]] Result<Dfa> Product(const Dfa& a, const Dfa& b, bool conjunction,
                                  const Budget& budget = {});

}  // namespace selp::automata
