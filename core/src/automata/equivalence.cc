#include "selp/automata/equivalence.h"

#include <algorithm>
#include <deque>

#include "selp/automata/ltlf_to_dfa.h"

namespace selp::automata {
namespace {

std::vector<std::string> UnionOfProps(ltl::Formula a, ltl::Formula b) {
  std::vector<std::string> props = ltl::Propositions(a);
  std::vector<std::string> more = ltl::Propositions(b);
  props.insert(props.end(), more.begin(), more.end());
  std::sort(props.begin(), props.end());
  props.erase(std::unique(props.begin(), props.end()), props.end());
  return props;
}

// A shortest non-empty word on which exactly one of `a`, `b` accepts, or
// nothing if the languages are equal. Breadth-first over the product.
std::optional<std::vector<std::size_t>> Distinguish(const Dfa& a,
                                                    const Dfa& b) {
  const std::size_t k = a.num_letters();
  const std::size_t nb = b.num_states();
  struct Visit {
    std::size_t parent;
    std::size_t letter;
    State x, y;
  };
  std::vector<Visit> visits;
  std::vector<bool> seen(a.num_states() * nb, false);
  std::deque<std::size_t> queue;
  auto word_to = [&](std::size_t v) {
    std::vector<std::size_t> word;
    for (; v != static_cast<std::size_t>(-1); v = visits[v].parent) {
      word.push_back(visits[v].letter);
    }
    std::reverse(word.begin(), word.end());
    return word;
  };
  // The empty word is never accepted: start from the successors of the
  // initial pair, which itself stays unvisited until reached again.
  for (std::size_t l = 0; l < k; ++l) {
    const State x = a.Step(a.initial(), l), y = b.Step(b.initial(), l);
    if (seen[x * nb + y]) continue;
    seen[x * nb + y] = true;
    visits.push_back({static_cast<std::size_t>(-1), l, x, y});
    queue.push_back(visits.size() - 1);
  }
  while (!queue.empty()) {
    const std::size_t v = queue.front();
    queue.pop_front();
    const State x = visits[v].x, y = visits[v].y;
    if (a.IsAccepting(x) != b.IsAccepting(y)) return word_to(v);
    for (std::size_t l = 0; l < k; ++l) {
      const State nx = a.Step(x, l), ny = b.Step(y, l);
      if (seen[nx * nb + ny]) continue;
      seen[nx * nb + ny] = true;
      visits.push_back({v, l, nx, ny});
      queue.push_back(visits.size() - 1);
    }
  }
  return std::nullopt;
}

}  // namespace

Result<EquivalenceResult> CheckLtlfEquivalence(ltl::Formula a, ltl::Formula b,
                                               const Budget& budget) {
  if (a == b) return EquivalenceResult{true, std::nullopt};
  auto alphabet = Alphabet::Full(UnionOfProps(a, b));
  if (!alphabet) return Unexpected(alphabet.error());
  auto da = LtlfToDfa(a, *alphabet, budget);
  if (!da) return Unexpected(da.error());
  auto db = LtlfToDfa(b, *alphabet, budget);
  if (!db) return Unexpected(db.error());
  // Minimal DFAs in canonical order are equal iff the languages are.
  if (da->accepting() == db->accepting() && da->table() == db->table()) {
    return EquivalenceResult{true, std::nullopt};
  }
  auto word = Distinguish(*da, *db);
  if (!word) return EquivalenceResult{true, std::nullopt};
  Trace witness;
  for (std::size_t l : *word) {
    witness.push_back(alphabet->Names(alphabet->letters()[l]));
  }
  return EquivalenceResult{false, std::move(witness)};
}

Result<std::string> CanonicalKey(ltl::Formula f, const Budget& budget) {
  auto alphabet = Alphabet::Full(ltl::Propositions(f));
  if (!alphabet) return Unexpected(alphabet.error());
  auto dfa = LtlfToDfa(f, *alphabet, budget);
  if (!dfa) return Unexpected(dfa.error());

  // Drop the propositions the language does not depend on, so that
  // equivalent formulas mentioning different propositions meet.
  const std::vector<std::string>& props = alphabet->props();
  std::vector<std::string> essential;
  std::vector<std::size_t> essential_bits;
  for (std::size_t p = 0; p < props.size(); ++p) {
    bool matters = false;
    for (State s = 0; s < dfa->num_states() && !matters; ++s) {
      for (std::size_t l = 0; l < dfa->num_letters() && !matters; ++l) {
        matters = dfa->Step(s, l) != dfa->Step(s, l ^ (std::size_t{1} << p));
      }
    }
    if (matters) {
      essential.push_back(props[p]);
      essential_bits.push_back(p);
    }
  }
  Dfa canonical = std::move(*dfa);
  if (essential.size() < props.size()) {
    auto reduced = Alphabet::Full(essential);
    if (!reduced) return Unexpected(reduced.error());
    const std::size_t k = reduced->size();
    std::vector<State> delta(canonical.num_states() * k);
    for (State s = 0; s < canonical.num_states(); ++s) {
      for (std::size_t l = 0; l < k; ++l) {
        std::size_t full_letter = 0;  // inessential propositions false
        for (std::size_t i = 0; i < essential_bits.size(); ++i) {
          if ((l >> i) & 1) full_letter |= std::size_t{1} << essential_bits[i];
        }
        delta[s * k + l] = canonical.Step(s, full_letter);
      }
    }
    auto minimal = Minimize(Dfa(*reduced, canonical.initial(),
                                canonical.accepting(), std::move(delta)),
                            budget);
    if (!minimal) return Unexpected(minimal.error());
    canonical = std::move(*minimal);
  }

  std::string key = "ltlf:";
  for (const std::string& p : essential) {
    key += std::to_string(p.size());
    key += ':';
    key += p;
  }
  key += '|';
  for (bool acc : canonical.accepting()) key += acc ? '1' : '0';
  key += '|';
  for (State t : canonical.table()) {
    key.append(reinterpret_cast<const char*>(&t), sizeof t);
  }
  return key;
}

}  // namespace selp::automata
