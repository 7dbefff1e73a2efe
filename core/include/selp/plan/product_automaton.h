/// @file
/// The on-the-fly product of a specification's components: one minimal
/// one-hot DFA per top-level conjunct (or a single component, the whole
/// minimal DFA), stepped together. A product state is a tuple of component
/// states, numbered in discovery order; successors are computed when first
/// asked for, so a planner never builds more of the product than it visits.
///
/// What is exact without building the product: a state accepts when every
/// component accepts, and is dead when some component is dead. Liveness in
/// between needs a search (PlanningProblem::LiveGivenDomain); with a single
/// component, MaybeLive is exact.
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "selp/automata/dfa.h"

namespace selp::plan {

/// Thread safety: not thread-safe (it grows as it is queried).
class ProductAutomaton {
 public:
  using Component = std::shared_ptr<const automata::Dfa>;

  /// `components` share one alphabet (non-empty list). `mentioned[i]` are
  /// the letters component i tells apart; every other letter must move it
  /// like the others do (the letters of actions its formula does not name).
  /// An empty `mentioned` list means: all letters.
  ProductAutomaton(std::vector<Component> components,
                   std::vector<std::vector<int>> mentioned);

  [[nodiscard]] automata::State initial() const { return 0; }
  [[nodiscard]] std::size_t num_letters() const { return num_letters_; }
  [[nodiscard]] std::size_t num_components() const {
    return components_.size();
  }
  [[nodiscard]] const automata::Dfa& component(std::size_t i) const {
    return *components_[i];
  }
  /// Product states discovered and transitions computed so far.
  [[nodiscard]] std::size_t num_states() const { return info_.size(); }
  [[nodiscard]] std::size_t num_transitions() const { return transitions_; }

  [[nodiscard]] automata::State Step(automata::State s, int letter);
  /// Every component accepts.
  [[nodiscard]] bool IsAccepting(automata::State s) const {
    return info_[s].accepting;
  }
  /// No component is dead (exact for a single component).
  [[nodiscard]] bool MaybeLive(automata::State s) const {
    return info_[s].max_distance >= 0;
  }
  /// A lower bound on the letters to acceptance (the farthest component),
  /// -1 when dead; exact for a single component.
  [[nodiscard]] int DistanceLowerBound(automata::State s) const {
    return info_[s].max_distance;
  }
  /// The state of component `i` in `s`.
  [[nodiscard]] automata::State ComponentState(automata::State s,
                                               std::size_t i) const {
    return tuples_[s * components_.size() + i];
  }

  /// Per letter, how promising it is for reaching acceptance from `s`:
  /// the total distance of the components to acceptance after the step
  /// (lower is better), or -1 when the letter kills a component. Costs one
  /// pass over the components and their mentioned letters, not a step per
  /// letter.
  void LetterScores(automata::State s, std::vector<int>& scores) const;

  /// Whether every component can still reach acceptance on the letters in
  /// `available` alone (bit a: letter a may occur; letters from 64 on always
  /// may), each as often as it likes: false proves `s` dead for plans drawn
  /// from those letters. Memoised per component and (state, which of its
  /// letters are available); components that tell more than
  /// kMaxRestrictedLetters letters apart are not checked.
  [[nodiscard]] bool CanFinishWith(automata::State s, std::uint64_t available);
  static constexpr std::size_t kMaxRestrictedLetters = 31;

 private:
  struct Info {
    bool accepting;
    int max_distance;  // -1: some component is dead
  };
  // The state numbered for the tuple in scratch_, added if new.
  [[nodiscard]] automata::State Intern();
  [[nodiscard]] std::uint64_t TupleHash(const automata::State* t) const;

  std::vector<Component> components_;
  std::size_t num_letters_;
  // Per component: a letter it does not mention (or -1), and per letter the
  // components that mention it.
  std::vector<int> default_letter_;
  std::vector<std::vector<std::uint32_t>> mentioned_by_;
  std::vector<automata::State> tuples_;  // num_states x components, flat
  std::vector<Info> info_;
  std::vector<std::uint64_t> hashes_;  // per state, of its tuple
  // Open addressing over state numbers (kNone: empty), load at most 1/2.
  std::vector<automata::State> slots_;
  std::vector<automata::State> scratch_;       // a tuple
  mutable std::vector<int> default_distance_;  // LetterScores' per component
  std::vector<automata::State> successors_;    // num_states x letters, flat
  // CanFinishWith: per component, its mentioned letters (all when it
  // mentions every letter) and its answers, keyed by state, which of them
  // and whether another letter are available.
  struct Restriction {
    std::vector<int> letters;
    std::uint64_t letter_bits{0};  // of `letters` below 64
    bool others_from_64{false};    // an unmentioned letter >= 64 exists
    std::unordered_map<std::uint64_t, bool> finishes;
  };
  std::vector<Restriction> restrictions_;
  std::size_t transitions_{0};
};

}  // namespace selp::plan
