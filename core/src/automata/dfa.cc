#include "selp/automata/dfa.h"

#include <algorithm>
#include <deque>
#include <memory>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "selp/common/check.h"

#include "dfa_table.h"

namespace selp::automata {
namespace {

using internal::DfaTable;

tl::unexpected<Error> OverBudget(const Budget& budget, std::size_t letters) {
  return Unexpected(BudgetError(budget, letters));
}

// Renumbers the states reachable from `initial` breadth-first, letters in
// order: the canonical numbering that makes minimal DFAs comparable.
DfaTable Canonical(std::size_t k, State initial,
                   const std::vector<bool>& accepting,
                   const std::vector<State>& delta) {
  constexpr State kUnseen = ~State{0};
  std::vector<State> number(accepting.size(), kUnseen);
  std::vector<State> order{initial};
  number[initial] = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (std::size_t l = 0; l < k; ++l) {
      const State t = delta[order[i] * k + l];
      if (number[t] == kUnseen) {
        number[t] = static_cast<State>(order.size());
        order.push_back(t);
      }
    }
  }
  DfaTable out;
  out.letters = k;
  out.canonical = true;
  out.accepting.resize(order.size());
  out.delta.resize(order.size() * k);
  for (std::size_t i = 0; i < order.size(); ++i) {
    out.accepting[i] = accepting[order[i]];
    for (std::size_t l = 0; l < k; ++l) {
      out.delta[i * k + l] = number[delta[order[i] * k + l]];
    }
  }
  return out;
}

}  // namespace

Dfa::Dfa(Alphabet alphabet, State initial, std::vector<bool> accepting,
         std::vector<State> delta)
    : alphabet_(std::move(alphabet)),
      initial_(initial),
      accepting_(std::move(accepting)),
      delta_(std::move(delta)) {
  const std::size_t n = accepting_.size(), k = alphabet_.size();
  SELP_THROW_UNLESS(delta_.size() == n * k, delta_.size(), n, k);
  SELP_THROW_UNLESS(n == 0 || initial_ < n, initial_, n);
  // Distances to acceptance by a backward breadth-first search.
  // Predecessors of t in preds[offset[t] .. offset[t + 1]) (counts, then
  // ends, then starts as each slot is filled from its end).
  std::vector<std::uint32_t> offset(n + 1, 0);
  for (State t : delta_) ++offset[t];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  auto preds = std::make_unique_for_overwrite<State[]>(delta_.size());
  for (std::size_t i = delta_.size(); i-- > 0;) {
    preds[--offset[delta_[i]]] = static_cast<State>(i / (k == 0 ? 1 : k));
  }
  distance_.assign(n, -1);
  std::deque<State> queue;
  for (State s = 0; s < n; ++s) {
    if (accepting_[s]) {
      distance_[s] = 0;
      queue.push_back(s);
    }
  }
  while (!queue.empty()) {
    const State t = queue.front();
    queue.pop_front();
    for (std::uint32_t i = offset[t]; i < offset[t + 1]; ++i) {
      if (distance_[preds[i]] < 0) {
        distance_[preds[i]] = distance_[t] + 1;
        queue.push_back(preds[i]);
      }
    }
  }
}

std::optional<State> Dfa::sink() const {
  for (State s = 0; s < num_states(); ++s) {
    if (distance_[s] < 0) return s;  // minimal DFAs have at most one
  }
  return std::nullopt;
}

bool Dfa::Accepts(const std::vector<std::size_t>& word) const {
  if (word.empty() || num_states() == 0) return false;
  State s = initial_;
  for (std::size_t l : word) s = Step(s, l);
  return IsAccepting(s);
}

std::size_t Dfa::num_transitions() const {
  std::size_t count = 0;
  for (State t : delta_) count += distance_[t] >= 0 ? 1 : 0;
  return count;
}

