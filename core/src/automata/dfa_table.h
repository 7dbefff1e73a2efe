// Raw transition tables: what the translation works on between steps, so
// that intermediate automata skip the bookkeeping of a public Dfa.
#pragma once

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

/// Minimal equivalent table, canonically numbered, initial state 0.
[[nodiscard]] Result<DfaTable> MinimizeTable(const DfaTable& dfa,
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

}  // namespace selp::automata::internal
