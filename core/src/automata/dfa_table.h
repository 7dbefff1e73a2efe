// Raw transition tables: what the translation works on between steps, so
// that intermediate automata skip the bookkeeping of a public Dfa.
#pragma once

#include <optional>
#include <vector>

#include "selp/automata/dfa.h"

namespace selp::automata::internal {

struct DfaTable {
  std::size_t letters{0};
  State initial{0};
  std::vector<bool> accepting;
  std::vector<State> delta;  // delta[s * letters + l]
  /// Every state reachable, numbered breadth-first from initial 0 with
  /// letters in order (what minimisation would produce before merging).
  bool canonical{false};

  [[nodiscard]] std::size_t num_states() const { return accepting.size(); }
  [[nodiscard]] State Step(State s, std::size_t l) const {
    return delta[s * letters + l];
  }
};

/// The reachable part of `dfa`, numbered canonically (initial state 0).
[[nodiscard]] DfaTable CanonicalTable(DfaTable dfa);

/// `narrow` (over letter classes) read over class_of.size() letters, letter
/// l moving as class class_of[l]. With classes numbered by their first
/// letter, breadth-first over all letters meets the states in the order it
/// does over the classes, so a canonical `narrow` stays canonical.
[[nodiscard]] DfaTable ExpandLetters(DfaTable narrow,
                                     const std::vector<std::size_t>& class_of);

/// Minimal equivalent table, canonically numbered, initial state 0.
[[nodiscard]] Result<DfaTable> MinimizeTable(DfaTable dfa,
                                             const Budget& budget);

/// Minimal table of the product (intersection or union) of the minimal
/// `parts`, all over the same letters. Tuples decided by one component (a
/// dead one in an intersection, a universal one in a union) are merged on
/// the fly. `independent` promises that the product is minimal without
/// minimisation (see IgnoresForeignLetters), which then is skipped.
[[nodiscard]] Result<DfaTable> ProductTable(std::vector<DfaTable> parts,
                                            bool conjunction, bool independent,
                                            const Budget& budget);

/// True if every letter in which none of the propositions in `props` holds
/// leaves every state of `dfa` where it is. For an intersection of minimal
/// DFAs over pairwise disjoint proposition sets that all ignore foreign
/// letters, the reachable product with one merged dead state is minimal:
/// two tuples differing in component i are told apart by a word of i's
/// letters (which the others ignore) followed by accepted words of the
/// other components' letters (which i ignores).
[[nodiscard]] bool IgnoresForeignLetters(const DfaTable& dfa,
                                         const std::vector<Letter>& letters,
                                         Letter props);

/// The number of states of the minimal intersection of `parts` (minimal
/// DFAs over pairwise disjoint proposition sets `props`, each ignoring
/// foreign letters), or nothing when this argument does not give it. If
/// every projection of a letter onto one part's propositions also occurs as
/// a letter holding no other part's propositions (true of full and one-hot
/// alphabets), one part moves while the others stay, so every tuple of
/// states is reachable; the tuples with a dead component merge into one
/// state, and the product is minimal (IgnoresForeignLetters). Cheap: no
/// tuple is built.
[[nodiscard]] std::optional<std::size_t> IndependentProductStates(
    const std::vector<DfaTable>& parts, const std::vector<Letter>& props,
    const std::vector<Letter>& letters);

/// For the intersection of `ignoring` (minimal DFAs over pairwise disjoint
/// proposition sets whose union is `ignoring_props`, each ignoring foreign
/// letters) with one more minimal DFA `other` over propositions `props`
/// disjoint from theirs, which may react to foreign letters: true if the
/// reachable product with one merged dead state is minimal by this
/// argument. Suppose that
///  (1) no letter holds propositions of both sides;
///  (2) letters without `props` all act alike on `other`, as "#" (they do
///      for any formula over `props`), and # keeps live states live and
///      does not change whether a live state accepts;
///  (3) every live state of `other` reaches acceptance by letters that
///      hold none of `ignoring_props` (which the others ignore);
///  (4) some letter without `props` keeps every live state of every
///      ignoring DFA live (a "safe" letter), or no such letters exist.
/// Two live tuples (x, r) and (x', r') with x != x' (the ignoring part)
/// are told apart by a word u of the ignoring side's letters that separates
/// x and x' (the ignoring product is minimal), followed by a word of
/// `other`'s own letters that makes r.u accept (1-3). With x = x' and
/// r != r', a word w separating r and r' in `other` (# spelt with the safe
/// letter, so x stays live), followed by a word of the ignoring side's
/// letters that completes x, separates them: those letters act as # on
/// `other`, which by (2) keeps both verdicts.
[[nodiscard]] bool ProductStaysMinimal(const DfaTable& other, Letter props,
                                       const std::vector<DfaTable>& ignoring,
                                       Letter ignoring_props,
                                       const std::vector<Letter>& letters);

}  // namespace selp::automata::internal