namespace internal {

DfaTable CanonicalTable(DfaTable dfa) {
  return Canonical(dfa.letters, dfa.initial, dfa.accepting, dfa.delta);
}

DfaTable ExpandLetters(DfaTable narrow,
                       const std::vector<std::size_t>& class_of) {
  const std::size_t k = class_of.size();
  DfaTable wide;
  wide.letters = k;
  wide.initial = narrow.initial;
  wide.accepting = std::move(narrow.accepting);
  wide.delta.resize(wide.accepting.size() * k);
  for (std::size_t s = 0; s < wide.accepting.size(); ++s) {
    for (std::size_t l = 0; l < k; ++l) {
      wide.delta[s * k + l] = narrow.Step(static_cast<State>(s), class_of[l]);
    }
  }
  wide.canonical = narrow.canonical;
  return wide.canonical ? wide : CanonicalTable(std::move(wide));
}

Result<DfaTable> MinimizeTable(DfaTable dfa, const Budget& budget) {
  const std::size_t k = dfa.letters;
  if (dfa.num_states() == 0) return dfa;

  // Reachable part, numbered breadth-first (unless it already is).
  DfaTable input = dfa.canonical
                       ? std::move(dfa)
                       : Canonical(k, dfa.initial, dfa.accepting, dfa.delta);
  const std::size_t n = input.num_states();
  const std::vector<State>& delta = input.delta;
  const std::vector<bool>& accepting = input.accepting;

  // Sources of the transitions into t on letter a, in
  // in_src[in_off[t * k + a] .. in_off[t * k + a + 1]).
  // (Counts, then ends, then starts as each slot is filled from its end.)
  std::vector<std::uint32_t> in_off(n * k + 1, 0);
  for (std::size_t i = 0; i < n * k; ++i) ++in_off[delta[i] * k + i % k];
  std::partial_sum(in_off.begin(), in_off.end(), in_off.begin());
  auto in_src = std::make_unique_for_overwrite<State[]>(n * k);
  for (std::size_t i = n * k; i-- > 0;) {
    in_src[--in_off[delta[i] * k + i % k]] = static_cast<State>(i / k);
  }

  // Hopcroft's partition refinement with whole blocks as splitters (all
  // letters at once, as in Valmari & Lehtinen's variant), so letters
  // without predecessors cost nothing. Blocks are contiguous ranges of
  // `elems`; the marked part of a block is a prefix of its range.
  std::vector<State> elems(n), loc(n), block(n);
  std::vector<std::uint32_t> first, end, marked;
  {
    std::size_t front = 0, back = n;
    for (State s = 0; s < n; ++s) {
      const std::size_t pos = accepting[s] ? front++ : --back;
      elems[pos] = s;
    }
    auto add_block = [&](std::size_t b, std::size_t e) {
      const auto id = static_cast<std::uint32_t>(first.size());
      first.push_back(static_cast<std::uint32_t>(b));
      end.push_back(static_cast<std::uint32_t>(e));
      marked.push_back(0);
      for (std::size_t i = b; i < e; ++i) block[elems[i]] = id;
    };
    if (front > 0) add_block(0, front);
    if (front < n) add_block(front, n);
    for (std::size_t i = 0; i < n; ++i) loc[elems[i]] = static_cast<State>(i);
  }
  std::vector<std::uint32_t> work;
  if (first.size() == 2) {
    work.push_back((end[0] - first[0]) <= (end[1] - first[1]) ? 0 : 1);
  }
  std::vector<std::uint32_t> touched;
  std::vector<State> splitter;
  StopPoller poller(budget.stop, 256);
  while (!work.empty()) {
    if (poller.Tick()) return Unexpected(budget.stop.StopError("automata"));
    const std::uint32_t c = work.back();
    work.pop_back();
    // The splitter's states, copied: splitting may reorder its range.
    splitter.assign(elems.begin() + first[c], elems.begin() + end[c]);
    for (std::size_t a = 0; a < k; ++a) {
      touched.clear();
      for (const State t : splitter) {
        for (std::uint32_t e = in_off[t * k + a]; e < in_off[t * k + a + 1];
             ++e) {
          const State s = in_src[e];
          const std::uint32_t b = block[s];
          const std::uint32_t boundary = first[b] + marked[b];
          if (loc[s] < boundary) continue;  // already marked
          if (marked[b] == 0) touched.push_back(b);
          const State other = elems[boundary];
          std::swap(elems[loc[s]], elems[boundary]);
          loc[other] = loc[s];
          loc[s] = boundary;
          ++marked[b];
        }
      }
      for (std::uint32_t b : touched) {
        const std::uint32_t m = marked[b];
        marked[b] = 0;
        const std::uint32_t size = end[b] - first[b];
        if (m == size) continue;
        // The smaller part becomes the new block and a splitter: if b was
        // waiting it still is, and Hopcroft needs only the smaller half.
        const auto fresh = static_cast<std::uint32_t>(first.size());
        if (m <= size - m) {
          first.push_back(first[b]);
          end.push_back(first[b] + m);
          first[b] += m;
        } else {
          first.push_back(first[b] + m);
          end.push_back(end[b]);
          end[b] = first[b] + m;
        }
        marked.push_back(0);
        for (std::uint32_t i = first[fresh]; i < end[fresh]; ++i) {
          block[elems[i]] = fresh;
        }
        work.push_back(fresh);
      }
    }
  }

  // Quotient automaton, then canonical numbering. No block was split: the
  // input is minimal already (and canonically numbered).
  const std::size_t blocks = first.size();
  if (blocks == n) {
    if (n > budget.StateLimit(k)) return OverBudget(budget, k);
    return input;
  }
  if (blocks > budget.StateLimit(k)) return OverBudget(budget, k);
  std::vector<bool> q_accepting(blocks);
  std::vector<State> q_delta(blocks * k);
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const State rep = elems[first[b]];
    q_accepting[b] = accepting[rep];
    for (std::size_t a = 0; a < k; ++a) {
      q_delta[b * k + a] = block[delta[rep * k + a]];
    }
  }
  return Canonical(k, block[0], q_accepting, q_delta);
}

