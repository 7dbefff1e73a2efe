#include "selp/translate/embedded_translator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "selp/common/check.h"
#include "selp/translate/translator_scorer.h"

#include "formula_text.h"
#include "readers.h"

namespace selp::translate {
namespace {

using internal::And;
using internal::F;
using internal::G;
using internal::GlobalAvoidance;
using internal::Iff;
using internal::Implies;
using internal::M;
using internal::Not;
using internal::Par;
using internal::Patrolling;
using internal::Reading;
using internal::Readings;
using internal::Sequenced;
using internal::U;
using internal::Visit;
using internal::W;
using internal::Words;
using internal::X;
using List = std::initializer_list<std::string_view>;

std::string SequencedSteps(const Words& ps,
                           const std::vector<bool>& immediate) {
  std::string tail = ps.back();
  for (std::size_t i = ps.size() - 1; i-- > 0;) {
    tail = ps[i] + " & " + (immediate[i] ? X(tail) : F(tail));
  }
  return F(tail);
}
std::string Ordered(const Words& ps) {
  std::vector<std::string> fs;
  for (std::size_t i = 0; i + 1 < ps.size(); ++i) {
    fs.push_back(U(Not(ps[i + 1]), ps[i]));
  }
  fs.push_back(F(ps.back()));
  return And(fs);
}
std::string StrictlyOrdered(const Words& ps) {
  std::vector<std::string> fs{Ordered(ps)};
  for (std::size_t i = 0; i + 1 < ps.size(); ++i) {
    const std::string& p = ps[i];
    fs.push_back(U(Not(p), U(p, U(Not(p), ps[i + 1]))));
  }
  return And(fs);
}
// At least n visits (maximal blocks of p) to p.
std::string LowerRestricted(const std::string& p, int n) {
  std::string f = F(p);
  for (int i = 1; i < n; ++i)
    f = F(p + " & " + U(p, Not(p) + " & " + U(Not(p), f)));
  return f;
}
std::string UpperRestricted(const std::string& p, int n) {
  return Not(LowerRestricted(p, n + 1));
}
std::string ExactRestricted(const std::string& p, int n) {
  std::string left = p;
  for (int i = 1; i < n; ++i) left = p + " & " + F(Not(p) + " & " + F(left));
  // !p | G (p | G (!p | ... G !p)), 2n + 1 alternating literals.
  std::string right = Not(p);
  for (int i = 2 * n - 1; i >= 0; --i) {
    std::string lit = i % 2 == 0 ? Not(p) : p;
    right = lit + " | " + G(right);
  }
  return M(left, right);
}

// ---------------------------------------------------------------------------
// The command as words, with the placeholders marked.

struct Command {
  Words words;
  std::vector<int> prop;  // index into props, or -1
  Words props;            // distinct placeholders, by first appearance

