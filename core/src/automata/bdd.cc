#include "bdd.h"

#include <algorithm>
#include <limits>

namespace selp::automata::internal {
namespace {

constexpr std::uint32_t kTerminalVar =
    std::numeric_limits<std::uint32_t>::max();
// The ITE cache starts small (constructions are often tiny) and grows with
// the node table.
constexpr std::size_t kInitialCacheSize = std::size_t{1} << 8;
constexpr std::size_t kMaxCacheSize = std::size_t{1} << 18;

std::uint64_t HashTriple(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t h = a * 0x9e3779b97f4a7c15ULL;
  h ^= (b + 0x632be59bd9b4e019ULL) * 0xc2b2ae3d27d4eb4fULL;
  h ^= (c + 0x165667b19e3779f9ULL) * 0x85ebca77c2b2ae63ULL;
  return h ^ (h >> 29);
}

}  // namespace

BddManager::BddManager()
    : nodes_{{kTerminalVar, 0, 0}, {kTerminalVar, 1, 1}},
      table_(256, 0),
      cache_(kInitialCacheSize, CacheEntry{0, 0, 0, 0}) {}

BddRef BddManager::Var(std::uint32_t v) { return Make(v, kBddFalse, kBddTrue); }

void BddManager::GrowTable() {
  std::vector<BddRef> bigger(table_.size() * 2, 0);
  const std::size_t mask = bigger.size() - 1;
  for (BddRef r = 2; r < nodes_.size(); ++r) {
    const Node& n = nodes_[r];
    std::size_t i = HashTriple(n.var, n.low, n.high) & mask;
    while (bigger[i] != 0) i = (i + 1) & mask;
    bigger[i] = r;
  }
  table_.swap(bigger);
  if (cache_.size() < kMaxCacheSize && cache_.size() < table_.size()) {
    cache_.assign(table_.size(), CacheEntry{0, 0, 0, 0});
  }
}

BddRef BddManager::Make(std::uint32_t var, BddRef low, BddRef high) {
  if (low == high) return low;
  if (nodes_.size() * 2 >= table_.size()) GrowTable();
  const std::size_t mask = table_.size() - 1;
  std::size_t i = HashTriple(var, low, high) & mask;
  while (BddRef r = table_[i]) {
    const Node& n = nodes_[r];
    if (n.var == var && n.low == low && n.high == high) return r;
    i = (i + 1) & mask;
  }
  const BddRef r = static_cast<BddRef>(nodes_.size());
  nodes_.push_back({var, low, high});
  table_[i] = r;
  return r;
}

BddRef BddManager::Ite(BddRef f, BddRef g, BddRef h) {
  if (f == kBddTrue) return g;
  if (f == kBddFalse) return h;
  if (g == h) return g;
  if (g == kBddTrue && h == kBddFalse) return f;
  if (g == f) g = kBddTrue;
  if (h == f) h = kBddFalse;
  if (g == h) return g;

  const std::size_t slot_index = HashTriple(f, g, h) & (cache_.size() - 1);
  if (const CacheEntry& e = cache_[slot_index];
      e.f == f && e.g == g && e.h == h) {
    return e.result;
  }
  const std::uint32_t top =
      std::min({nodes_[f].var, nodes_[g].var, nodes_[h].var});
  const BddRef high = Ite(Cofactor(f, top, true), Cofactor(g, top, true),
                          Cofactor(h, top, true));
  const BddRef low = Ite(Cofactor(f, top, false), Cofactor(g, top, false),
                         Cofactor(h, top, false));
  const BddRef result = Make(top, low, high);
  // Recursion may have grown the cache: index it afresh.
  cache_[HashTriple(f, g, h) & (cache_.size() - 1)] = {f, g, h, result};
  return result;
}

}  // namespace selp::automata::internal