namespace {

int BitsFor(std::size_t states) {
  int bits = 0;
  while ((std::size_t{1} << bits) < states) ++bits;
  return bits;
}

// A state of a minimal table that every letter leaves in place and whose
// acceptance is `accepting` (dead: false, universal: true); at most one.
std::optional<State> SinkState(const DfaTable& dfa, bool accepting) {
  for (State s = 0; s < dfa.num_states(); ++s) {
    if (dfa.accepting[s] != accepting) continue;
    bool stays = true;
    for (std::size_t l = 0; l < dfa.letters && stays; ++l) {
      stays = dfa.Step(s, l) == s;
    }
    if (stays) return s;
  }
  return std::nullopt;
}

// The letters as `dfa` sees them: letters whose columns (successors of
// every state) agree share a class, numbered by first letter. Returns the
// class of each letter and the first letter of each class. Columns are
// told apart by a hash and then compared in full: a collision gives
// nothing.
std::optional<std::pair<std::vector<std::uint32_t>, std::vector<std::size_t>>>
LetterClasses(const DfaTable& dfa) {
  const std::size_t k = dfa.letters;
  std::vector<std::uint64_t> hash(k, 0xcbf29ce484222325ULL);
  for (State s = 0; s < dfa.num_states(); ++s) {
    const State* row = &dfa.delta[s * k];
    for (std::size_t l = 0; l < k; ++l) {
      hash[l] = (hash[l] ^ row[l]) * 0x100000001b3ULL;
    }
  }
  std::unordered_map<std::uint64_t, std::uint32_t> class_of_hash;
  std::vector<std::uint32_t> letter_class(k);
  std::vector<std::size_t> first;
  std::vector<std::size_t> rep_of(k);
  for (std::size_t l = 0; l < k; ++l) {
    auto [it, fresh] = class_of_hash.try_emplace(
        hash[l], static_cast<std::uint32_t>(first.size()));
    if (fresh) first.push_back(l);
    letter_class[l] = it->second;
    rep_of[l] = first[it->second];
  }
  // Row by row, as the table is laid out.
  for (State s = 0; s < dfa.num_states(); ++s) {
    const State* row = &dfa.delta[s * k];
    for (std::size_t l = 0; l < k; ++l) {
      if (row[l] != row[rep_of[l]]) return std::nullopt;
    }
  }
  return std::pair{std::move(letter_class), std::move(first)};
}

// The number of states PackedProduct reaches (tuples decided by a
// component merged into one), counted without building its table, or
// nothing when that is not cheap. It is when every combination of the
// parts' letter classes is some letter (as over a full alphabet of
// propositions split among the parts): a tuple's successors are then all
// combinations of its components' successors, so a state of the product
// costs the product of its components' distinct successors (4^8 for 8
// parts over two propositions each) instead of every letter (2^16). The
// count stops just past `limit`.
std::optional<std::size_t> CountProductStates(
    const std::vector<DfaTable>& parts, const std::vector<int>& shift,
    const std::vector<State>& decisive, std::uint64_t start, bool start_decided,
    std::size_t limit, StopPoller& poller) {
  const std::size_t m = parts.size(), k = parts.front().letters;
  if (k == 0) return std::nullopt;  // no successors to combine
  // Successors of each state of each part, distinct.
  std::vector<std::vector<std::vector<State>>> successors(m);
  std::unordered_set<std::uint64_t> combinations;
  std::vector<std::uint64_t> combination(k, 0);
  std::size_t expected = 1;
  int bits = 0;
  for (std::size_t i = 0; i < m; ++i) {
    auto classes = LetterClasses(parts[i]);
    if (!classes) return std::nullopt;
    const auto& [letter_class, representative] = *classes;
    expected *= representative.size();
    if (expected > k) return std::nullopt;
    const int class_bits = BitsFor(representative.size() + 1);
    for (std::size_t l = 0; l < k; ++l) {
      combination[l] |= std::uint64_t{letter_class[l]} << bits;
    }
    bits += class_bits;
    if (bits > 64) return std::nullopt;
    successors[i].resize(parts[i].num_states());
    for (State s = 0; s < parts[i].num_states(); ++s) {
      auto& next = successors[i][s];
      for (std::size_t l : representative) next.push_back(parts[i].Step(s, l));
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
    }
  }
  combinations.insert(combination.begin(), combination.end());
  if (combinations.size() != expected) return std::nullopt;  // not a product

  std::unordered_set<std::uint64_t> seen;
  std::vector<std::uint64_t> queue;
  bool decided_seen = start_decided;
  if (!start_decided) {
    seen.insert(start);
    queue.push_back(start);
  }
  auto count = [&] { return seen.size() + (decided_seen ? 1 : 0); };
  std::vector<const std::vector<State>*> options(m);
  std::vector<std::size_t> pick(m);
  for (std::size_t q = 0; q < queue.size() && count() <= limit; ++q) {
    if (poller.Tick()) return std::nullopt;  // the caller reports the stop
    for (std::size_t i = 0; i < m; ++i) {
      const State s =
          (queue[q] >> shift[i]) &
          ((std::uint64_t{1} << BitsFor(parts[i].num_states())) - 1);
      options[i] = &successors[i][s];
      pick[i] = 0;
    }
    // Every combination of the components' successors (an odometer).
    while (count() <= limit) {
      std::uint64_t next = 0;
      bool is_decided = false;
      for (std::size_t i = 0; i < m; ++i) {
        const State t = (*options[i])[pick[i]];
        is_decided = is_decided || t == decisive[i];
        next |= std::uint64_t{t} << shift[i];
      }
      if (is_decided) {
        decided_seen = true;
      } else if (seen.insert(next).second) {
        queue.push_back(next);
      }
      std::size_t i = 0;
      while (i < m && ++pick[i] == options[i]->size()) pick[i++] = 0;
      if (i == m) break;
    }
  }
  return count();
}

// The product of parts whose state numbers pack into one 64-bit key.
Result<DfaTable> PackedProduct(const std::vector<DfaTable>& parts,
                               bool conjunction, bool minimize,
                               const Budget& budget) {
  const std::size_t m = parts.size(), k = parts.front().letters;
  std::vector<int> shift(m);
  std::vector<std::uint64_t> mask(m);
  int bits = 0;
  for (std::size_t i = 0; i < m; ++i) {
    shift[i] = bits;
    mask[i] = (std::uint64_t{1} << BitsFor(parts[i].num_states())) - 1;
    bits += BitsFor(parts[i].num_states());
  }
  // A component in a dead state (intersection) or a universal one (union)
  // decides the whole tuple: such tuples collapse into one state. Minimal
  // parts have at most one such state each.
  constexpr State kNone = ~State{0};
  std::vector<State> decisive(m, kNone);
  for (std::size_t i = 0; i < m; ++i) {
    decisive[i] = SinkState(parts[i], !conjunction).value_or(kNone);
  }

  std::uint64_t start = 0;
  bool start_decided = false;
  for (std::size_t i = 0; i < m; ++i) {
    start |= std::uint64_t{parts[i].initial} << shift[i];
    start_decided = start_decided || parts[i].initial == decisive[i];
  }
  StopPoller poller(budget.stop, 64);
  const std::size_t state_limit = budget.StateLimit(k);
  {
    // Over budget for sure if every tuple were reached? Then count the
    // tuples that are, cheaply where possible, before a table row of k
    // letters is filled: the same verdict as building it, without
    // allocating up to the budget first.
    std::size_t tuples = 1;
    for (const DfaTable& p : parts) {
      tuples = tuples > state_limit ? tuples : tuples * p.num_states();
    }
    if (tuples > state_limit) {
      const std::optional<std::size_t> reached = CountProductStates(
          parts, shift, decisive, start, start_decided, state_limit, poller);
      if (reached && *reached > state_limit) return OverBudget(budget, k);
    }
  }

  // Key -> state: a direct table when the packed keys are short, else
  // open addressing.
  constexpr int kDirectBits = 20;  // a 4 MiB table at most
  std::vector<State> direct(bits <= kDirectBits ? std::size_t{1} << bits : 0,
                            kNone);
  std::vector<std::pair<std::uint64_t, State>> slots(direct.empty() ? 1024 : 0,
                                                     {0, kNone});
  std::vector<std::uint64_t> keys;
  DfaTable out;
  out.letters = k;
  {
    std::size_t tuples = 1;
    for (const DfaTable& p : parts) {
      tuples = std::min<std::size_t>(tuples * p.num_states(), 1 << 22);
    }
    const std::size_t expected = std::min(tuples, budget.StateLimit(k));
    keys.reserve(expected);
    out.accepting.reserve(expected);
    out.delta.reserve(expected * k);
  }
  State decided = kNone;
  auto find_slot = [&](std::vector<std::pair<std::uint64_t, State>>& table,
                       std::uint64_t key) -> std::pair<std::uint64_t, State>& {
    std::size_t j = (key * 0x9e3779b97f4a7c15ULL >> 20) & (table.size() - 1);
    while (table[j].second != kNone && table[j].first != key) {
      j = (j + 1) & (table.size() - 1);
    }
    return table[j];
  };
  auto slot_of = [&](std::uint64_t key) -> State* {
    if (!direct.empty()) return &direct[key];
    if (keys.size() * 2 >= slots.size()) {
      std::vector<std::pair<std::uint64_t, State>> bigger(slots.size() * 2,
                                                          {0, kNone});
      for (const auto& entry : slots) {
        if (entry.second != kNone) find_slot(bigger, entry.first) = entry;
      }
      slots.swap(bigger);
    }
    auto& entry = find_slot(slots, key);
    entry.first = key;
    return &entry.second;
  };
  auto intern = [&](std::uint64_t key, bool is_decided) -> State {
    if (is_decided && decided != kNone) return decided;
    State* slot = slot_of(key);
    if (*slot != kNone) return *slot;
    *slot = static_cast<State>(keys.size());
    keys.push_back(key);
    bool acc = conjunction;
    for (std::size_t i = 0; i < m; ++i) {
      const bool a = parts[i].accepting[(key >> shift[i]) & mask[i]];
      acc = conjunction ? (acc && a) : (acc || a);
    }
    out.accepting.push_back(acc);
    if (is_decided) decided = *slot;
    return *slot;
  };

  intern(start, start_decided);
  std::vector<const State*> rows(m);
  for (State t = 0; t < keys.size(); ++t) {
    if (keys.size() > state_limit) return OverBudget(budget, k);
    if (poller.Tick()) return Unexpected(budget.stop.StopError("automata"));
    const std::uint64_t key = keys[t];
    for (std::size_t i = 0; i < m; ++i) {
      rows[i] = &parts[i].delta[((key >> shift[i]) & mask[i]) * k];
    }
    for (std::size_t l = 0; l < k; ++l) {
      std::uint64_t next = 0;
      bool is_decided = false;
      for (std::size_t i = 0; i < m; ++i) {
        const State s = rows[i][l];
        is_decided = is_decided || s == decisive[i];
        next |= std::uint64_t{s} << shift[i];
      }
      out.delta.push_back(intern(next, is_decided));
    }
  }
  out.canonical = true;  // discovered breadth-first, letters in order
  if (!minimize) return out;
  return MinimizeTable(std::move(out), budget);
}

// `result`, with a budget error restated for `budget` over `letters` letters
// (a construction over fewer letters was bounded by the same states).
Result<DfaTable> WithBudgetOf(Result<DfaTable> result, const Budget& budget,
                              std::size_t letters) {
  if (!result && result.error().reason == "automata.budget_exceeded") {
    return OverBudget(budget, letters);
  }
  return result;
}

// PackedProduct over the letters as the parts together see them (the
// combinations of their LetterClasses that occur), read back over every
// letter: a product of two conjuncts over two propositions each steps 16
// letters, not the 2^16 of a full alphabet over 16 propositions, and so
// does its minimisation.
Result<DfaTable> ClassProduct(const std::vector<DfaTable>& parts,
                              bool conjunction, bool minimize,
                              const Budget& budget) {
  const std::size_t k = parts.front().letters;
  std::vector<std::uint64_t> key(k, 0);
  int bits = 0;
  for (const DfaTable& part : parts) {
    auto classes = LetterClasses(part);
    const int class_bits = classes ? BitsFor(classes->second.size() + 1) : 65;
    if (bits + class_bits > 64) {
      return PackedProduct(parts, conjunction, minimize, budget);
    }
    for (std::size_t l = 0; l < k; ++l) {
      key[l] |= std::uint64_t{classes->first[l]} << bits;
    }
    bits += class_bits;
  }
  std::unordered_map<std::uint64_t, std::size_t> joint;
  std::vector<std::size_t> joint_of(k);
  std::vector<std::size_t> representative;
  for (std::size_t l = 0; l < k; ++l) {
    auto [it, fresh] = joint.try_emplace(key[l], representative.size());
    if (fresh) representative.push_back(l);
    joint_of[l] = it->second;
  }
  const std::size_t r = representative.size();
  if (2 * r > k) return PackedProduct(parts, conjunction, minimize, budget);
  std::vector<DfaTable> narrow_parts;
  for (const DfaTable& part : parts) {
    DfaTable narrow{r, part.initial, part.accepting, {}, false};
    narrow.delta.reserve(part.num_states() * r);
    for (State s = 0; s < part.num_states(); ++s) {
      for (std::size_t l : representative) {
        narrow.delta.push_back(part.Step(s, l));
      }
    }
    narrow_parts.push_back(std::move(narrow));
  }
  // The table read back has k letters a row: bound its states by them.
  Budget narrow_budget = budget;
  narrow_budget.max_states = budget.StateLimit(k);
  auto product = WithBudgetOf(
      PackedProduct(narrow_parts, conjunction, minimize, narrow_budget), budget,
      k);
  if (!product) return product;
  return ExpandLetters(std::move(*product), joint_of);
}

}  // namespace