  [[nodiscard]] bool Has(std::string_view w) const {
    return std::find(words.begin(), words.end(), w) != words.end();
  }
  [[nodiscard]] bool HasAny(List ws) const {
    return std::any_of(ws.begin(), ws.end(),
                       [&](std::string_view w) { return Has(w); });
  }
  [[nodiscard]] bool HasPhrase(std::string_view phrase) const {
    std::istringstream in{std::string(phrase)};
    Words p;
    for (std::string w; in >> w;) p.push_back(w);
    if (p.empty() || p.size() > words.size()) return false;
    for (std::size_t i = 0; i + p.size() <= words.size(); ++i) {
      if (std::equal(p.begin(), p.end(), words.begin() + i)) return true;
    }
    return false;
  }
  [[nodiscard]] bool HasAnyPhrase(List ps) const {
    return std::any_of(ps.begin(), ps.end(),
                       [&](std::string_view p) { return HasPhrase(p); });
  }
  // Nearest placeholder after / before position i (-1: none).
  [[nodiscard]] int PropAfter(std::size_t i) const {
    for (std::size_t k = i + 1; k < words.size(); ++k) {
      if (prop[k] >= 0) return prop[k];
    }
    return -1;
  }
  [[nodiscard]] int PropBefore(std::size_t i, std::size_t* at = nullptr) const {
    for (std::size_t k = i; k-- > 0;) {
      if (prop[k] >= 0) {
        if (at != nullptr) *at = k;
        return prop[k];
      }
    }
    return -1;
  }
  [[nodiscard]] int Find(List ws, std::size_t from = 0) const {
    for (std::size_t i = from; i < words.size(); ++i) {
      for (std::string_view w : ws) {
        if (words[i] == w) return static_cast<int>(i);
      }
    }
    return -1;
  }
};

bool IsNegationWord(const std::string& w) {
  static const std::set<std::string, std::less<>> kNeg = {
      "never",   "not",    "no",       "cannot",    "cant",       "dont",
      "doesnt",  "avoid",  "avoiding", "avoided",   "avoids",     "shouldnt",
      "mustnt",  "wont",   "nowhere",  "forbidden", "prohibited", "banned",
      "without", "except", "neither",  "nor",       "away",       "shun",
      "evade",   "skip",   "bypass",   "refrain",   "locks",      "prevents",
      "isnt",    "arent",  "none",     "clear"};
  return kNeg.count(w) > 0;
}

bool Negated(const Command& c) {
  if (c.HasAnyPhrase({"anywhere but", "anywhere except", "anything but",
                      "stay out", "keep out", "stay off", "keep off",
                      "steer clear", "steering clear", "stay clear",
                      "keep clear", "keeping clear", "stay outside",
                      "keep outside", "remain outside"})) {
    return true;
  }
  static const std::set<std::string, std::less<>> kNotNegating = {
      "specific",     "particular", "matter", "limit",
      "limits",       "later",      "order",  "restriction",
      "restrictions", "preference", "longer"};
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (!IsNegationWord(c.words[i])) continue;
    if (c.words[i] == "no" && i + 1 < c.words.size() &&
        kNotNegating.count(c.words[i + 1]) > 0) {
      continue;  // "in no specific order"
    }
    return true;
  }
  return false;
}

std::optional<int> NumberWord(const std::string& w) {
  static const std::map<std::string, int, std::less<>> kNumbers = {
      {"once", 1},   {"one", 1},   {"single", 1}, {"twice", 2}, {"two", 2},
      {"thrice", 3}, {"three", 3}, {"four", 4},   {"five", 5},  {"six", 6},
      {"seven", 7},  {"eight", 8}, {"nine", 9},   {"ten", 10}};
  if (auto it = kNumbers.find(w); it != kNumbers.end()) return it->second;
  if (!w.empty() && w.size() <= 2 &&
      std::all_of(w.begin(), w.end(),
                  [](char ch) { return ch >= '0' && ch <= '9'; })) {
    int n = std::stoi(w);
    if (n >= 1 && n <= 20) return n;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Restricted avoidance: one landmark and a number of visits.

// The command opens with an imperative of motion ("go to a …", "visit a …").
bool OpensWithMotionVerb(const Command& c) {
  static const std::set<std::string, std::less<>> kImperatives = {
      "go",     "reach", "visit", "move",   "navigate", "head",
      "travel", "find",  "enter", "arrive", "fly"};
  return !c.words.empty() && kImperatives.count(c.words.front()) > 0;
}

std::optional<Readings> ParseRestricted(const Command& c) {
  if (c.props.size() != 1) return std::nullopt;
  // "twice in a row", "three consecutive steps": a run of steps, the
  // reader's, not a count of visits.
  if (c.HasAnyPhrase({"in a row", "in an row", "in succession"}) ||
      c.HasAny({"consecutive", "consecutively", "successive"})) {
    return std::nullopt;
  }
  const std::string& p = c.props[0];
  static const std::set<std::string, std::less<>> kSubjects = {
      "you", "we", "i", "it", "the", "that", "this", "they", "a"};
  static const std::map<std::string, int, std::less<>> kOrdinals = {
      {"second", 2}, {"third", 3}, {"fourth", 4}, {"fifth", 5}, {"sixth", 6}};
  std::optional<int> n;
  int first_number = -1;
  bool zero = c.Has("zero");
  bool ordinal = false;
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    if (w == "single" && !c.Has("once")) continue;
    if (w == "one" && i > 0 &&
        (c.words[i - 1] == "any" || c.words[i - 1] == "no" ||
         c.words[i - 1] == "every")) {
      continue;
    }
    if (w == "once" && i + 1 < c.words.size() &&
        kSubjects.count(c.words[i + 1]) > 0 && c.prop[i + 1] < 0) {
      continue;  // "once you reach a": a conjunction
    }
    std::optional<int> k = NumberWord(w);
    if (auto it = kOrdinals.find(w); it != kOrdinals.end()) {
      k = it->second;
      ordinal = true;
    }
    if (k) {
      n = std::max(n.value_or(0), *k);
      if (first_number < 0) first_number = static_cast<int>(i);
    }
  }
  const bool negated = Negated(c);
  const bool counting =
      c.HasAny({"times", "time", "once", "twice", "thrice", "occasions",
                "occasion", "visits", "occations", "separate", "distinct"}) ||
      c.HasAnyPhrase({"number of"});
  const bool again =
      c.HasAny({"again", "reenter", "revisit", "lock", "locks", "locked"}) ||
      c.HasAnyPhrase({"come back", "go back", "return to"});
  if (!n) {
    if (again && negated) n = 1;
    if (c.HasAny({"locks", "lock", "locked"})) n = 1;
    if (!n) return std::nullopt;
  }
  if (!counting && !again && !zero) return std::nullopt;
  // "then repeat this two more times": the first visit plus two.
  const int k =
      *n + (c.HasPhrase("more times") && c.HasAny({"repeat", "again"}) ? 1 : 0);
  std::string up = UpperRestricted(p, k);
  std::string low = LowerRestricted(p, k);
  std::string ex = ExactRestricted(p, k);
  auto upper = [&](int m) {
    m = std::max(1, m);
    return Readings{
        {UpperRestricted(p, m), 0, "upper_restricted_avoidance"},
        {ExactRestricted(p, m), -2.5, "exact_restricted_avoidance"}};
  };
  auto lower = [&](int m) {
    m = std::max(1, m);
    return Readings{
        {LowerRestricted(p, m), 0, "lower_restricted_avoidance"},
        {ExactRestricted(p, m), -2.5, "exact_restricted_avoidance"}};
  };
  auto exact = [&](int m) {
    return Readings{
        {ExactRestricted(p, m), 0, "exact_restricted_avoidance"},
        {LowerRestricted(p, m), -2.5, "lower_restricted_avoidance"}};
  };
  const bool more_or_less = c.HasAnyPhrase(
      {"more or less", "more or fewer", "more nor less", "more nor fewer",
       "more or any fewer", "more or any less", "greater or fewer",
       "greater or less", "more and no fewer", "more and no less"});
  if (c.HasAny({"exactly", "precisely"}) || more_or_less ||
      c.HasAnyPhrase({"no more and no", "no more no less", "neither more",
                      "just once", "only once"})) {
    return exact(k);
  }
  if (again && negated && OpensWithMotionVerb(c) && !c.Has("after") &&
      !c.HasAny({"most", "more", "maximum"})) {
    return exact(k);  // "reach a, leave it, then never come back"
  }
  if (again && negated) {
    // "visit a twice and never again": the count comes before the ban.
    int first_negation = -1;
    for (std::size_t i = 0; i < c.words.size(); ++i) {
      if (IsNegationWord(c.words[i])) {
        first_negation = static_cast<int>(i);
        break;
      }
    }
    if (first_number >= 0 && first_number < first_negation &&
        !c.HasAny({"after", "once"})) {
      return exact(k);
    }
    if (first_number >= 0 && first_number < first_negation &&
        c.words[static_cast<std::size_t>(first_number)] == "once") {
      return exact(k);
    }
  }
  if (zero || c.HasAny({"lock", "locks", "locked"})) return upper(k);
  if (c.HasAnyPhrase({"less than", "fewer than"})) {
    if (negated) return lower(k);
    if (c.HasAnyPhrase({"or less than", "or fewer than"})) return upper(k);
    return upper(k - 1);
  }
  if (c.HasAnyPhrase({"or more", "and more", "or above"})) {
    return negated ? upper(k - 1) : lower(k);
  }
  if (c.HasAny({"least", "minimum", "minimal"})) return lower(k);
  if (c.HasAny({"most", "maximum", "max", "exceed", "exceeding"}) ||
      c.HasAnyPhrase({"up to", "or less", "or fewer", "limit of"})) {
    return upper(k);
  }
  if (c.HasAnyPhrase({"more than", "any more"})) {
    return negated ? upper(k) : lower(k + 1);
  }
  if (again && !negated) return lower(k + 1);  // "go to a once again"
  if (again || (ordinal && negated)) return upper(k);
  return Readings{{ex, 0, "exact_restricted_avoidance"},
                  {low, -1.5, "lower_restricted_avoidance"},
                  {up, -2.5, "upper_restricted_avoidance"}};
}

// ---------------------------------------------------------------------------
// Patrolling.

// "continue" that repeats ("continue visiting a"), not one that moves on
// to a place ("then continue to b", "continue on towards b").
bool ContinueRepeats(const Command& c) {
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    if (w != "continue" && w != "continuing" && w != "continues") continue;
    std::size_t k = i + 1;
    while (k < c.words.size() &&
           (c.words[k] == "on" || c.words[k] == "onward" ||
            c.words[k] == "onwards" || c.words[k] == "straight")) {
      ++k;
    }
    const bool to_place = k + 1 < c.words.size() &&
                          (c.words[k] == "to" || c.words[k] == "towards" ||
                           c.words[k] == "toward" || c.words[k] == "into" ||
                           c.words[k] == "onto") &&
                          c.prop[k + 1] >= 0;
    if (!to_place) return true;
  }
  return false;
}

bool IsPatrolling(const Command& c) {
  // "keep going until you reach a" ends at a.
  if (c.HasAny({"until", "till"}) &&
      c.HasAnyPhrase({"keep going", "keep moving", "keep driving",
                      "keep walking", "keep flying", "continue going",
                      "continue moving", "continue driving"})) {
    return false;
  }
  // "avoid a forever" is an avoidance; "never stop visiting a" is not.
  if (Negated(c) && !c.HasAny({"stop", "stopping", "cease", "ceasing", "finite",
                               "end", "limit", "limits", "stops"})) {
    return false;
  }
  if (c.HasAny({"infinitely",   "infinite",     "forever",     "endlessly",
                "indefinitely", "continuously", "continually", "repeatedly",
                "perpetually",  "constantly",   "patrol",      "patrolling",
                "eternally",    "nonstop",      "incessantly", "unlimited",
                "ceaselessly",  "endless",      "endlessy",    "cycle",
                "cyclically",   "frequent",     "recurrently", "periodically",
                "infinity",     "cease",        "ceasing",     "unending"}) ||
      ContinueRepeats(c)) {
    return true;
  }
  if (c.HasAnyPhrase({"over and over", "again and again", "without end",
                      "without stopping", "never stop", "not stop", "dont stop",
                      "never cease", "never end", "no limit", "no limits",
                      "finite number", "ever stop", "all the time",
                      "cannot stop", "cant stop", "any time in the future"}) &&
      !(c.HasAny({"until", "till"}) && c.HasAny({"stop", "stopping"})) &&
      // ("never stop at b" is no visit at all)
      !c.HasAnyPhrase({"stop at", "stop in", "stop by"})) {
    return true;
  }
  // ("always go through a to get to b" is a route, said emphatically.)
  if ((c.Has("always") || c.HasAnyPhrase({"any point in time", "all times"})) &&
      !Negated(c) &&
      !c.HasAny({"if", "whenever", "once", "after", "when", "before", "until",
                 "then", "immediately", "next", "right", "occurs", "holds",
                 "happens", "through", "via", "past"}) &&
      !(c.Has("from") && c.Has("to"))) {
    return true;
  }
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    if (c.words[i] != "keep" && c.words[i] != "keeps") continue;
    static const std::set<std::string, std::less<>> kPatrolVerbs = {
        "visiting",   "going",    "moving",     "navigating",  "traveling",
        "travelling", "reaching", "patrolling", "heading",     "checking",
        "coming",     "circling", "touring",    "cycling",     "revisiting",
        "looping",    "on",       "driving",    "flying",      "walking",
        "running",    "doing",    "repeating",  "frequenting", "entering",
        "seeing",     "passing"};
    if (kPatrolVerbs.count(c.words[i + 1]) > 0) return true;
    if (c.prop[i + 1] >= 0) return true;  // "keep a and b visited"
  }
  return false;
}

// ---------------------------------------------------------------------------
// Orderings: the temporal order of the landmarks, from their order of
// appearance corrected by "q after p", "p before q", "not q before p",
// "not q until p".

