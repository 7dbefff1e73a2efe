#include "selp/automata/dfa_cache.h"

#include "selp/automata/ltlf_to_dfa.h"
#include "selp/ltl/printer.h"

namespace selp::automata {
namespace {

// The printed formula determines it (parse(print(f)) == f); the alphabet
// is its kind, propositions and letters.
std::string Key(ltl::Formula formula, const Alphabet& alphabet) {
  std::string key = ltl::ToString(formula);
  key += '\0';
  key += alphabet.kind_name();
  for (const std::string& p : alphabet.props()) {
    key += '\0';
    key += p;
  }
  if (alphabet.kind() == AlphabetKind::kExplicit) {
    for (const Letter& letter : alphabet.letters()) {
      key += '\1';
      for (const std::string& name : alphabet.Names(letter)) {
        key += name;
        key += ',';
      }
    }
  }
  return key;
}

// What an entry holds: the transition table, per-state data, the
// alphabet's letters and the key.
std::size_t EntryBytes(const Dfa& dfa, const std::string& key) {
  return dfa.table().size() * sizeof(State) +
         dfa.num_states() * (sizeof(int) + 1) +
         dfa.num_letters() * sizeof(Letter) + 2 * key.size() + 256;
}

}  // namespace

DfaCache::DfaCache(std::size_t capacity, std::size_t max_bytes)
    : capacity_(capacity), max_bytes_(max_bytes) {}

std::size_t DfaCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lru_.size();
}

std::size_t DfaCache::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

Result<std::shared_ptr<const Dfa>> DfaCache::Get(ltl::Formula formula,
                                                 const Alphabet& alphabet,
                                                 const Budget& budget) {
  std::string key = Key(formula, alphabet);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = index_.find(key); it != index_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second);
      ++hits_;
      return it->second->dfa;
    }
  }
  ++misses_;
  // Built outside the lock: a slow construction must not stall the others.
  // Two requests missing at once both build; the second insert wins.
  auto built = LtlfToDfa(formula, alphabet, budget);
  if (!built) return Unexpected(built.error());
  auto dfa = std::make_shared<const Dfa>(std::move(*built));
  const std::size_t bytes = EntryBytes(*dfa, key);
  if (capacity_ == 0 || bytes > max_bytes_) return dfa;
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = index_.find(key); it != index_.end()) {
    bytes_ -= it->second->bytes;
    lru_.erase(it->second);
    index_.erase(it);
  }
  lru_.push_front({key, dfa, bytes});
  bytes_ += bytes;
  index_.emplace(std::move(key), lru_.begin());
  while (lru_.size() > capacity_ || bytes_ > max_bytes_) {
    bytes_ -= lru_.back().bytes;
    index_.erase(lru_.back().key);
    lru_.pop_back();
  }
  return dfa;
}

Result<std::shared_ptr<const Dfa>> BuildDfa(DfaCache* cache,
                                            ltl::Formula formula,
                                            const Alphabet& alphabet,
                                            const Budget& budget) {
  if (cache != nullptr) return cache->Get(formula, alphabet, budget);
  auto built = LtlfToDfa(formula, alphabet, budget);
  if (!built) return Unexpected(built.error());
  return std::make_shared<const Dfa>(std::move(*built));
}

}  // namespace selp::automata