constexpr std::size_t kMaxComponents = 4;

bool IgnoresForeignLetters(const DfaTable& dfa,
                           const std::vector<Letter>& letters, Letter props) {
  for (std::size_t l = 0; l < letters.size(); ++l) {
    if ((letters[l] & props) != 0) continue;
    for (State s = 0; s < dfa.num_states(); ++s) {
      if (dfa.Step(s, l) != s) return false;
    }
  }
  return true;
}

std::optional<std::size_t> IndependentProductStates(
    const std::vector<DfaTable>& parts, const std::vector<Letter>& props,
    const std::vector<Letter>& letters) {
  SELP_THROW_UNLESS(parts.size() == props.size(), parts.size(), props.size());
  Letter all = 0;
  for (Letter p : props) all |= p;
  std::size_t live_tuples = 1;
  bool any_dead = false;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    // Every projection onto props[i] must occur without the others' props.
    std::unordered_set<Letter> seen, alone;
    for (Letter l : letters) {
      seen.insert(l & props[i]);
      if ((l & all & ~props[i]) == 0) alone.insert(l & props[i]);
    }
    if (alone.size() != seen.size()) return std::nullopt;
    const bool dead = SinkState(parts[i], false).has_value();
    any_dead = any_dead || dead;
    const std::size_t live = parts[i].num_states() - (dead ? 1 : 0);
    if (live == 0) return std::size_t{1};  // the empty language
    // Saturates: beyond any budget is all that matters.
    constexpr std::size_t kCap = std::size_t{1} << 48;
    live_tuples = live_tuples > kCap / live ? kCap : live_tuples * live;
  }
  return live_tuples + (any_dead ? 1 : 0);
}