Words TemporalOrder(const Command& c) {
  const std::size_t n = c.props.size();
  std::vector<std::set<int>> succ(n);
  std::vector<int> indegree(n, 0);
  auto edge = [&](int from, int to) {
    if (from < 0 || to < 0 || from == to) return;
    if (succ[from].insert(to).second) ++indegree[to];
  };
  static const std::set<std::string, std::less<>> kConnectors = {
      "and", "or", "nor", "either", "neither", "both", "then"};
  // The landmarks of a list ending at / starting from a landmark position.
  auto list_back = [&](std::size_t at, std::size_t* first) {
    std::vector<int> out;
    std::size_t k = at + 1;
    while (k-- > 0) {
      if (c.prop[k] >= 0) {
        out.push_back(c.prop[k]);
        *first = k;
      } else if (kConnectors.count(c.words[k]) == 0 || c.words[k] == "then") {
        break;
      }
    }
    return out;
  };
  auto list_forward = [&](std::size_t from) {
    std::vector<int> out;
    std::size_t k = from;
    while (k < c.words.size() && c.prop[k] < 0) ++k;
    for (; k < c.words.size(); ++k) {
      if (c.prop[k] >= 0) {
        out.push_back(c.prop[k]);
      } else if (kConnectors.count(c.words[k]) == 0 || c.words[k] == "then") {
        break;
      }
    }
    return out;
  };
  static const std::set<std::string, std::less<>> kAnaphora = {
      "that",       "this",  "which", "it",    "then", "finishing",
      "completing", "doing", "those", "these", "all",  "everything"};
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    const bool after_word = w == "after" || w == "following" ||
                            (w == "if" && i > 0 && c.words[i - 1] == "only");
    // "do not visit b unless you have been to a" reads as "... until ...".
    const bool before_word = w == "before" || w == "until" || w == "till" ||
                             w == "prior" || w == "til" || w == "util" ||
                             w == "unless";
    // "a via b" / "a through b": b first; "a but not through b": a first.
    // "to b by way of a", "to b by first visiting a": a first.
    const bool via_word =
        w == "via" || w == "through" || w == "past" ||
        ((w == "way" || w == "first") && i > 0 && c.words[i - 1] == "by");
    // "there is no b without an a before it": a, then b.
    if (w == "before" && i + 1 < c.words.size() &&
        kAnaphora.count(c.words[i + 1]) > 0) {
      std::size_t at = 0;
      const int r = c.PropBefore(i, &at);
      std::size_t l_at = 0;
      const int l = r >= 0 ? c.PropBefore(at, &l_at) : -1;
      if (l >= 0) {
        // ("go to a, but do not go to b before that": a, then b.)
        bool denied = false;
        for (std::size_t k = l_at + 1; k < at; ++k) {
          denied =
              denied || (IsNegationWord(c.words[k]) && c.words[k] != "without");
        }
        denied ? edge(l, r) : edge(r, l);
        continue;
      }
      // "go to b, but before that go to a (and c)": a, then b.
      if (const std::vector<int> first = list_forward(i + 2);
          r >= 0 && !first.empty()) {
        for (int a : first) edge(a, r);
        continue;
      }
    }
    // "do not visit b without visiting a": a first.
    // "reach a without passing b": a first.
    if (w == "without" && i + 1 < c.words.size() &&
        (c.words[i + 1] == "visiting" || c.words[i + 1] == "going" ||
         c.words[i + 1] == "reaching" || c.words[i + 1] == "first" ||
         c.words[i + 1] == "having" || c.words[i + 1] == "passing")) {
      std::size_t at = 0;
      int l = c.PropBefore(i, &at);
      int r = c.PropAfter(i);
      bool negated = false;
      if (l >= 0) {
        std::size_t prev_at = 0;
        std::size_t from = c.PropBefore(at, &prev_at) >= 0 ? prev_at : 0;
        for (std::size_t k = from; k < i; ++k) {
          negated = negated || IsNegationWord(c.words[k]);
        }
      }
      if (l >= 0 && r >= 0) {
        if (negated) {
          edge(r, l);
        } else {
          edge(l, r);
        }
      }
      continue;
    }
    // "go to b, but first a", "go to b but visit a first": a before
    // everything named earlier.
    if ((w == "first" || w == "firstly" || w == "beforehand") && i > 0 &&
        c.words[i - 1] != "by") {
      std::vector<int> marked;
      std::size_t marked_at = i;
      static const std::set<std::string, std::less<>> kOpen = {"but", "and",
                                                               "then"};
      if (c.prop[i - 1] >= 0) {
        marked = list_back(i - 1, &marked_at);
      } else if (kOpen.count(c.words[i - 1]) > 0) {
        marked = list_forward(i + 1);
      }
      // "go to a but do not enter b first" forbids b, it orders nothing.
      std::size_t prev_at = 0;
      const std::size_t from =
          c.PropBefore(marked_at, &prev_at) >= 0 ? prev_at : 0;
      for (std::size_t k = from; k < i; ++k) {
        if (IsNegationWord(c.words[k])) marked.clear();
      }
      for (int m : marked) {
        for (std::size_t k = 0; k < marked_at; ++k) {
          if (c.prop[k] >= 0 && std::find(marked.begin(), marked.end(),
                                          c.prop[k]) == marked.end()) {
            edge(m, c.prop[k]);
          }
        }
      }
      continue;
    }
    if (!after_word && !before_word && !via_word) continue;
    if (w == "following" && ((i > 0 && c.words[i - 1] == "by") ||
                             i + 1 >= c.words.size() || c.prop[i + 1] < 0)) {
      continue;
    }
    if (i + 1 < c.words.size() && kAnaphora.count(c.words[i + 1]) > 0) {
      continue;
    }
    std::size_t before_at = 0;
    std::vector<int> left;
    std::size_t left_first = 0;
    if (c.PropBefore(i, &before_at) >= 0) {
      left = list_back(before_at, &left_first);
    }
    // "through" relates the places of its own clause: in "avoid going
    // through b until you go through a" the second one orders nothing.
    if (via_word && !left.empty()) {
      static const std::set<std::string, std::less<>> kBoundary = {
          "until", "till", "then", "before", "after", "unless", "but", "if"};
      for (std::size_t k = before_at + 1; k < i; ++k) {
        if (kBoundary.count(c.words[k]) > 0) left.clear();
      }
      if (left.empty()) continue;
    }
    std::vector<int> right = list_forward(i + 1);
    if (right.empty()) continue;
    if (std::any_of(left.begin(), left.end(), [&](int l) {
          return std::find(right.begin(), right.end(), l) != right.end();
        })) {
      left.clear();  // "visit b but before visiting b, visit a"
    }
    if (left.empty()) {
      // "before b, visit a": the clause that follows is the left side.
      std::size_t k = i + 1;
      while (k < c.words.size() && c.prop[k] < 0) ++k;
      while (k < c.words.size() &&
             (c.prop[k] >= 0 || kConnectors.count(c.words[k]) > 0)) {
        ++k;
      }
      // The whole rest of the command comes first ("before c, visit a and
      // then b": a and b before c).
      for (; k < c.words.size(); ++k) {
        if (c.prop[k] >= 0 &&
            std::find(right.begin(), right.end(), c.prop[k]) == right.end() &&
            std::find(left.begin(), left.end(), c.prop[k]) == left.end()) {
          left.push_back(c.prop[k]);
        }
      }
      if (left.empty()) continue;
    }
    bool negated = false;
    std::size_t window_start = 0;
    if (!left.empty() && left_first > 0) {
      std::size_t prev_at = 0;
      window_start = c.PropBefore(left_first, &prev_at) >= 0 ? prev_at : 0;
    }
    for (std::size_t k = window_start; k < i; ++k) {
      negated = negated || IsNegationWord(c.words[k]);
    }
    bool later_is_left = after_word || w == "until" || w == "till" ||
                         w == "til" || w == "util" || w == "unless" || negated;
    if (via_word) later_is_left = !negated;
    for (int l : left) {
      for (int r : right) {
        if (later_is_left) {
          edge(r, l);
        } else {
          edge(l, r);
        }
      }
    }
  }
  // Kahn's algorithm, earliest-mentioned first; a cycle keeps the rest in
  // order of appearance.
  Words order;
  std::vector<bool> done(n, false);
  for (std::size_t step = 0; step < n; ++step) {
    int pick = -1;
    for (std::size_t k = 0; k < n; ++k) {
      if (!done[k] && indegree[k] == 0) {
        pick = static_cast<int>(k);
        break;
      }
    }
    if (pick < 0) {
      for (std::size_t k = 0; k < n; ++k) {
        if (!done[k]) {
          pick = static_cast<int>(k);
          break;
        }
      }
    }
    done[pick] = true;
    order.push_back(c.props[pick]);
    for (int s : succ[pick]) --indegree[s];
  }
  return order;
}

// Is one of `words` negated by one of the `window` words before it?
bool NegatedWord(const Command& c,
                 const std::set<std::string, std::less<>>& words,
                 std::size_t window) {
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (words.count(c.words[i]) == 0) continue;
    for (std::size_t k = i; k-- > 0 && i - k <= window;) {
      if (IsNegationWord(c.words[k])) return true;
    }
  }
  return false;
}

// A return ("return to", "go back", "come back") asks for strict order
// only when it is forbidden ("never return to a previous location"); a
// mission's last step "and after that return to d" is a plain step.
bool HasForbiddenReturn(const Command& c) {
  return NegatedWord(c, {"return", "returning", "returned", "returns", "back"},
                     3);
}

bool HasStrictCue(const Command& c) {
  if (c.HasAny({"revisit", "revisiting", "revisits", "repetition",
                "repetitions", "repeat", "repeating", "twice", "again"})) {
    return true;
  }
  if (HasForbiddenReturn(c)) return true;
  if (c.HasAnyPhrase({"exactly once", "only once", "just once", "single time",
                      "once only"})) {
    return true;
  }
  if (c.HasPhrase("one time") &&
      !c.HasAnyPhrase({"least one time", "most one time", "next one time",
                       "one time step", "one time instant"})) {
    return true;
  }
  // Adverbial "once": right after a landmark ("visit a once then ...").
  // ("…b once you are there", "…b. once there, …": the conjunction.)
  static const std::set<std::string, std::less<>> kSubjects = {
      "you",  "we",    "i",     "it",      "the",     "that",
      "this", "they",  "robot", "agent",   "is",      "has",
      "have", "there", "here",  "arrived", "reached", "done"};
  static const std::set<std::string, std::less<>> kEach = {
      "location", "locations", "landmark", "landmarks", "place",
      "places",   "them",      "each",     "region",    "regions",
      "room",     "rooms",     "all"};
  for (std::size_t i = 1; i < c.words.size(); ++i) {
    if (c.words[i] == "once" && kEach.count(c.words[i - 1]) > 0) return true;
  }
  for (std::size_t i = 1; i < c.words.size(); ++i) {
    if (c.words[i] != "once" || c.prop[i - 1] < 0) continue;
    if (i + 1 < c.words.size() &&
        (kSubjects.count(c.words[i + 1]) > 0 || c.prop[i + 1] >= 0)) {
      continue;
    }
    return true;
  }
  return false;
}

bool HasAnyOrderCue(const Command& c) {
  return c.HasAnyPhrase({"any order",
                         "either order",
                         "which first",
                         "arbitrary order",
                         "whatever order",
                         "no specific order",
                         "no particular order",
                         "random order",
                         "no order",
                         "any sequence",
                         "order does not matter",
                         "order doesnt matter",
                         "in any",
                         "no specific",
                         "no particular",
                         "not important",
                         "does not matter",
                         "doesnt matter",
                         "no matter",
                         "the other",
                         "stop until",
                         "any of",
                         "all of"}) ||
         c.HasAny({"arbitrary", "arbitrarily", "randomly", "whichever"});
}

// "go to a before going to b" is a plain sequence; a negated or
// obliged "before" ("do not reach b before going to a", "you must visit a
// before going to b") orders the two.
bool OrderingBefore(const Command& c) {
  return c.HasAny({"before", "prior"}) &&
         (Negated(c) || c.HasAny({"must", "only", "have", "has", "need",
                                  "needs", "required", "should"}));
}

