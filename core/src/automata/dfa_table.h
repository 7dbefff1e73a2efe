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

  [[nodiscard]] std::size_t num_states() const { return accepting.size(); }
  [[nodiscard]] State Step(State s, std::size_t l) const {
    return delta[s * letters + l];
  }
};

/// Minimal equivalent table, canonically numbered, initial state 0.
[[nodiscard]] Result<DfaTable> MinimizeTable(const DfaTable& dfa,
                                             const Budget& budget);

/// Minimal table of the product (intersection or union) of `parts`, all
/// over the same letters. States where every accepting continuation is
/// impossible are merged on the fly, before minimisation.
[[nodiscard]] Result<DfaTable> ProductTable(std::vector<DfaTable> parts,
                                            bool conjunction,
                                            const Budget& budget);

}  // namespace selp::automata::internal