bool ProductStaysMinimal(const DfaTable& other, Letter props,
                         const std::vector<DfaTable>& ignoring,
                         Letter ignoring_props,
                         const std::vector<Letter>& letters) {
  const std::size_t k = letters.size(), n = other.num_states();
  // (1), and the foreign letters of (2).
  std::vector<std::size_t> foreign;
  for (std::size_t l = 0; l < k; ++l) {
    if ((letters[l] & props) == 0) {
      foreign.push_back(l);
    } else if ((letters[l] & ignoring_props) != 0) {
      return false;
    }
  }
  const std::optional<State> dead = SinkState(other, false);
  auto live = [&](State s) { return s != dead; };
  // (2): one action "#" that keeps liveness and acceptance.
  for (State s = 0; s < n; ++s) {
    for (std::size_t l : foreign) {
      if (other.Step(s, l) != other.Step(s, foreign.front())) return false;
    }
    if (live(s) && !foreign.empty()) {
      const State t = other.Step(s, foreign.front());
      if (!live(t) || other.accepting[t] != other.accepting[s]) return false;
    }
  }
  // (3): acceptance reached backwards over the letters the others ignore.
  std::vector<std::vector<State>> preds(n);
  for (State s = 0; s < n; ++s) {
    for (std::size_t l = 0; l < k; ++l) {
      if ((letters[l] & ignoring_props) == 0) {
        preds[other.Step(s, l)].push_back(s);
      }
    }
  }
  std::vector<bool> reaches(n, false);
  std::vector<State> queue;
  for (State s = 0; s < n; ++s) {
    if (other.accepting[s]) {
      reaches[s] = true;
      queue.push_back(s);
    }
  }
  for (std::size_t i = 0; i < queue.size(); ++i) {
    for (State p : preds[queue[i]]) {
      if (!reaches[p]) {
        reaches[p] = true;
        queue.push_back(p);
      }
    }
  }
  for (State s = 0; s < n; ++s) {
    if (live(s) && !reaches[s]) return false;
  }
  // (4): a safe letter.
  if (foreign.empty()) return true;
  std::vector<std::optional<State>> dead_of;
  for (const DfaTable& part : ignoring) {
    dead_of.push_back(SinkState(part, false));
  }
  for (std::size_t l : foreign) {
    bool safe = true;
    for (std::size_t j = 0; j < ignoring.size() && safe; ++j) {
      const DfaTable& part = ignoring[j];
      for (State q = 0; q < part.num_states() && safe; ++q) {
        safe = q == dead_of[j] || part.Step(q, l) != dead_of[j];
      }
    }
    if (safe) return true;
  }
  return false;
}