bool HasOrderedCue(const Command& c) {
  // "b does not proceed a" misspells "precede"; "proceed to b" is a move.
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    if (c.words[i] == "proceed" && c.prop[i + 1] >= 0) return true;
  }
  return c.HasAny({"until",    "till",        "unless",   "only",
                   "never",    "not",         "cannot",   "cant",
                   "dont",     "avoid",       "avoiding", "without",
                   "latter",   "former",      "specific", "away",
                   "bypass",   "strict",      "strictly", "precede",
                   "precedes", "predecessor", "successor"}) ||
         c.HasAnyPhrase({"stay away", "keep away"}) || OrderingBefore(c);
}

bool HasSequenceCue(const Command& c) {
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    if (c.words[i] == "following" && c.prop[i + 1] >= 0 &&
        !(i > 0 && c.words[i - 1] == "the")) {
      return true;
    }
  }
  return c.HasAny({"then",         "after",         "afterwards",   "afterward",
                   "followed",     "finally",       "first",        "order",
                   "next",         "later",         "subsequently", "sequence",
                   "sequentially", "before",        "last",         "lastly",
                   "second",       "third",         "thereafter",   "via",
                   "through",      "consecutively", "successively", "from",
                   "sequential",   "past"}) ||
         c.HasPhrase("by way of") ||
         // ("go back and forth" repeats.)
         (c.HasAnyPhrase({"come back", "go back", "get back", "head back",
                          "and return", "then return"}) &&
          !c.HasPhrase("back and forth"));
}

// For consecutive landmarks of `order`, whether the later one is reached
// "immediately" / "right" / "directly" after the earlier one.
std::vector<bool> ImmediateSteps(const Command& c, const Words& order) {
  std::vector<bool> out(order.size(), false);
  for (std::size_t i = 0; i + 1 < order.size(); ++i) {
    auto it = std::find(c.props.begin(), c.props.end(), order[i + 1]);
    const int next = static_cast<int>(it - c.props.begin());
    for (std::size_t k = 0; k < c.words.size(); ++k) {
      if (c.prop[k] != next) continue;
      for (std::size_t j = k; j-- > 0 && k - j <= 5;) {
        if (c.prop[j] >= 0) {
          break;
        }
        const std::string& w = c.words[j];
        const std::string& next = c.words[j + 1];
        if (w == "immediately" || w == "instantly" ||
            ((w == "directly" || w == "right" || w == "straight") &&
             (next == "after" || next == "afterwards" || next == "away"))) {
          out[i] = true;
        }
      }
      break;
    }
  }
  return out;
}

std::vector<bool> NegatedOnly(const Command& c);

// Every mention of landmark `l` outside a negation follows a permission's
// modal ("then you can go to a"): a place allowed, not a goal.
bool PermittedOnly(const Command& c, std::size_t l) {
  static const std::set<std::string, std::less<>> kModals = {
      "can", "may", "allowed", "free", "permitted"};
  bool permitted = false;
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (c.prop[i] != static_cast<int>(l)) continue;
    bool negated = false, modal = false;
    for (std::size_t k = i; k-- > 0 && i - k <= 5 && c.prop[k] < 0;) {
      negated = negated || IsNegationWord(c.words[k]);
      modal = modal || kModals.count(c.words[k]) > 0;
    }
    if (negated) continue;
    if (!modal || c.HasAny({"must", "need", "have", "should"})) return false;
    permitted = true;
  }
  return permitted;
}

// "go to a or b, then c": a choice, which no pattern has (the datasets'
// "or" lists places avoided: "do not visit b or c before a").
bool ChoiceOfPlaces(const Command& c) {
  for (std::size_t i = 1; i + 1 < c.words.size(); ++i) {
    if (c.words[i] != "or" || c.prop[i - 1] < 0 || c.prop[i + 1] < 0) continue;
    // (The words before the whole list: "do not visit b c d or h"; the
    // denial anywhere in its clause: "do not visit d or h or revisit a".)
    std::size_t first = i - 1;
    while (first > 0 && (c.prop[first - 1] >= 0 || c.words[first - 1] == "or"))
      --first;
    bool denied = false;
    for (std::size_t k = first; k-- > 0;) {
      const std::string& w = c.words[k];
      if (w == "then" || w == "and" || w == "but") break;
      denied = denied || IsNegationWord(w);
    }
    if (!denied) return true;
  }
  return false;
}

// "go to a, but before that, go to b, and avoid c": a place only avoided,
// named once right after its avoidance, with no order after it or avoided
// until the first place visited in order ("..., then b, and avoid c until
// you reach a"), is no step (the split into a mission and an avoidance did
// not apply; "do not go to c until b", "..., then d, never h before d"
// order c and h).
bool OnlyAvoidedPlace(const Command& c) {
  static const std::set<std::string, std::less<>> kOrder = {
      "until", "till", "before", "then", "after", "first", "unless", "once"};
  auto is_order = [](const std::string& w) { return kOrder.count(w) > 0; };
  auto is_prop = [](int q) { return q >= 0; };
  const std::vector<bool> negated_only = NegatedOnly(c);
  for (std::size_t p = 0; p < negated_only.size(); ++p) {
    const int prop = static_cast<int>(p);
    if (!negated_only[p] ||
        std::count(c.prop.begin(), c.prop.end(), prop) != 1) {
      continue;
    }
    const std::size_t at = static_cast<std::size_t>(
        std::find(c.prop.begin(), c.prop.end(), prop) - c.prop.begin());
    bool avoided = false;
    for (std::size_t k = at; k-- > 0 && at - k <= 3 && c.prop[k] < 0;) {
      avoided = avoided || IsNegationWord(c.words[k]);
    }
    if (!avoided) continue;
    const auto after = c.words.begin() + static_cast<std::ptrdiff_t>(at);
    const auto order_word = std::find_if(after, c.words.end(), is_order);
    if (order_word == c.words.end()) return true;
    const auto target = std::find_if(
        c.prop.begin() + (order_word - c.words.begin()), c.prop.end(), is_prop);
    const auto first = std::find_if(c.prop.begin(), c.prop.end(), is_prop);
    if (std::find(c.words.begin(), after, "then") != after &&
        target != c.prop.end() && *target == *first) {
      return true;
    }
  }
  return false;
}

Readings ParseSequence(const Command& c) {
  Words order = TemporalOrder(c);
  if (std::vector<bool> immediate = ImmediateSteps(c, order);
      order.size() > 1 &&
      std::find(immediate.begin(), immediate.end(), true) != immediate.end()) {
    return {{SequencedSteps(order, immediate), 0, "sequenced_visit"},
            {Sequenced(order), -2, "sequenced_visit"}};
  }
  std::string visit = Visit(order);
  std::string seq = Sequenced(order);
  std::string ordered = Ordered(order);
  std::string strict = StrictlyOrdered(order);
  if (order.size() == 1) {
    return {{visit, 0, "visit"}};
  }
  if (ChoiceOfPlaces(c) || (order.size() >= 3 && OnlyAvoidedPlace(c))) {
    return {};
  }
  if (HasAnyOrderCue(c)) {
    return {{visit, 0, "visit"}, {seq, -2.5, "sequenced_visit"}};
  }
  if (HasStrictCue(c)) {
    return {{strict, 0, "strictly_ordered_visit"},
            {ordered, -2, "ordered_visit"}};
  }
  // "go to a but do not go through b first": b is only forbidden before
  // a, never a goal.
  if (HasOrderedCue(c) && order.size() == 2 && Negated(c)) {
    const std::size_t later = static_cast<std::size_t>(
        std::find(c.props.begin(), c.props.end(), order[1]) - c.props.begin());
    if (NegatedOnly(c)[later] || PermittedOnly(c, later)) {
      return {{U(Not(order[1]), order[0]), 0, "past_avoidance"},
              {ordered, -2, "ordered_visit"}};
    }
    // "avoid a and go to b; once there you can go to a": a, avoided and
    // then permitted, is avoided until b.
    const std::size_t earlier = static_cast<std::size_t>(
        std::find(c.props.begin(), c.props.end(), order[0]) - c.props.begin());
    if (PermittedOnly(c, earlier)) {
      return {{U(Not(order[0]), order[1]), 0, "past_avoidance"},
              {ordered, -2, "ordered_visit"}};
    }
  }
  // "avoid a until b, then go to c": a place only avoided before the
  // until is no step of an ordered visit when a step after it follows (the
  // readers' clauses read such a command; "do not visit c until b" alone
  // keeps the datasets' ordered visit, c last).
  const auto until = std::find(c.words.begin(), c.words.end(), "until");
  if (HasOrderedCue(c) && order.size() >= 3 && until != c.words.end() &&
      std::find(until, c.words.end(), "then") != c.words.end()) {
    const std::vector<bool> negated_only = NegatedOnly(c);
    for (auto w = c.words.begin(); w != until; ++w) {
      const int p = c.prop[static_cast<std::size_t>(w - c.words.begin())];
      if (p >= 0 && negated_only[static_cast<std::size_t>(p)]) return {};
    }
  }
  if (HasOrderedCue(c)) {
    return {{ordered, 0, "ordered_visit"},
            {seq, -2, "sequenced_visit"},
            {strict, -2.5, "strictly_ordered_visit"}};
  }
  if (HasSequenceCue(c)) {
    return {{seq, 0, "sequenced_visit"},
            {ordered, -2, "ordered_visit"},
            {visit, -2.5, "visit"}};
  }
  return {{visit, 0, "visit"}, {seq, -2.5, "sequenced_visit"}};
}

