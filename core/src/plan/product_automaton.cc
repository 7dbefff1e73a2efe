#include "selp/plan/product_automaton.h"

#include <algorithm>
#include <limits>

namespace selp::plan {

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
    for (std::size_t a = 0; a < num_letters_; ++a) {
      if (named[a]) mentioned_by_[a].push_back(static_cast<std::uint32_t>(i));
    }
  }
  std::vector<automata::State> start;
  for (const Component& c : components_) start.push_back(c->initial());
  static_cast<void>(Intern(start));  // state 0
}

automata::State ProductAutomaton::Intern(
    const std::vector<automata::State>& t) {
  std::string key(reinterpret_cast<const char*>(t.data()),
                  t.size() * sizeof(automata::State));
  auto [it, inserted] = index_.try_emplace(
      std::move(key), static_cast<automata::State>(info_.size()));
  if (!inserted) return it->second;
  Info info{true, 0};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const int d = components_[i]->DistanceToAccepting(t[i]);
    info.accepting = info.accepting && components_[i]->IsAccepting(t[i]);
    if (d < 0 || info.max_distance < 0) {
      info.max_distance = -1;
    } else {
      info.max_distance = std::max(info.max_distance, d);
    }
  }
  tuples_.insert(tuples_.end(), t.begin(), t.end());
  info_.push_back(info);
  successors_.emplace_back();
  return it->second;
}

automata::State ProductAutomaton::Step(automata::State s, int letter) {
  constexpr automata::State kUnknown =
      std::numeric_limits<automata::State>::max();
  if (successors_[s].empty()) successors_[s].assign(num_letters_, kUnknown);
  if (successors_[s][letter] != kUnknown) return successors_[s][letter];
  std::vector<automata::State> t(components_.size());
  for (std::size_t i = 0; i < components_.size(); ++i) {
    t[i] = components_[i]->Step(ComponentState(s, i), letter);
  }
  const automata::State next = Intern(t);  // may reallocate successors_
  successors_[s][letter] = next;
  ++transitions_;
  return next;
}

std::vector<int> ProductAutomaton::PromisingLetters(automata::State s) const {
  // Sum of component distances after each letter: the components that do
  // not mention a letter all move as on their default letter.
  long base = 0;
  int dead_base = 0;
  std::vector<int> default_distance(components_.size(), 0);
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
  std::vector<std::pair<long, int>> scored;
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
    if (dead == 0) scored.emplace_back(score, static_cast<int>(a));
  }
  std::sort(scored.begin(), scored.end());
  std::vector<int> out;
  out.reserve(scored.size());
  for (const auto& [score, a] : scored) out.push_back(a);
  return out;
}

}  // namespace selp::plan