Result<DfaTable> ProductTable(std::vector<DfaTable> parts, bool conjunction,
                              bool independent, const Budget& budget) {
  SELP_THROW_UNLESS(!parts.empty());
  for (const DfaTable& p : parts) {
    SELP_THROW_UNLESS(p.letters == parts.front().letters,
                      "product over different alphabets");
  }
  // Smallest first; while the tuple does not fit a 64-bit key, replace the
  // two smallest parts by their (minimal) product.
  auto by_size = [](const DfaTable& a, const DfaTable& b) {
    return a.num_states() < b.num_states();
  };
  std::sort(parts.begin(), parts.end(), by_size);
  while (parts.size() > 1) {
    int bits = 0;
    for (const DfaTable& p : parts) bits += BitsFor(p.num_states());
    if (bits <= 64 && parts.size() <= kMaxComponents) break;
    auto merged =
        ClassProduct({parts[0], parts[1]}, conjunction, !independent, budget);
    if (!merged) return merged;
    parts.erase(parts.begin(), parts.begin() + 2);
    parts.insert(std::upper_bound(parts.begin(), parts.end(), *merged, by_size),
                 std::move(*merged));
  }
  if (parts.size() == 1) return std::move(parts.front());
  return ClassProduct(parts, conjunction, !independent, budget);
}

}  // namespace internal