// ---------------------------------------------------------------------------
// Two-landmark patterns: reactions, wait, past / future avoidance.

bool HasHoldVerb(const Command& c, int* held) {
  static const std::set<std::string, std::less<>> kHold = {
      "stay",    "stays",  "staying", "remain", "remains", "remaining",
      "hold",    "wait",   "waiting", "leave",  "leaving", "exit",
      "exiting", "linger", "from",    "depart", "idle",    "halt",
      "park",    "on",     "outside"};
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (kHold.count(c.words[i]) == 0) continue;
    if (i + 1 < c.words.size() &&
        (c.words[i + 1] == "away" || c.words[i + 1] == "clear" ||
         c.words[i + 1] == "out" || c.words[i + 1] == "outside" ||
         c.words[i + 1] == "off")) {
      continue;  // "stay away from a", "stay off a": avoidance
    }
    // "never move outside of a" holds a; "stay outside of a" avoids it.
    if (c.words[i] == "outside" && i > 0 &&
        (c.words[i - 1] == "stay" || c.words[i - 1] == "keep" ||
         c.words[i - 1] == "remain" || c.words[i - 1] == "stays")) {
      continue;
    }
    if (c.words[i] == "on" && !(i > 0 && (c.words[i - 1] == "going" ||
                                          c.words[i - 1] == "staying"))) {
      continue;
    }
    if (c.words[i] == "from" &&
        !(c.HasAnyPhrase({"anywhere from", "other place from", "elsewhere from",
                          "place from"}))) {
      continue;
    }
    // "p must hold until q does": the subject of "hold" is what holds.
    if (c.words[i] == "hold" || c.words[i] == "remains" ||
        c.words[i] == "stays") {
      static const std::set<std::string, std::less<>> kModal = {
          "must", "will", "should", "shall", "always",   "still",    "does",
          "to",   "can",  "has",    "have",  "continue", "continues"};
      std::size_t k = i;
      while (k > 0 && kModal.count(c.words[k - 1]) > 0) --k;
      // ("never let any of a, or b, hold" lists what may not hold)
      if (k > 0 && c.prop[k - 1] >= 0 && (k < i || c.words[i] != "hold") &&
          !Negated(c) && !(i + 1 < c.words.size() && c.prop[i + 1] >= 0)) {
        *held = c.prop[k - 1];
        return true;
      }
    }
    // The held landmark follows the verb closely ("stay at a").
    for (std::size_t k = i + 1; k < c.words.size() && k <= i + 4; ++k) {
      if (c.prop[k] >= 0) {
        *held = c.prop[k];
        return true;
      }
    }
  }
  return false;
}

// The landmark introduced by a trigger word ("whenever a", "once you visit
// a", "b after a"), or -1.
int TriggerProp(const Command& c, std::size_t* at = nullptr) {
  static const List kTriggers = {"whenever", "if",      "once",  "after",
                                 "when",     "soon",    "every", "upon",
                                 "each",     "anytime", "since"};
  // "after that", "once this is done": the clause before, no trigger.
  static const List kAnaphora = {"that", "this", "which", "it", "then"};
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (i + 1 < c.words.size() &&
        std::find(kAnaphora.begin(), kAnaphora.end(), c.words[i + 1]) !=
            kAnaphora.end()) {
      continue;
    }
    for (std::string_view t : kTriggers) {
      if (c.words[i] != t) continue;
      int p = c.PropAfter(i);
      if (p >= 0) {
        if (at != nullptr) *at = i;
        return p;
      }
    }
  }
  return -1;
}

// The landmark a negation applies to ("never visit b", "away from b").
int NegatedProp(const Command& c) {
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (!IsNegationWord(c.words[i])) continue;
    for (std::size_t k = i + 1; k < c.words.size() && k <= i + 5; ++k) {
      if (c.prop[k] >= 0) return c.prop[k];
    }
  }
  return -1;
}

std::vector<bool> NegatedOnly(const Command& c);

