#include "selp/plan/product_automaton.h"

#include <algorithm>
#include <limits>
#include <queue>

namespace selp::plan {
namespace {

constexpr automata::State kNone = std::numeric_limits<automata::State>::max();

}  // namespace

ProductAutomaton::ProductAutomaton(std::vector<Component> components,
                                   std::vector<std::vector<int>> mentioned)
    : components_(std::move(components)),
      num_letters_(components_.front()->num_letters()),
      mentioned_by_(num_letters_) {
  for (std::size_t i = 0; i < components_.size(); ++i) {
    std::vector<bool> named(num_letters_, mentioned[i].empty());
    for (int a : mentioned[i]) named[a] = true;
    const auto first_other = std::find(named.begin(), named.end(), false);
    default_letter_.push_back(
        first_other == named.end()
            ? -1
            : static_cast<int>(first_other - named.begin()));
    Restriction& r = restrictions_.emplace_back();
    for (std::size_t a = 0; a < num_letters_; ++a) {
      if (named[a]) {
        mentioned_by_[a].push_back(static_cast<std::uint32_t>(i));
        r.letters.push_back(static_cast<int>(a));
        if (a < 64) r.letter_bits |= std::uint64_t{1} << a;
      } else if (a >= 64) {
        r.others_from_64 = true;
      }
    }
  }
  slots_.assign(64, kNone);
  for (const Component& c : components_) scratch_.push_back(c->initial());
  static_cast<void>(Intern());  // state 0
}

std::uint64_t ProductAutomaton::TupleHash(const automata::State* t) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (std::size_t i = 0; i < components_.size(); ++i) {
    h = (h ^ t[i]) * 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 29;
  }
  return h;
}

automata::State ProductAutomaton::Intern() {
  const std::size_t k = components_.size();
  const std::uint64_t h = TupleHash(scratch_.data());
  const std::size_t mask = slots_.size() - 1;
  std::size_t at = h & mask;
  for (; slots_[at] != kNone; at = (at + 1) & mask) {
    const automata::State s = slots_[at];
    if (hashes_[s] == h &&
        std::equal(scratch_.begin(), scratch_.end(), tuples_.begin() + s * k)) {
      return s;
    }
  }
  const auto s = static_cast<automata::State>(info_.size());
  Info info{true, 0};
  for (std::size_t i = 0; i < k; ++i) {
    const int d = components_[i]->DistanceToAccepting(scratch_[i]);
    info.accepting = info.accepting && components_[i]->IsAccepting(scratch_[i]);
    info.max_distance =
        d < 0 || info.max_distance < 0 ? -1 : std::max(info.max_distance, d);
  }
  tuples_.insert(tuples_.end(), scratch_.begin(), scratch_.end());
  info_.push_back(info);
  hashes_.push_back(h);
  successors_.resize(successors_.size() + num_letters_, kNone);
  slots_[at] = s;
  if (2 * info_.size() > slots_.size()) {  // grow, re-place every state
    slots_.assign(2 * slots_.size(), kNone);
    for (automata::State t = 0; t < info_.size(); ++t) {
      std::size_t p = hashes_[t] & (slots_.size() - 1);
      while (slots_[p] != kNone) p = (p + 1) & (slots_.size() - 1);
      slots_[p] = t;
    }
  }
  return s;
}

automata::State ProductAutomaton::Step(automata::State s, int letter) {
  const std::size_t at = s * num_letters_ + letter;
  if (successors_[at] != kNone) return successors_[at];
  for (std::size_t i = 0; i < components_.size(); ++i) {
    scratch_[i] = components_[i]->Step(ComponentState(s, i), letter);
  }
  const automata::State next = Intern();  // may reallocate successors_
  successors_[at] = next;
  ++transitions_;
  return next;
}

void ProductAutomaton::LetterScores(automata::State s,
                                    std::vector<int>& scores) const {
  // Sum of component distances after each letter: the components that do
  // not mention a letter all move as on their default letter.
  long base = 0;
  int dead_base = 0;
  std::vector<int>& default_distance = default_distance_;
  default_distance.assign(components_.size(), 0);
  for (std::size_t i = 0; i < components_.size(); ++i) {
    if (default_letter_[i] < 0) continue;
    const automata::Dfa& c = *components_[i];
    default_distance[i] =
        c.DistanceToAccepting(c.Step(ComponentState(s, i), default_letter_[i]));
    if (default_distance[i] < 0) {
      ++dead_base;
    } else {
      base += default_distance[i];
    }
  }
  scores.assign(num_letters_, -1);
  for (std::size_t a = 0; a < num_letters_; ++a) {
    long score = base;
    int dead = dead_base;
    for (std::uint32_t i : mentioned_by_[a]) {
      const automata::Dfa& c = *components_[i];
      const int d = c.DistanceToAccepting(c.Step(ComponentState(s, i), a));
      if (default_letter_[i] >= 0) {
        if (default_distance[i] < 0) {
          --dead;
        } else {
          score -= default_distance[i];
        }
      }
      if (d < 0) {
        ++dead;
      } else {
        score += d;
      }
    }
    if (dead == 0) scores[a] = static_cast<int>(score);
  }
}

bool ProductAutomaton::CanFinishWith(automata::State s,
                                     std::uint64_t available) {
  if (available == ~std::uint64_t{0}) return true;
  const std::uint64_t letters_below_64 =
      num_letters_ >= 64 ? ~std::uint64_t{0}
                         : (std::uint64_t{1} << num_letters_) - 1;
  for (std::size_t i = 0; i < components_.size(); ++i) {
    Restriction& r = restrictions_[i];
    if (r.letters.size() > kMaxRestrictedLetters) continue;
    std::uint64_t which = 0;  // bit j: r.letters[j] is available
    for (std::size_t j = 0; j < r.letters.size(); ++j) {
      const int a = r.letters[j];
      if (a >= 64 || (available >> a & 1)) which |= std::uint64_t{1} << j;
    }
    const bool others = default_letter_[i] >= 0 &&
                        (r.others_from_64 ||
                         (available & letters_below_64 & ~r.letter_bits) != 0);
    const automata::State start = ComponentState(s, i);
    auto [it, added] = r.finishes.try_emplace(
        std::uint64_t{start} << 32 | which << 1 | (others ? 1 : 0), false);
    bool& answer = it->second;
    if (added) {
      // Breadth first over the component on the available letters.
      const automata::Dfa& c = *components_[i];
      std::vector<bool> seen(c.num_states(), false);
      std::queue<automata::State> frontier;
      seen[start] = true;
      frontier.push(start);
      while (!frontier.empty() && !answer) {
        const automata::State x = frontier.front();
        frontier.pop();
        if (c.IsAccepting(x)) {
          answer = true;
          break;
        }
        auto visit = [&](int letter) {
          const automata::State y = c.Step(x, letter);
          if (!seen[y]) {
            seen[y] = true;
            frontier.push(y);
          }
        };
        for (std::size_t j = 0; j < r.letters.size(); ++j) {
          if (which >> j & 1) visit(r.letters[j]);
        }
        if (others) visit(default_letter_[i]);
      }
    }
    if (!answer) return false;
  }
  return true;
}

}  // namespace selp::plan