std::size_t Budget::StateLimit(std::size_t letters) const {
  const std::size_t row = std::max<std::size_t>(letters, 1) * sizeof(State);
  return std::min(max_states, max_table_bytes / row);
}

Error BudgetError(const Budget& budget, std::size_t letters) {
  const std::size_t limit = budget.StateLimit(letters);
  std::string why = limit < budget.max_states
                        ? " states: the automaton budget of " +
                              std::to_string(budget.max_table_bytes) +
                              " bytes of transitions over " +
                              std::to_string(letters) + " letters"
                        : " states (automaton budget)";
  return Error{ErrorCode::kInvalidArgument,
               "the automaton needs more than " + std::to_string(limit) + why,
               "automata.budget_exceeded",
               {}};
}

namespace {
DfaTable ToTable(const Dfa& dfa) {
  return DfaTable{dfa.num_letters(), dfa.initial(), dfa.accepting(),
                  dfa.table()};
}
}  // namespace

Result<Dfa> Minimize(const Dfa& dfa, const Budget& budget) {
  auto table = internal::MinimizeTable(ToTable(dfa), budget);
  if (!table) return Unexpected(table.error());
  return Dfa(dfa.alphabet(), 0, std::move(table->accepting),
             std::move(table->delta));
}

Result<Dfa> Product(const Dfa& a, const Dfa& b, bool conjunction,
                    const Budget& budget) {
  SELP_THROW_UNLESS(a.alphabet() == b.alphabet(),
                    "product of automata over different alphabets");
  auto table = internal::ProductTable({ToTable(a), ToTable(b)}, conjunction,
                                      /*independent=*/false, budget);
  if (!table) return Unexpected(table.error());
  return Dfa(a.alphabet(), 0, std::move(table->accepting),
             std::move(table->delta));
}

}  // namespace selp::automata
