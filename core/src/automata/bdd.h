// A small reduced ordered BDD package, private to automata/. One manager per
// construction (no global tables, so constructions in different threads
// never share state). Variables are numbered; smaller numbers are closer to
// the root. No complement edges: simple, and fast enough for the formula
// sizes of this project.
#pragma once

#include <cstdint>
#include <vector>

namespace selp::automata::internal {

using BddRef = std::uint32_t;
inline constexpr BddRef kBddFalse = 0;
inline constexpr BddRef kBddTrue = 1;

class BddManager {
 public:
  BddManager();

  BddRef Var(std::uint32_t v);
  BddRef Not(BddRef f) { return Ite(f, kBddFalse, kBddTrue); }
  BddRef And(BddRef f, BddRef g) { return Ite(f, g, kBddFalse); }
  BddRef Or(BddRef f, BddRef g) { return Ite(f, kBddTrue, g); }
  BddRef Xor(BddRef f, BddRef g) { return Ite(f, Not(g), g); }
  BddRef Equiv(BddRef f, BddRef g) { return Ite(f, g, Not(g)); }
  BddRef Ite(BddRef f, BddRef g, BddRef h);

  [[nodiscard]] bool IsTerminal(BddRef f) const { return f <= kBddTrue; }
  [[nodiscard]] std::uint32_t var(BddRef f) const { return nodes_[f].var; }
  [[nodiscard]] BddRef low(BddRef f) const { return nodes_[f].low; }
  [[nodiscard]] BddRef high(BddRef f) const { return nodes_[f].high; }
  [[nodiscard]] std::size_t num_nodes() const { return nodes_.size(); }

 private:
  struct Node {
    std::uint32_t var;
    BddRef low;
    BddRef high;
  };
  struct CacheEntry {
    BddRef f, g, h, result;
  };

  BddRef Make(std::uint32_t var, BddRef low, BddRef high);
  void GrowTable();
  BddRef Cofactor(BddRef f, std::uint32_t var, bool value) const {
    if (nodes_[f].var != var) return f;
    return value ? nodes_[f].high : nodes_[f].low;
  }

  std::vector<Node> nodes_;
  std::vector<BddRef> table_;      // open addressing over nodes_, 0 = empty
  std::vector<CacheEntry> cache_;  // lossy ITE cache
};

}  // namespace selp::automata::internal