std::optional<Readings> ParseTwo(const Command& c) {
  if (c.props.size() != 2) return std::nullopt;
  const std::string& p0 = c.props[0];
  const std::string& p1 = c.props[1];
  auto other = [&](int i) { return c.props[1 - i]; };
  // Wait: stay at h until g. A hold without a bound ("go to g but remain
  // on h", "without leaving h") holds throughout instead.
  const bool bounded_hold =
      c.HasAny({"until", "till", "til", "util", "unless", "before", "once",
                "after", "otherwise", "releases", "release"}) ||
      c.HasPhrase("as long as");
  if (int held = -1;
      bounded_hold && HasHoldVerb(c, &held) &&
      (!IsPatrolling(c) || c.HasAny({"until", "till", "unless", "before"}))) {
    const std::string& h = c.props[held];
    const std::string g = other(held);
    // ("stay in h unless g happens", "h remains true unless and until g":
    // g need not come; "you cannot go anywhere from h unless you see g"
    // keeps the datasets' U.)
    if (c.Has("unless") && !Negated(c)) {
      return Readings{{W(h, g), 0, "wait"}, {U(h, g), -2, "wait"}};
    }
    return Readings{{U(h, g), 0, "wait"}, {U(g, h), -3, "wait"}};
  }
  const bool then_cue =
      (c.HasAny({"finally", "first"}) ||
       (c.Has("then") && !c.HasPhrase("only then"))) &&
      !c.HasAny({"whenever", "if", "every", "each", "response"});
  // "go to g but remain on h", "go to g without ever leaving h": h holds
  // throughout the way to g.
  const bool leave_verb =
      c.HasAny({"leave", "leaving", "exit", "exiting", "depart", "outside"});
  if (int held = -1; !bounded_hold && !then_cue && HasHoldVerb(c, &held) &&
                     !IsPatrolling(c) && !HasStrictCue(c) &&
                     (!leave_verb || Negated(c))) {
    const std::string& h = c.props[held];
    const std::string g = other(held);
    return Readings{{And({F(g), G(h)}), 0, "stay_within"},
                    {U(h, g), -2.5, "wait"}};
  }
  if (HasStrictCue(c) || then_cue) return std::nullopt;
  int trigger = TriggerProp(c);
  bool negated = Negated(c);
  if (negated && c.HasAny({"locks", "prevents", "lock", "forbids"})) {
    int t = trigger >= 0 ? trigger : 0;
    return Readings{
        {G(Implies(c.props[t], X(G(Not(other(t)))))), 0, "future_avoidance"}};
  }
  // "b within the next two steps": a bounded response, not "the next".
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    const std::optional<int> n = NumberWord(c.words[i]);
    static const std::set<std::string, std::less<>> kUnit = {
        "steps", "states", "instants", "ticks", "moments", "cycles"};
    if (!n || *n < 2 || *n > 8 || kUnit.count(c.words[i + 1]) == 0 ||
        !c.Has("within")) {
      continue;
    }
    const int t = trigger >= 0 ? trigger : 0;
    return Readings{
        {G(Implies(c.props[t], internal::WithinSteps(other(t), *n))), 0,
         "bounded_reaction"},
        {G(Implies(c.props[t], X(other(t)))), -2.5, "prompt_reaction"}};
  }
  // "b at the same time or in the next step": now or next, no prompt.
  if (c.HasAnyPhrase({"same time or", "same step or", "same state or",
                      "at the latest", "at latest", "or in the step after",
                      "or the step after", "or in the state after",
                      "or the state after", "or the one after"})) {
    return std::nullopt;
  }
  bool prompt =
      c.HasAny({"immediately", "right", "directly", "straight", "instantly",
                "promptly", "previous"}) ||
      c.HasAnyPhrase({"very next", "next time", "next step", "as soon as",
                      "the next", "just one", "one time step"}) ||
      (c.Has("next") && !c.Has("then"));
  bool biconditional =
      c.HasAny({"only", "otherwise", "iff", "without", "before", "previous",
                "prior"}) ||
      c.HasAnyPhrase({"other time", "any other", "other times"});
  if (prompt && negated && !biconditional &&
      !c.HasAnyPhrase({"anywhere but", "anywhere except", "nowhere but",
                       "nowhere else", "anything but", "other than"})) {
    // "do not go to b right after a", "never go directly from a to b":
    // after a, the next step (if any) is not b.
    int t = trigger >= 0 ? trigger : 0;
    return Readings{
        {G(Implies(c.props[t], "N " + Par(Not(other(t))))), 0,
         "prompt_avoidance"},
        {G(Implies(c.props[t], X(other(t)))), -2.5, "prompt_reaction"}};
  }
  if ((prompt && biconditional) ||
      c.HasAnyPhrase({"other time", "any other time", "other times"})) {
    int t = trigger >= 0 ? trigger : 0;
    // "a right before b": the earlier landmark triggers.
    if (int k = c.Find({"before"}); k >= 0 && trigger < 0) {
      int before = c.PropBefore(static_cast<std::size_t>(k));
      if (before >= 0) t = before;
    }
    return Readings{
        {G(Iff(c.props[t], X(other(t)))), 0, "bound_delay"},
        {G(Implies(c.props[t], X(other(t)))), -2, "prompt_reaction"},
        {G(Iff(other(t), X(c.props[t]))), -3, "bound_delay"}};
  }
  // "in the next step a holds, and later b": a next step with no
  // condition is no reaction ("go to b immediately afterwards" is one).
  const bool reaction_cue =
      trigger >= 0 ||
      c.HasAny({"follow", "followed", "follows", "responds", "response",
                "reaction", "triggers", "causes", "succeeded", "preceded",
                "implies", "immediately", "right", "directly", "straight",
                "instantly", "promptly", "means"});
  // (A property whose reaction has a second time, "if a holds then in the
  // next state a is false and eventually b holds", is the reader's.)
  const bool second_time =
      c.HasAny({"true", "false", "holds"}) &&
      c.HasAny({"eventually", "until", "later", "finally", "always"});
  if (prompt && reaction_cue && !second_time) {
    int t = trigger >= 0 ? trigger : 0;
    return Readings{
        {G(Implies(c.props[t], X(other(t)))), 0, "prompt_reaction"},
        {G(Iff(c.props[t], X(other(t)))), -2, "bound_delay"},
        {G(Implies(c.props[t], F(other(t)))), -2.5, "delayed_reaction"}};
  }
  bool future_cue =
      c.HasAny({"afterward", "afterwards", "anymore", "locks", "prevents",
                "thereafter", "onwards", "onward"}) ||
      c.HasAnyPhrase({"any more", "after that", "from then", "ever again",
                      "no longer", "for all time", "from that"});
  const bool event = c.HasAny(
      {"see",       "sees",      "seeing",  "seen",     "observe",  "observes",
       "observed",  "observing", "occur",   "occurs",   "occurred", "occured",
       "occurring", "happen",    "happens", "happened", "arrive",   "arrives",
       "appears",   "detected",  "spotted"});
  // "go to a before going to b" is a sequence; a negated or observed
  // "before" ("do not reach b before a", "see b before going to a")
  // orders.
  bool until_cue =
      c.HasAny({"until", "till", "unless", "til", "util"}) ||
      (OrderingBefore(c) ||
       (c.HasAny({"prior", "before"}) && event &&
        // ("go to c, but see a before that": a sequence)
        !c.HasAnyPhrase({"before that", "before this", "before it"}))) ||
      c.HasAnyPhrase({"without visiting", "without going", "without reaching",
                      "without first", "without having"}) ||
      (c.Has("only") && c.HasAny({"after", "then", "if", "once"}));
  auto future = [&](int forbidden) {
    int t = 1 - forbidden;
    return Readings{
        {G(Implies(c.props[t], X(G(Not(c.props[forbidden]))))), 0,
         "future_avoidance"},
        {U(Not(c.props[t]), c.props[forbidden]), -3, "past_avoidance"},
        {G(Implies(c.props[forbidden], X(G(Not(c.props[t]))))), -3,
         "future_avoidance"}};
  };
  if (negated && future_cue) {
    int forbidden = NegatedProp(c);
    if (trigger >= 0) forbidden = 1 - trigger;
    if (forbidden < 0) forbidden = 1;
    // "visit a, and afterwards avoid b": a is a goal, b avoided from it on.
    if (trigger < 0 && OpensWithMotionVerb(c)) {
      const std::string& goal = c.props[1 - forbidden];
      Readings r{{F(And({goal, X(G(Not(c.props[forbidden])))})), 0,
                  "visit_then_avoid"}};
      for (Reading& alt : future(forbidden)) {
        alt.score -= 2;
        r.push_back(std::move(alt));
      }
      return r;
    }
    return future(forbidden);
  }
  if (until_cue) {
    // The enabling landmark comes first in the temporal order.
    Words order = TemporalOrder(c);
    int enabler = order[0] == c.props[0] ? 0 : 1;
    const std::string& e = c.props[enabler];
    const std::string f = other(enabler);
    bool permission = c.HasAny({"can", "cannot", "cant", "allowed", "may",
                                "permitted", "avoid", "able"});
    // ("without first passing a", "do not first go to a": no visit first)
    const bool denied_first =
        c.HasAnyPhrase({"without first", "not first", "never first",
                        "dont first", "nor first"});
    bool sequence =
        c.HasAny({"then", "finally"}) ||
        (c.Has("first") && c.words.back() != "first" && !denied_first);
    // "visit f but do not visit f before e": f is itself a goal.
    if (OpensWithMotionVerb(c)) {
      for (std::size_t i = 0; i < c.words.size(); ++i) {
        if (IsNegationWord(c.words[i])) break;
        if (c.prop[i] >= 0 && c.props[c.prop[i]] == f) sequence = true;
      }
    }
    // ("do not enter f before e, and make sure you get to f": f also a
    // goal after the denial.)
    if (negated) {
      static const std::set<std::string, std::less<>> kGoals = {
          "visit", "go", "get", "reach", "enter", "head", "arrive", "make"};
      const int fp = 1 - enabler;
      const auto last = std::find(c.prop.rbegin(), c.prop.rend(), fp);
      const std::size_t at = static_cast<std::size_t>(c.prop.rend() - last) - 1;
      bool goal = false, denied = false;
      for (std::size_t k = at; k-- > 0 && at - k <= 5 && c.prop[k] < 0;) {
        denied = denied || IsNegationWord(c.words[k]);
        goal = goal || kGoals.count(c.words[k]) > 0;
      }
      goal = goal && !denied;
      // (After the enabler: the visit the denial delays.)
      const auto enabler_at = std::find(c.prop.begin(), c.prop.end(), enabler);
      if (goal && enabler_at != c.prop.end() &&
          static_cast<std::size_t>(enabler_at - c.prop.begin()) < at) {
        sequence = true;
      }
    }
    Readings past{{U(Not(f), e), 0, "past_avoidance"},
                  {Ordered({e, f}), -2, "ordered_visit"}};
    Readings ordered{{Ordered({e, f}), 0, "ordered_visit"},
                     {U(Not(f), e), -2, "past_avoidance"}};
    // "…, then you can proceed to f": a permission sets no goal.
    const bool obliged = c.HasAny({"must", "have", "has", "need", "should"});
    if ((event || permission || negated) &&
        (!sequence || (permission && !obliged))) {
      return past;
    }
    if (HasStrictCue(c)) {
      return Readings{{StrictlyOrdered({e, f}), 0, "strictly_ordered_visit"},
                      {Ordered({e, f}), -2, "ordered_visit"}};
    }
    return ordered;
  }
  if (negated && (trigger >= 0)) {
    // A landmark that is also visited later is ordered, not banned.
    if (!NegatedOnly(c)[static_cast<std::size_t>(1 - trigger)]) {
      return ParseSequence(c);
    }
    return future(1 - trigger);
  }
  bool delayed_cue =
      c.HasAny({"whenever", "if", "every", "each", "response", "means",
                "anytime", "respond", "react"}) ||
      // "visit a and later b" is a sequence; "if a, then b later" and
      // "you can visit a but you have to visit b later" react.
      (c.HasAny({"later", "future"}) &&
       (trigger >= 0 || c.HasAny({"can", "may", "have", "has", "must", "should",
                                  "need", "required"}))) ||
      (c.Has("once") && !HasStrictCue(c) &&
       !c.HasAnyPhrase({"least once", "most once", "exactly once"})) ||
      ((c.HasAny({"must", "should", "need", "required"}) ||
        c.HasAnyPhrase({"have to", "has to"})) &&
       c.Has("after") && !c.HasAny({"then", "first"}));
  if (delayed_cue && !negated && trigger >= 0) {
    // "go to a and move on to b once you have been to a": a was already
    // asked for, so this is a sequence, not a standing reaction.
    std::size_t at = 0;
    TriggerProp(c, &at);
    auto first = std::find(c.prop.begin(), c.prop.end(), trigger);
    if (static_cast<std::size_t>(first - c.prop.begin()) < at) {
      return ParseSequence(c);
    }
  }
  if (delayed_cue && !negated) {
    int t = trigger >= 0 ? trigger : 0;
    return Readings{
        {G(Implies(c.props[t], F(other(t)))), 0, "delayed_reaction"},
        {Sequenced({c.props[t], other(t)}), -2.5, "sequenced_visit"},
        {G(Implies(other(t), F(c.props[t]))), -3, "delayed_reaction"}};
  }
  (void)p0;
  (void)p1;
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Avoidance clauses: landmarks mentioned only under a negation.

std::vector<bool> NegatedOnly(const Command& c) {
  static const std::set<std::string, std::less<>> kBreak = {
      "then", "while",   "but",      "after",   "before", "until",
      "till", "finally", "also",     "first",   "later",  "once",
      "when", "if",      "whenever", "however", "so",     "instead"};
  // A new verb phrase after an avoided landmark list ends the scope.
  static const std::set<std::string, std::less<>> kVerbs = {
      "visit", "go",       "reach", "head",  "move",    "travel",
      "fly",   "navigate", "drive", "walk",  "proceed", "advance",
      "get",   "return",   "come",  "enter", "arrive"};
  std::vector<int> positive(c.props.size(), 0);
  std::vector<int> negative(c.props.size(), 0);
  bool in_scope = false;
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    if (IsNegationWord(w) ||
        (w == "but" && i > 0 && c.words[i - 1] == "anywhere")) {
      in_scope = true;
      continue;
    }
    if (c.prop[i] >= 0) {
      // "avoid going to a through b": a is the goal of the avoided way.
      const bool target =
          in_scope && i + 2 < c.words.size() &&
          (c.words[i + 1] == "through" || c.words[i + 1] == "via") &&
          c.prop[i + 2] >= 0;
      (in_scope && !target ? negative : positive)[c.prop[i]]++;
      continue;
    }
    // ("without first passing a": the negation's own "first")
    const bool negated_first =
        w == "first" && i > 0 && IsNegationWord(c.words[i - 1]);
    if (in_scope && kBreak.count(w) > 0 && !negated_first) in_scope = false;
    if (in_scope && kVerbs.count(w) > 0) {
      bool seen_prop = false;
      for (std::size_t k = i; k-- > 0 && !IsNegationWord(c.words[k]);) {
        seen_prop = seen_prop || c.prop[k] >= 0;
      }
      if (seen_prop) in_scope = false;
    }
  }
  std::vector<bool> out(c.props.size());
  for (std::size_t k = 0; k < c.props.size(); ++k) {
    out[k] = negative[k] > 0 && positive[k] == 0;
  }
  return out;
}

