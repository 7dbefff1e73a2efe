/// @file
/// A thread-safe cache of minimal DFAs keyed by formula text and alphabet,
/// shared by the requests of a server: batch evaluations send the same
/// specification to several planners, and re-planning repeats it.
/// Least recently used entries are evicted beyond the capacity in entries or
/// in bytes (an automaton larger than the byte capacity is not kept). Failed
/// constructions (budget, deadline) are not cached.
#pragma once

#include <atomic>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>

#include "selp/automata/alphabet.h"
#include "selp/automata/dfa.h"
#include "selp/ltl/formula.h"

namespace selp::automata {

class DfaCache {
 public:
  explicit DfaCache(std::size_t capacity = 1024,
                    std::size_t max_bytes = std::size_t{256} << 20);

  /// The minimal DFA of `formula` over `alphabet`, built with LtlfToDfa
  /// under `budget` on a miss.
  [[nodiscard]] Result<std::shared_ptr<const Dfa>> Get(ltl::Formula formula,
                                                       const Alphabet& alphabet,
                                                       const Budget& budget);

  [[nodiscard]] std::uint64_t hits() const { return hits_.load(); }
  [[nodiscard]] std::uint64_t misses() const { return misses_.load(); }
  [[nodiscard]] std::size_t size() const;
  /// Approximate bytes held by the cached automata.
  [[nodiscard]] std::size_t bytes() const;

 private:
  struct Entry {
    std::string key;
    std::shared_ptr<const Dfa> dfa;
    std::size_t bytes;
  };
  const std::size_t capacity_;
  const std::size_t max_bytes_;
  std::size_t bytes_{0};
  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // most recently used first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  std::atomic<std::uint64_t> hits_{0}, misses_{0};
};

/// `cache->Get(...)` when there is a cache, else a fresh LtlfToDfa.
[[nodiscard]] Result<std::shared_ptr<const Dfa>> BuildDfa(
    DfaCache* cache, ltl::Formula formula, const Alphabet& alphabet,
    const Budget& budget);

}  // namespace selp::automata