// The words [from, to) of `c` as a command of their own, keeping as
// landmarks only those with `keep` (all when null), renumbered.
Command Sub(const Command& c, std::size_t from, std::size_t to,
            const std::vector<bool>* keep) {
  Command r;
  r.words.assign(c.words.begin() + from, c.words.begin() + to);
  std::map<int, int> remap;
  for (std::size_t i = from; i < to; ++i) {
    const int p = c.prop[i];
    if (p < 0 || (keep != nullptr && !(*keep)[p])) {
      r.prop.push_back(-1);
      continue;
    }
    auto it = remap.find(p);
    if (it == remap.end()) {
      it = remap.emplace(p, static_cast<int>(r.props.size())).first;
      r.props.push_back(c.props[p]);
    }
    r.prop.push_back(it->second);
  }
  return r;
}

Command Restrict(const Command& c, const std::vector<bool>& keep) {
  return Sub(c, 0, c.words.size(), &keep);
}

std::optional<Readings> ParseCommand(const Command& c, bool allow_split);

// "avoid going to a through b", "never go through b to a": the negation
// governs a way to a goal ("go to a but never through b" forbids b). The
// landmark of the way (b), or -1.
int AvoidedRouteVia(const Command& c) {
  if (c.props.size() != 2 || c.HasAny({"or", "and", "nor"})) return -1;
  std::size_t i = 0;
  while (i < c.words.size() && !IsNegationWord(c.words[i])) ++i;
  bool to = false;
  int via = -1;
  for (; i < c.words.size(); ++i) {
    to = to || c.words[i] == "to";
    if (via < 0 && (c.words[i] == "through" || c.words[i] == "via")) {
      via = c.PropAfter(i);
    }
  }
  return to ? via : -1;
}

Readings ParseSimple(const Command& c) {
  if (auto r = ParseRestricted(c)) return *r;
  if (const int via = AvoidedRouteVia(c); via >= 0 && Negated(c)) {
    return {{U(Not(c.props[via]), c.props[1 - via]), 0, "past_avoidance"},
            {GlobalAvoidance(c.props), -2, "global_avoidance"}};
  }
  int held = -1;
  bool wait = c.props.size() == 2 && HasHoldVerb(c, &held) &&
              c.HasAny({"until", "till", "unless", "before", "til", "util"});
  if (IsPatrolling(c) && !wait) {
    return {{Patrolling(c.props), 0, "patrolling"},
            {Visit(c.props), -3, "visit"}};
  }
  if (auto r = ParseTwo(c)) return *r;
  bool relation =
      c.HasAnyPhrase({"without visiting", "without going", "without reaching",
                      "without first", "without having"}) ||
      c.HasAny({"until",       "till",     "before", "after",    "then",
                "order",       "sequence", "turn",   "skipping", "prior",
                "first",       "unless",   "when",   "whenever", "if",
                "immediately", "next",     "later",  "only",     "once",
                "followed",    "finally"});
  if (Negated(c) && !relation) {
    return {{GlobalAvoidance(c.props), 0, "global_avoidance"}};
  }
  return ParseSequence(c);
}

std::optional<Readings> ParseCommand(const Command& c, bool allow_split) {
  if (c.props.empty()) return std::nullopt;
  const bool relation =
      c.HasAny({"until",    "till",        "til",       "util",       "before",
                "after",    "once",        "prior",     "unless",     "when",
                "whenever", "if",          "afterward", "afterwards", "anymore",
                "since",    "leave",       "exit",      "stay",       "remain",
                "only",     "immediately", "right",     "next",       "locks",
                "prevents", "otherwise",   "latter",    "former",     "through",
                "revisit",  "return",      "returning", "again",      "leaving",
                "exiting",  "outside"});
  // "do not enter b first" forbids b before the goal: no split.
  const bool forbidden_first = NegatedWord(c, {"first"}, 5);
  if (allow_split && !relation && !forbidden_first && c.props.size() >= 2 &&
      Negated(c)) {
    std::vector<bool> neg_only = NegatedOnly(c);
    std::size_t n_neg = static_cast<std::size_t>(
        std::count(neg_only.begin(), neg_only.end(), true));
    if (n_neg > 0 && n_neg < c.props.size()) {
      std::vector<bool> keep(neg_only.size());
      for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = !neg_only[k];
      Command main = Restrict(c, keep);
      // The avoidance clause is read separately; its negation must not
      // colour the main clause ("go to a then b but never c").
      // (Nor must its time: "avoid a at all times and reach b" reaches b
      // once.)
      static const std::set<std::string, std::less<>> kTime = {
          "always", "forever", "ever", "constantly", "all", "times", "time"};
      for (std::size_t i = 0; i < main.words.size(); ++i) {
        if (!IsNegationWord(main.words[i])) continue;
        main.words[i] = "~";
        if (i > 0 &&
            (main.words[i - 1] == "always" || main.words[i - 1] == "ever" ||
             main.words[i - 1] == "also")) {
          main.words[i - 1] = "~";
        }
        for (std::size_t j = i + 1; j < main.words.size() && j <= i + 6; ++j) {
          const std::string& w = main.words[j];
          if (w == "and" || w == "then" || w == "but" || w == "or") break;
          if (kTime.count(w) > 0) main.words[j] = "~";
        }
      }
      // The main clause must itself be a positive mission.
      Words avoided;
      for (std::size_t k = 0; k < neg_only.size(); ++k) {
        if (neg_only[k]) avoided.push_back(c.props[k]);
      }
      Readings main_readings;
      if (IsPatrolling(main)) {
        main_readings = {{Patrolling(main.props), 0, "patrolling"}};
      } else if (main.props.size() == 1) {
        if (auto r = ParseRestricted(main))
          main_readings = *r;
        else
          main_readings = {{Visit(main.props), 0, "visit"}};
      } else {
        main_readings = ParseSequence(main);
      }
      Readings out;
      std::string avoid = GlobalAvoidance(avoided);
      for (const Reading& r : main_readings) {
        out.push_back({And({r.formula, avoid}), r.score,
                       r.pattern + "+global_avoidance"});
      }
      // The reading that ignores the split stays in the list.
      for (Reading r : ParseSimple(c)) {
        r.score -= 2.5;
        out.push_back(std::move(r));
      }
      return out;
    }
  }
  return ParseSimple(c);
}

// "<mission> but <negated clause>" ("visit a and b but do not go to c
// until you visit a"): two clauses, read separately and conjoined. Only
// when the second clause starts with a negation and both name landmarks.
std::optional<Readings> ParseButClause(const Command& c) {
  const int but = c.Find({"but"});
  if (but <= 0) return std::nullopt;
  // "but (please) (you) (do|should|must) not ...".
  std::size_t neg = static_cast<std::size_t>(but) + 1;
  while (neg < c.words.size() &&
         (c.words[neg] == "please" || c.words[neg] == "you" ||
          c.words[neg] == "do" || c.words[neg] == "should" ||
          c.words[neg] == "must")) {
    ++neg;
  }
  if (neg + 1 >= c.words.size() || !IsNegationWord(c.words[neg])) {
    return std::nullopt;
  }
  // "but not until / through a" qualifies the mission's own order, and a
  // second clause that goes on with the sequence ("and then", "finally"),
  // refers back ("after that") or sets a condition is part of one pattern:
  // no split.
  static const std::set<std::string, std::less<>> kQualifier = {
      "until", "till", "through", "before", "after", "via", "passing"};
  if (kQualifier.count(c.words[neg + 1]) > 0) return std::nullopt;
  const Command first = Sub(c, 0, static_cast<std::size_t>(but), nullptr);
  const Command second =
      Sub(c, static_cast<std::size_t>(but) + 1, c.words.size(), nullptr);
  if (first.props.empty() || second.props.empty() ||
      second.HasAny({"then", "finally", "if", "first", "revisit", "revisiting",
                     "but", "afterwards", "afterward"}) ||
      second.HasAnyPhrase(
          {"after that", "after this", "after it", "after which"})) {
    return std::nullopt;
  }
  auto a = ParseCommand(first, true);
  auto b = ParseCommand(second, true);
  if (!a || a->empty() || !b || b->empty()) return std::nullopt;
  return Readings{{And({a->front().formula, b->front().formula}),
                   a->front().score + b->front().score + 1.0,
                   a->front().pattern + "+" + b->front().pattern}};
}

// The lifted words, lower case, with a caller's punctuation (",", ";",
// ".", ":", "!", "?") as "," tokens.
std::vector<std::string> WordsAndBreaks(std::string_view lifted_text) {
  std::vector<std::string> words;
  std::string w;
  for (char ch : lifted_text) {
    const bool mark = ch == ',' || ch == ';' || ch == '.' || ch == ':' ||
                      ch == '!' || ch == '?';
    if (std::isspace(static_cast<unsigned char>(ch)) || mark) {
      if (!w.empty()) words.push_back(std::move(w));
      w.clear();
      if (mark) words.emplace_back(",");
    } else {
      w.push_back(
          static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
    }
  }
  if (!w.empty()) words.push_back(std::move(w));
  return words;
}

// Words of a mission or of the Lang2LTL templates: a move, an event met,
// a count of visits.
bool MissionWords(const std::vector<std::string>& words) {
  static const std::set<std::string, std::less<>> kMission = {
      "go",     "visit",   "reach",    "head",     "move",    "navigate",
      "return", "come",    "travel",   "fly",      "drive",   "walk",
      "enter",  "leave",   "stay",     "avoid",    "proceed", "get",
      "find",   "explore", "patrol",   "wait",     "remain",  "keep",
      "pass",   "visited", "reached",  "visiting", "visits",  "passes",
      "see",    "seeing",  "observe",  "happens",  "happen",  "occurs",
      "occur",  "locks",   "prevents", "response", "only",    "allowed"};
  return std::any_of(words.begin(), words.end(), [](const std::string& w) {
    return kMission.count(w) > 0;
  });
}

// "a holds until b is true", "if you win a then you are b", "if a holds
// then b is true": a statement about values, no mission. The Lang2LTL
// patterns are missions ("if you visit a then go to b"; "if a happens only
// and only then is b allowed to happen next" is one of them), so none of
// them reads such a command.
bool StatesValues(const std::vector<std::string>& words) {
  if (words.empty() || MissionWords(words)) return false;
  static const std::set<std::string, std::less<>> kValue = {
      "true", "false", "holds", "hold", "forever"};
  static const std::set<std::string, std::less<>> kCopula = {
      "is", "are", "be", "was", "were", "becomes", "become"};
  const auto has = [&](auto first, const auto& set) {
    return std::any_of(first, words.end(),
                       [&](const std::string& w) { return set.count(w) > 0; });
  };
  if (has(words.begin(), kValue)) return true;
  // (A condition's consequent may state its value with a copula alone:
  // "if you win a then you are b".)
  const auto then = std::find(words.begin(), words.end(), "then");
  return (words[0] == "if" || words[0] == "when") && then != words.end() &&
         has(then + 1, kCopula);
}

// "if a is not true, go to b", "when a is false, then ...": a condition that
// denies its placeholder. The Lang2LTL patterns negate consequents only
// ("if you visit a, do not visit b"), so none of them reads such a command.
bool NegatedCondition(const std::vector<std::string>& words,
                      std::span<const std::string> placeholders) {
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (words[i] != "if" && words[i] != "when" && words[i] != "whenever") {
      continue;
    }
    // (Only a condition that visibly ends, at a comma, "then" or an order
    // right after the condition's last word ("if a is not true go to b"):
    // "if you go to a you can never go to b" runs on into its consequent.)
    static const std::set<std::string, std::less<>> kOrder = {
        "go",       "head",  "return", "fly",    "move",
        "navigate", "drive", "walk",   "proceed"};
    static const std::set<std::string, std::less<>> kClauseEnd = {
        "true", "false", "hold", "holds", "on", "off", "open", "closed"};
    auto ends = [&](std::size_t k) {
      if (words[k] == "," || words[k] == "then") return true;
      const std::string& prev = words[k - 1];
      return kOrder.count(words[k]) > 0 &&
             (kClauseEnd.count(prev) > 0 ||
              std::find(placeholders.begin(), placeholders.end(), prev) !=
                  placeholders.end());
    };
    bool negation = false;
    bool placeholder = false;
    std::size_t k = i + 1;
    for (; k < words.size() && !ends(k); ++k) {
      negation = negation || IsNegationWord(words[k]) || words[k] == "false";
      placeholder =
          placeholder || std::find(placeholders.begin(), placeholders.end(),
                                   words[k]) != placeholders.end();
    }
    return negation && placeholder && k + 1 < words.size();
  }
  return false;
}

// "if the system starts in a, …", "if initially a holds, …": a condition
// on the first step. The Lang2LTL patterns' conditions react at every
// step, so none of them reads such a command.
bool StartsInAState(const std::vector<std::string>& words) {
  if (words.empty() || (words[0] != "if" && words[0] != "when")) return false;
  static const std::set<std::string, std::less<>> kStart = {
      "starts", "start", "initially", "initial"};
  for (const std::string& w : words) {
    if (w == "," || w == "then") return false;
    if (kStart.count(w) > 0) return true;
  }
  return false;
}

}  // namespace

namespace internal {

Readings ReadPatterns(std::string_view lifted_text,
                      std::span<const std::string> placeholders) {
  std::vector<std::string> words = WordsAndBreaks(lifted_text);
  // A short denial of its own before a comma denies no landmark: "don't
  // move, stay in a", "no, go to b".
  if (const auto comma = std::find(words.begin(), words.end(), ",");
      comma != words.end() && comma != words.begin() &&
      comma - words.begin() <= 3 && IsNegationWord(words.front()) &&
      std::none_of(words.begin(), comma, [&](const std::string& w) {
        return std::find(placeholders.begin(), placeholders.end(), w) !=
               placeholders.end();
      })) {
    words.erase(words.begin(), comma + 1);
  }
  if (NegatedCondition(words, placeholders) || StatesValues(words) ||
      StartsInAState(words)) {
    return {};
  }
  // The patterns read the words alone: a caller's commas and stops
  // separate words like spaces.
  Command c;
  std::copy_if(words.begin(), words.end(), std::back_inserter(c.words),
               [](const std::string& w) { return w != ","; });
  // The phrasal verb "put (a) away" stores a thing; its "away" is no
  // avoidance ("stay away from a").
  for (std::size_t i = 1; i < c.words.size(); ++i) {
    if (c.words[i] != "away") continue;
    for (std::size_t k = i; k-- > 0 && i - k <= 2;) {
      const std::string& v = c.words[k];
      if (v == "put" || v == "puts" || v == "putting") {
        c.words[i] = "aside";
        break;
      }
    }
  }
  for (const std::string& w : c.words) {
    auto it = std::find(placeholders.begin(), placeholders.end(), w);
    if (it == placeholders.end()) {
      c.prop.push_back(-1);
      continue;
    }
    auto seen = std::find(c.props.begin(), c.props.end(), w);
    c.prop.push_back(static_cast<int>(seen - c.props.begin()));
    if (seen == c.props.end()) c.props.push_back(w);
  }
  if (c.props.empty()) return {};
  std::optional<Readings> readings = ParseCommand(c, true);
  if (auto split = ParseButClause(c)) {
    if (!readings) readings.emplace();
    readings->insert(readings->begin(), split->begin(), split->end());
  }
  if (!readings) return {};
  std::stable_sort(
      readings->begin(), readings->end(),
      [](const Reading& a, const Reading& b) { return a.score > b.score; });
  return *readings;
}

}  // namespace internal

namespace {

Result<std::vector<Candidate>> TranslateStatement(
    std::string_view lifted_text, std::span<const std::string> placeholders,
    const TranslatorWeights& weights) {
  auto pool = PoolCandidates(lifted_text, placeholders);
  if (!pool) return Unexpected(pool.error());
  std::vector<Candidate> out;
  out.reserve(pool->size());
  for (PooledCandidate& c : *pool) {
    out.push_back({std::move(c.formula), weights.Score(c.features),
                   std::move(c.pattern)});
  }
  std::stable_sort(
      out.begin(), out.end(),
      [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return out;
}

}  // namespace

Result<std::vector<Candidate>> TranslateLifted(
    std::string_view lifted_text, std::span<const std::string> placeholders,
    const TranslatorWeights& weights) {
  const std::string text = internal::WithoutRestatedClauses(
      internal::WithoutSelfCorrections(lifted_text, placeholders),
      placeholders);
  const std::vector<std::string> statements =
      internal::SplitStatements(text, placeholders);
  if (statements.size() == 1) {
    return TranslateStatement(text, placeholders, weights);
  }
  // Statements are conjoined: every statement's best reading, then each
  // statement in turn at each of its other readings.
  std::vector<std::vector<Candidate>> parts;
  for (const std::string& st : statements) {
    auto part = TranslateStatement(st, placeholders, weights);
    if (!part) return Unexpected(part.error());
    parts.push_back(std::move(*part));
  }
  auto conjoined = [&](std::size_t statement, std::size_t choice) {
    Candidate c;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const Candidate& p = parts[i][i == statement ? choice : 0];
      c.formula += (i == 0 ? "(" : " & (") + p.formula + ")";
      c.score += p.score;
      c.pattern += (i == 0 ? "" : " . ") + p.pattern;
    }
    return c;
  };
  constexpr std::size_t kMaxCandidates = 32;
  std::vector<Candidate> out{conjoined(0, 0)};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t j = 1; j < parts[i].size() && out.size() < kMaxCandidates;
         ++j) {
      out.push_back(conjoined(i, j));
    }
  }
  std::stable_sort(
      out.begin(), out.end(),
      [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return out;
}

Result<std::vector<Candidate>> TranslateLifted(
    std::string_view lifted_text, std::span<const std::string> placeholders) {
  return TranslateLifted(lifted_text, placeholders, ShippedTranslatorWeights());
}

std::vector<std::size_t> SampleCandidates(std::span<const Candidate> candidates,
                                          std::size_t n, double temperature,
                                          std::uint64_t seed) {
  SELP_THROW_UNLESS(!candidates.empty());
  std::vector<std::size_t> out;
  out.reserve(n);
  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    if (candidates[i].score > candidates[best].score) best = i;
  }
  if (temperature <= 0) {
    out.assign(n, best);
    return out;
  }
  std::vector<double> weights;
  double total = 0;
  for (const Candidate& cand : candidates) {
    double w = std::exp((cand.score - candidates[best].score) / temperature);
    weights.push_back(w);
    total += w;
  }
  std::uint64_t state = seed;
  auto next = [&state] {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  for (std::size_t k = 0; k < n; ++k) {
    double u = static_cast<double>(next() >> 11) * 0x1.0p-53 * total;
    std::size_t pick = candidates.size() - 1;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      if (u < weights[i]) {
        pick = i;
        break;
      }
      u -= weights[i];
    }
    out.push_back(pick);
  }
  return out;
}

}  // namespace selp::translate
