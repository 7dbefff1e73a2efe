// The compositional reader (docs/translate.md, "How the reader reads a
// command"): words -> clauses and connectives -> a tree with scope -> a
// mission (a sequence of steps plus standing constraints) -> formulas.
#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "formula_text.h"
#include "lexicon.h"
#include "readers.h"

namespace selp::translate::internal {
namespace {

using WordSet = std::set<std::string, std::less<>>;

enum class Conn {
  kNone,  // a clause, not a connective
  kAnd,
  kOr,  // "either a holds infinitely often or b holds next"
  kThen,
  kBefore,
  kAfter,
  kUntil,
  kUnless,
  kIf,
  kWhenever,
  kWhile,  // "a never holds while b holds": at every step, at that step
  kWhen,
  kOnce,
  kOnlyAfter,
  kOnlyIf,  // "a holds only if b holds": a -> b
  kIff,     // "a holds exactly when b holds": a <-> b
  kOtherwise,
  kWithout,
  kResult,      // between a leading condition and what it conditions
  kImplies,     // "a implies b": a -> b
  kRelease,     // "b releases a": b R a
  kReleasedBy,  // "a holds up to and including b": b R a
};

// A condition read at every step by its very word ("whenever", "while").
bool EveryStep(Conn c) { return c == Conn::kWhenever || c == Conn::kWhile; }

bool IsPrefixable(Conn c) {
  return c == Conn::kIf || c == Conn::kWhenever || c == Conn::kWhile ||
         c == Conn::kWhen || c == Conn::kOnce || c == Conn::kAfter ||
         c == Conn::kBefore || c == Conn::kUntil || c == Conn::kUnless ||
         c == Conn::kOnlyAfter;
}

// What joins a leading condition's own clauses ("if a holds or b holds,
// then ...", "if a holds until b holds, then ...").
bool ConditionJoin(Conn c) {
  return c == Conn::kOr || c == Conn::kUntil || c == Conn::kUnless;
}

// One clause (conn == kNone) or one connective.
struct Item {
  Conn conn{Conn::kNone};
  Words words;
  std::vector<int> atom;  // per word: index into atoms, or -1
  Words atoms;            // distinct placeholders, by first appearance
  bool implicit{false};   // split at a verb, not at a connective word
  bool immediate{false};  // "right after"
  bool persist{false};    // "... and stay there": the last place for good
  bool anchored{false};   // "after which ...": from the previous step on
  bool strict{false};     // "strictly after"
  bool apart{false};      // ", and" between two properties, side by side
  bool exact{false};      // kIff of "exactly when": at every step
  bool weak{false};       // kUntil whose end need not come
};

const WordSet& NegationWords() {
  static const WordSet k = {
      "never",   "not",       "no",       "dont",      "doesnt",     "cannot",
      "cant",    "avoid",     "avoiding", "avoided",   "avoids",     "shouldnt",
      "mustnt",  "wont",      "nowhere",  "forbidden", "prohibited", "banned",
      "nor",     "neither",   "refrain",  "isnt",      "arent",      "none",
      "evade",   "evading",   "shun",     "bypass",    "bypassing",  "away",
      "stayout", "impossible"};
  return k;
}
const WordSet& OnsetWords() {
  static const WordSet k = {
      "go",    "visit",   "reach",    "avoid",  "avoiding", "never",
      "do",    "dont",    "stay",     "keep",   "always",   "make",
      "head",  "move",    "navigate", "travel", "return",   "come",
      "enter", "remain",  "wait",     "patrol", "drive",    "fly",
      "walk",  "proceed", "ensure",   "find",   "hover",    "park",
      "land",  "you",     "please",   "must",   "should",   "eventually"};
  return k;
}
const WordSet& MotionWords() {
  static const WordSet k =
      {
          "go",       "goes",       "going",    "visit",      "visiting",
          "visited",  "reach",      "reached",  "reaching",   "move",
          "moving",   "head",       "heading",  "navigate",   "navigating",
          "travel",   "traveling",  "enter",    "entering",   "arrive",
          "arriving", "get",        "drive",    "fly",        "walk",
          "find",     "come",       "pass",     "passing",    "touch",
          "touching", "approach",   "return",   "proceed",    "way",
          "stop",     "explore",    "continue", "continuing", "take",
          "taking",   "ride",       "riding",   "use",        "using",
          "patrol",   "patrolling", "land",     "cross",      "swing",
          "swinging", "foot"};  // ("set foot in a"; "the landing gear": a noun)
  return k;
}
// A value kept from a step on: "and stays true".
const WordSet& HoldWords() {
  static const WordSet k = {"stays", "remains", "stay", "remain"};
  return k;
}

const WordSet& StateWords() {
  static const WordSet k = {
      "holds",    "hold",     "true",         "happens",  "happen",  "occurs",
      "occur",    "is",       "are",          "be",       "becomes", "become",
      "observed", "seen",     "detected",     "answered", "granted", "issued",
      "raised",   "set",      "on",           "high",     "active",  "enabled",
      "sent",     "received", "acknowledged", "served",   "false",   "off",
      "low",      "valid",    "ready",        "done",     "busy",    "open",
      "closed",   "happened", "occurred",     "held",     "was",     "were",
      "became",   "holding"};
  return k;
}

// The verbs relating two properties ("b precedes a", "a leads to b").
const WordSet& RelationWords() {
  static const WordSet k = {"precedes", "precede", "preceded", "responds",
                            "respond",  "follows", "follow",   "implies",
                            "leads",    "lead",    "causes",   "cause",
                            "triggers", "trigger", "results"};
  return k;
}

// The modals of a permission ("you may go to b", "you can stay at a").
const WordSet& PermissionWords() {
  static const WordSet k = {"may", "can", "could", "allowed", "permitted"};
  return k;
}

// A clause stating a property of states ("b is true", "c holds
// eventually"), no motion and no later step.
bool StatesAProperty(const Words& words) {
  static const WordSet kLater = {"then",      "later",   "afterwards",
                                 "afterward", "finally", "next"};
  bool state = false;
  for (const std::string& w : words) {
    if (MotionWords().count(w) > 0 || kLater.count(w) > 0) return false;
    state = state || StateWords().count(w) > 0;
  }
  return state;
}

bool HasAny(const Item& c, const WordSet& ws) {
  return std::any_of(c.words.begin(), c.words.end(),
                     [&](const std::string& w) { return ws.count(w) > 0; });
}
// Where `phrase` (`*length` words) starts in `c`, if it is there.
std::optional<std::size_t> FindPhrase(const Item& c, std::string_view phrase,
                                      std::size_t* length = nullptr) {
  std::istringstream in{std::string(phrase)};
  Words p;
  for (std::string w; in >> w;) p.push_back(w);
  if (length != nullptr) *length = p.size();
  for (std::size_t i = 0; i + p.size() <= c.words.size(); ++i) {
    if (std::equal(p.begin(), p.end(), c.words.begin() + i)) return i;
  }
  return std::nullopt;
}
bool HasPhrase(const Item& c, std::string_view phrase) {
  return FindPhrase(c, phrase).has_value();
}
bool HasAnyPhrase(const Item& c, std::initializer_list<std::string_view> ps) {
  return std::any_of(ps.begin(), ps.end(),
                     [&](std::string_view p) { return HasPhrase(c, p); });
}

// "b must occur", "which it must", "which it eventually does": a remark
// that the end of an until comes.
bool SaysItComes(const Item& c) {
  return !HasAny(c, NegationWords()) &&
         (HasAnyPhrase(
              c, {"must occur", "must happen", "must come", "must eventually",
                  "will eventually", "which it must", "which it does",
                  "which it eventually does", "which it will", "is guaranteed",
                  "must arrive"}) ||
          (c.words.size() <= 4 && HasAnyPhrase(c, {"must hold"})));
}

// "b need not ever hold", "b may never happen", "even if b never holds":
// a remark that what it names is not required to come.
bool SaysNotNeeded(const Item& c) {
  return (HasAnyPhrase(c, {"even if"}) &&
          HasAny(c, {"never", "not", "doesnt"})) ||
         HasAnyPhrase(
             c, {"need not",          "neednt",           "does not have to",
                 "doesnt have to",    "does not need to", "doesnt need to",
                 "may never",         "might never",      "not required to",
                 "never required to", "not obliged to",   "not guaranteed to",
                 "is not guaranteed", "need never",       "allowed never",
                 "allowed not to",    "allowed to never", "permitted never",
                 "permitted not to",  "free never"});
}

// "the system starts in a", "it starts on the top floor": a state of the
// first step.
bool StartsIn(const Item& c) {
  return HasAnyPhrase(c, {"starts in", "starts on", "starts at", "starts out",
                          "starts off", "start in", "start on", "start at"});
}

// Whether a clause says its state comes at some step ("eventually",
// "at some point", "sooner or later"; "at all future times" is every step).
bool SaysEventually(const Item& c) {
  const bool all_future = HasAnyPhrase(c, {"all future", "every future"});
  return HasAny(c,
                {"eventually", "later", "ultimately", "finally", "afterwards",
                 "afterward", "sometime", "sometimes", "someday"}) ||
         (HasAny(c, {"future"}) && !all_future) ||
         HasAnyPhrase(
             c, {"sooner or later", "at some point", "some time", "in the end",
                 "at some time", "some point", "some later", "at a later",
                 "at least once", "at least one time", "some state",
                 "some step", "some moment", "some instant", "a future state"});
}

// "at some later step", "at a later point", "at some strictly later
// step": strictly after the step before.
bool StrictlyLater(const Item& c) {
  return HasAnyPhrase(
      c, {"some later", "a later", "some future", "strictly later"});
}

// A count word or digit: "two" -> 2 (0 when it is none).
int CountWord(const std::string& w) {
  static const std::map<std::string, int, std::less<>> kNumbers = {
      {"one", 1},  {"two", 2},  {"three", 3}, {"four", 4},
      {"five", 5}, {"six", 6},  {"seven", 7}, {"eight", 8},
      {"nine", 9}, {"ten", 10}, {"single", 1}};
  if (auto it = kNumbers.find(w); it != kNumbers.end()) return it->second;
  if (!w.empty() && w.size() <= 2 &&
      std::all_of(w.begin(), w.end(),
                  [](char ch) { return ch >= '0' && ch <= '9'; })) {
    return std::stoi(w);
  }
  return 0;
}

// The units a number of steps is counted in.
bool StepUnit(std::string_view w) {
  static const WordSet kUnit = {
      "step",     "steps", "state",       "states",     "instant",
      "instants", "ticks", "tick",        "moments",    "cycles",
      "cycle",    "units", "transitions", "transition", "timestamps"};
  return kUnit.count(w) > 0;
}

// The frames a property is stated in, "it is (always) the case that", "it
// eventually holds that", "it is not the case that", "globally,", with
// their operators, outermost first: 'G', 'F', '!'.
struct Frame {
  Words words;
  std::string ops;
};
const std::vector<Frame>& Frames() {
  static const std::vector<Frame> k = {
      {{"it", "is", "always", "the", "case", "that"}, "G"},
      {{"it", "is", "always", "true", "that"}, "G"},
      {{"it", "always", "holds", "that"}, "G"},
      {{"it", "is", "globally", "true", "that"}, "G"},
      {{"it", "is", "eventually", "the", "case", "that"}, "F"},
      {{"it", "is", "eventually", "true", "that"}, "F"},
      {{"it", "eventually", "holds", "that"}, "F"},
      {{"it", "is", "not", "the", "case", "that"}, "!"},
      {{"it", "is", "not", "true", "that"}, "!"},
      {{"it", "is", "never", "the", "case", "that"}, "G!"},
      {{"it", "is", "never", "true", "that"}, "G!"},
      {{"infinitely", "often", ","}, "GF"},
      {{"it", "never", "happens", "that"}, "G!"},
      {{"it", "never", "holds", "that"}, "G!"},
      {{"it", "is", "false", "that"}, "!"},
      {{"it", "is", "the", "case", "that"}, ""},
      {{"there", "is", "a", "state", "where"}, "F"},
      {{"there", "is", "never", "a", "state", "where"}, "G!"},
      {{"there", "is", "never", "a", "step", "where"}, "G!"},
      {{"there", "is", "no", "state", "where"}, "G!"},
      {{"there", "is", "no", "step", "where"}, "G!"},
      {{"there", "is", "no", "state", "in", "which"}, "G!"},
      {{"there", "is", "a", "step", "where"}, "F"},
      {{"there", "is", "a", "state", "in", "which"}, "F"},
      {{"there", "is", "some", "state", "where"}, "F"},
      {{"it", "holds", "that"}, ""},
      {{"globally", ","}, "G"},
      {{"in", "all", "states", ","}, "G"},
      {{"in", "every", "state", ","}, "G"},
      {{"from", "any", "state", ","}, "G"},
      {{"from", "every", "state", ","}, "G"},
      {{"for", "any", "state", ","}, "G"},
      {{"for", "every", "state", ","}, "G"},
      {{"for", "all", "states", ","}, "G"},
      {{"in", "any", "state", ","}, "G"},
      {{"from", "any", "state"}, "G"},
      {{"from", "every", "state"}, "G"},
      {{"in", "all", "steps", ","}, "G"},
      {{"at", "all", "steps", ","}, "G"},
      {{"globally"}, "G"},
      {{"always", ","}, "G"},
      {{"at", "all", "times", ","}, "G"},
      {{"at", "every", "step", ","}, "G"},
      {{"eventually", ","}, "F"}};
  return k;
}
// The frame starting at w[from], if any (a comma frame only when
// `commas`).
const Frame* FrameAt(const Words& w, std::size_t from, bool commas = true) {
  for (const Frame& f : Frames()) {
    if (!commas && f.words.back() == ",") continue;
    // (An article "a" is "an" where lifting wrote it apart from a
    // placeholder a.)
    auto same = [](const std::string& frame_word, const std::string& word) {
      return frame_word == word || (frame_word == "a" && word == "an");
    };
    if (w.size() > from + f.words.size() &&
        std::equal(f.words.begin(), f.words.end(), w.begin() + from, same)) {
      return &f;
    }
  }
  return nullptr;
}
// "x1 is true, and it is always the case that x2 is false": a frame after
// a connective scopes its own clause.
bool InlineFrames(const Words& w) {
  static const WordSet kJoin = {"and", "or", ",", "then", ";", "but"};
  for (std::size_t k = 1; k < w.size(); ++k) {
    if (kJoin.count(w[k - 1]) > 0 && FrameAt(w, k, false) != nullptr) {
      return true;
    }
  }
  return false;
}

// The words of a request to write the property down that opens it: "how
// do I write in LTL that", "I need to express that", "note that" (0 when
// none).
std::size_t MetaFrameLength(const Words& w) {
  static const WordSet kAsk = {"do", "can", "would", "should", "could"};
  static const WordSet kWho = {"i", "we", "you", "one"};
  static const WordSet kWant = {"need", "want", "have", "would", "like"};
  static const WordSet kSay = {"write",   "express",   "say",       "state",
                               "specify", "formalize", "formalise", "encode",
                               "capture", "model"};
  auto at = [&](std::size_t k) -> const std::string& {
    static const std::string kNone;
    return k < w.size() ? w[k] : kNone;
  };
  std::size_t k = 0;
  if (at(0) == "how" && kAsk.count(at(1)) > 0 && kWho.count(at(2)) > 0) {
    k = 3;
  } else if (kWho.count(at(0)) > 0 && kWant.count(at(1)) > 0) {
    k = 2;
    while (kWant.count(at(k)) > 0) ++k;
    if (at(k) != "to") return 0;
    ++k;
  } else if ((at(0) == "note" || at(0) == "remember" || at(0) == "check" ||
              at(0) == "verify" || at(0) == "prove" || at(0) == "show") &&
             at(1) == "that") {
    return 2;
  } else if ((at(0) == "the" || at(0) == "this") &&
             (at(1) == "property" || at(1) == "formula" ||
              at(1) == "requirement" || at(1) == "specification")) {
    // "the property is saying (that)", "this formula says", "… means".
    static const WordSet kTells = {"says",  "saying",    "states",  "stating",
                                   "means", "expresses", "requires"};
    k = at(2) == "is" ? 3 : 2;
    if (kTells.count(at(k)) == 0) return 0;
    return at(k + 1) == "that" ? k + 2 : k + 1;
  }
  if (kSay.count(at(k)) == 0) return 0;
  ++k;
  // ("in LTL", "as a formula", "formally")
  while (at(k) == "in" || at(k) == "ltl" || at(k) == "ltlf" || at(k) == "as" ||
         at(k) == "a" || at(k) == "an" || at(k) == "formula" ||
         at(k) == "formally" || at(k) == "property") {
    ++k;
  }
  if (at(k) != "that") return 0;
  return k + 1;
}

// Strips the opening frames of a command and returns their operators.
Words WithoutFraming(Words words, std::string* frame) {
  if (const std::size_t n = MetaFrameLength(words); n > 0 && n < words.size()) {
    words.erase(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(n));
  }
  for (;;) {
    // "eventually it is always the case that ...": an adverb before a frame.
    if (words.size() > 1 &&
        (words[0] == "eventually" || words[0] == "always") &&
        FrameAt(words, 1) != nullptr) {
      *frame += words[0] == "eventually" ? "F" : "G";
      words.erase(words.begin());
      continue;
    }
    // ("its not true that": "it's" typed without its apostrophe.)
    if (!words.empty() && words[0] == "its") {
      Words spelled = words;
      spelled[0] = "is";
      spelled.insert(spelled.begin(), "it");
      if (FrameAt(spelled, 0) != nullptr) words = std::move(spelled);
    }
    const Frame* f = FrameAt(words, 0);
    if (f == nullptr) break;
    *frame += f->ops;
    words.erase(words.begin(),
                words.begin() + static_cast<std::ptrdiff_t>(f->words.size()));
    // "it is not the case that a and b are ever true together": denied
    // at every step, !F (a & b) (an "ever" of a condition stays its own).
    static const WordSet kCondition = {"if",    "when",   "whenever", "once",
                                       "after", "before", "until"};
    auto ever = std::find(words.begin(), words.end(), "ever");
    if (f->ops.ends_with('!') && ever != words.end() &&
        std::none_of(words.begin(), words.end(), [](const std::string& w) {
          return kCondition.count(w) > 0;
        })) {
      words.erase(ever);
      *frame += 'F';
    }
  }
  return words;
}

// "keep swinging by a", "keeps flying over b": a motion kept up repeats.
bool KeepsMoving(const Item& c) {
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    const std::string& w = c.words[i + 1];
    if ((c.words[i] == "keep" || c.words[i] == "keeps") && w.ends_with("ing") &&
        MotionWords().count(w) > 0) {
      return true;
    }
  }
  return false;
}

// "stay out of b", "steering clear of b": an avoidance without a negation.
bool KeepsOut(const Item& c) {
  static const WordSet kVerb = {"stay",      "stays",   "staying", "keep",
                                "keeps",     "keeping", "remain",  "remains",
                                "remaining", "steer",   "steering"};
  static const WordSet kOut = {"out", "clear", "outside", "off"};
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    if (kVerb.count(c.words[i]) > 0 && kOut.count(c.words[i + 1]) > 0) {
      return true;
    }
  }
  return false;
}

// A clause that forbids or avoids: a negation word ("put away a" stores
// a block, it avoids nothing) or a "stay out of".
bool Negative(const Item& c) {
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (NegationWords().count(c.words[i]) == 0) continue;
    const bool put_away =
        c.words[i] == "away" && i > 0 &&
        (c.words[i - 1] == "put" || c.words[i - 1] == "puts" ||
         c.words[i - 1] == "putting");
    // ("it doesnt matter which first": the order, not a place, is denied;
    // so is a deadline's lateness, "no later than the next step".)
    const bool no_matter =
        (i + 1 < c.words.size() && c.words[i + 1] == "matter") ||
        (i + 2 < c.words.size() && c.words[i + 2] == "matter") ||
        (i + 2 < c.words.size() && c.words[i + 1] == "later" &&
         c.words[i + 2] == "than");
    if (!put_away && !no_matter) return true;
  }
  return KeepsOut(c);
}

// `c` with its negation undone: "a never holds" -> "a holds", "a cannot
// hold" -> "a can hold".
Item WithoutNegation(const Item& c) {
  static const std::map<std::string, std::string, std::less<>> kPositive = {
      {"cannot", "can"},  {"cant", "can"},        {"wont", "will"},
      {"doesnt", "does"}, {"dont", "do"},         {"isnt", "is"},
      {"arent", "are"},   {"shouldnt", "should"}, {"mustnt", "must"}};
  Item out = c;
  out.words.clear();
  out.atom.clear();
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    if (auto it = kPositive.find(w); it != kPositive.end()) {
      out.words.push_back(it->second);
    } else if (w == "never" || w == "not" || w == "no") {
      continue;
    } else {
      out.words.push_back(w);
    }
    out.atom.push_back(c.atom[i]);
  }
  return out;
}

// `c`, a state with a copula, denied after its first copula: "b is true"
// -> "b is not true" ("already", "also", "still" add nothing to it).
Item DeniedState(const Item& c) {
  Item out = c;
  out.words.clear();
  out.atom.clear();
  bool denied = false;
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    if (w == "already" || w == "also" || w == "still") continue;
    out.words.push_back(w);
    out.atom.push_back(c.atom[i]);
    if ((w == "is" || w == "are") && !denied) {
      denied = true;
      out.words.emplace_back("not");
      out.atom.push_back(-1);
    }
  }
  return out;
}

// The steps counted by "next", "following" and "<unit> after" in `words`:
// "in the state after the next state" is 2 ("the next state after ..." is
// one step, counted at its "next"); 0 above 8.
int CountedSteps(const Words& words) {
  int steps = 0;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w == "next" || w == "following" ||
        (w == "after" && i > 0 && StepUnit(words[i - 1]) &&
         (i < 2 || words[i - 2] != "next") && i + 1 < words.size() &&
         (words[i + 1] == "the" || words[i + 1] == "that"))) {
      ++steps;
    }
  }
  return steps <= 8 ? steps : 0;
}

// "in the next step", "in the state after the next state": words of time
// alone, counting their steps (0 when they are not such a phrase).
bool IsTimeWord(const std::string& w) {
  static const WordSet kTime = {"in",    "at",   "the",  "next",  "following",
                                "after", "then", "time", "moment"};
  return kTime.count(w) > 0 || StepUnit(w);
}
int TimePhraseSteps(const Words& words) {
  return std::all_of(words.begin(), words.end(), IsTimeWord)
             ? CountedSteps(words)
             : 0;
}

// ---------------------------------------------------------------------------
// Words -> items.

class Splitter {
 public:
  Splitter(Words words, std::span<const std::string> placeholders)
      : w_(std::move(words)), ph_(placeholders.begin(), placeholders.end()) {}

  std::vector<Item> Run() {
    const bool inline_frames = InlineFrames(w_);
    for (i_ = 0; i_ < w_.size();) {
      // A frame opening a clause becomes its adverbs.
      if (inline_frames && cur_.words.empty()) {
        if (const Frame* f = FrameAt(w_, i_, false)) {
          i_ += f->words.size();
          for (char op : f->ops) {
            AddWord(op == 'G' ? "always" : op == 'F' ? "eventually" : "not");
          }
          continue;
        }
      }
      if (auto conn = ConnectiveAt()) {
        Emit(*conn);
        if (!pending_subject_.empty()) {
          AddWord(pending_subject_);
          pending_subject_.clear();
          if (pending_copula_) AddWord("is");
          pending_copula_ = false;
        }
        cur_.anchored = anchor_next_;
        anchor_next_ = false;
        continue;
      }
      if (PurposeAt()) {
        Emit(Conn::kThen, /*implicit=*/true);
      } else if (ImplicitBreak()) {
        Emit(Conn::kAnd, /*implicit=*/true);
      }
      // "in the next step b holds until c": the time phrase scopes the
      // clause that follows it.
      if (!in_condition_ && !cur_has_atom_ && IsAtom(i_) &&
          TimePhraseSteps(cur_.words) > 0) {
        Emit(Conn::kThen, /*implicit=*/true);
      }
      NoteVerb(w_[i_]);
      AddWord(w_[i_]);
      ++i_;
    }
    FlushClause();
    return NotBoth(UntilNotNeeded(FirstThingsFirst(Tidy(std::move(items_)))));
  }

 private:
  // The clause's subject is "it" (resolved later) and it states a value.
  bool ItSubject() const {
    return cur_.atoms.empty() && !cur_.words.empty() &&
           cur_.words.front() == "it" && HasAny(cur_, StateWords());
  }
  // Whether the "and" at k goes on with the current clause's one subject:
  // "and stays true", "and false in the next state".
  bool ValueChainGoesOnAt(std::size_t k) const {
    static const WordSet kValue = {"true", "false", "on", "off", "high", "low"};
    const std::string& next = Word(k + 1);
    return ((cur_has_verb_ && cur_.atoms.size() == 1) || ItSubject()) &&
           (HoldWords().count(next) > 0 ||
            (kValue.count(next) > 0 && HasAny(cur_, kValue)));
  }

  // Whether the current clause is denied and the rest of its sentence says
  // "at the same time" ("in the same state", "simultaneously").
  bool DeniedTogetherAhead() const {
    if (!Negative(cur_)) return false;
    Item ahead;
    for (std::size_t k = i_ + 1; k < w_.size() && w_[k] != "," &&
                                 w_[k] != "." && w_[k] != ";" && w_[k] != "but";
         ++k) {
      ahead.words.push_back(w_[k]);
    }
    return HasAny(ahead, {"simultaneously", "together", "concurrently"}) ||
           HasAnyPhrase(ahead, {"same time", "same state", "same step",
                                "same moment", "same instant", "at once"});
  }

  bool IsAtom(std::size_t k) const {
    return k < w_.size() &&
           std::find(ph_.begin(), ph_.end(), w_[k]) != ph_.end();
  }
  bool At(std::initializer_list<std::string_view> phrase) const {
    std::size_t k = i_;
    for (std::string_view p : phrase) {
      if (k >= w_.size() || w_[k] != p) return false;
      ++k;
    }
    return true;
  }
  const std::string& Word(std::size_t k) const {
    static const std::string kEmpty;
    return k < w_.size() ? w_[k] : kEmpty;
  }
  // An atom is ahead before the next connective word or break.
  bool AtomAhead(std::size_t from) const {
    static const WordSet kStops = {"then", ",", "and", "but", "if", "until"};
    for (std::size_t k = from; k < w_.size(); ++k) {
      if (IsAtom(k)) return true;
      if (kStops.count(w_[k]) > 0) return false;
    }
    return false;
  }

  // "a holds until b holds or always a holds": an "or" at k after a clause
  // with its own predicate (or before a verb) starts a clause; "a or b
  // holds" is a list.
  bool OrClauseAt(std::size_t k) const {
    // "you may go to b or stay at a": the permission covers both.
    if (HasAny(cur_, PermissionWords()) || HasAny(cur_, {"free"})) {
      return false;
    }
    const std::string& next = Word(k + 1);
    // "a is followed by b or c": a list closing the clause.
    if (IsAtom(k + 1) && !SubjectVerbAt(k + 2) &&
        OnsetWords().count(Word(k + 2)) == 0) {
      return false;
    }
    const bool complete =
        (cur_has_atom_ &&
         (cur_has_verb_ || (OnsetWords().count(next) > 0 && next != "you"))) ||
        (cur_.words.empty() && prev_complete_);  // "..., then or ..."
    // ("a is never true or it keeps being true": the subject again.)
    return complete &&
           (AtomAhead(k + 1) || (next == "it" && SubjectVerbAt(k + 2)));
  }

  // A verb or a modal that makes the atom before it a subject.
  static bool IsPredicateWord(const std::string& w) {
    static const WordSet kModal = {
        "must",       "should", "will",    "shall",    "may",        "can",
        "has",        "have",   "does",    "do",       "eventually", "always",
        "never",      "stays",  "remains", "persists", "occurs",     "follows",
        "infinitely", "often",  "also",    "too",      "keeps",      "need",
        "needs",      "might",  "could",   "would",    "cannot"};
    return kModal.count(w) > 0 || StateWords().count(w) > 0;
  }
  bool SubjectVerbAt(std::size_t k) const {
    if (k < w_.size() && (w_[k] == "itself" || w_[k] == "themselves")) ++k;
    return k < w_.size() && IsPredicateWord(w_[k]);
  }

  // The words from k up to the next comma or connective word.
  Words ClauseWordsAt(std::size_t k) const {
    static const WordSet kEnd = {",",        ";",      "and",    "or",
                                 "if",       "until",  "unless", "when",
                                 "whenever", "before", "after",  "once"};
    Words out;
    for (; k < w_.size() && kEnd.count(w_[k]) == 0; ++k) out.push_back(w_[k]);
    return out;
  }

  // The length of "after you are done there" / "once finished" at k: a
  // condition naming nothing but the previous step's end (0 if none).
  std::size_t DoneClauseAt(std::size_t k) const {
    static const WordSet kDone = {"done", "finished", "through", "there"};
    const std::string& w = Word(k);
    if (w != "after" && w != "once" && w != "when") return 0;
    std::size_t end = k + 1;
    bool done = false;
    // Up to a comma, "then" or the imperative that follows ("go to b").
    while (end < w_.size() && !IsAtom(end) && w_[end] != "," &&
           w_[end] != "then" && end - k <= 6 &&
           !(done && OnsetWords().count(w_[end]) > 0)) {
      done = done || kDone.count(w_[end]) > 0;
      ++end;
    }
    if (!done || (end < w_.size() && IsAtom(end))) return 0;
    return end - k;
  }

  // The connective starting at i_ (and consumes it), if any.
  std::optional<Conn> ConnectiveAt() {
    auto take = [&](std::size_t n, Conn c) {
      i_ += n;
      return std::optional<Conn>(c);
    };
    const std::string& w = w_[i_];
    const std::string& next = Word(i_ + 1);
    const std::string& prev = i_ > 0 ? w_[i_ - 1] : Word(w_.size());
    static const WordSet kAnaphora = {
        "that",  "this",      "which",      "it",  "those",     "these",
        "doing", "finishing", "completing", "all", "everything"};
    if (w == "," && next == "or" && OrClauseAt(i_ + 1)) {
      return take(2, Conn::kOr);
    }
    if (w == "," && (next == "otherwise" || next == "else")) {
      return take(2, Conn::kOtherwise);
    }
    // "but on your way there, stay out of b": the phrase opens the clause
    // after its comma.
    if (w == "," && !cur_has_atom_ &&
        HasAnyPhrase(
            cur_, {"on your way", "on the way", "along the way", "en route"})) {
      ++i_;
      return std::nullopt;  // dropped
    }
    // "a is true in the next state, and false in the state after": the
    // value chain goes on past its comma (the "and" below).
    if (w == "," && next == "and" && ValueChainGoesOnAt(i_ + 1)) {
      ++i_;
      return ConnectiveAt();
    }
    // "and at some time after that", "and eventually after that", "and
    // some time later", ", at a later step": a later step, the time phrase
    // the sequence's. ("and after that" is anchored, below.)
    if ((w == "and" && next != "after") || w == ",") {
      static const WordSet kLater = {
          "at",     "some",    "a",     "time",       "point",
          "moment", "step",    "state", "eventually", "sometime",
          "later",  "instant", "future"};
      std::size_t k = i_ + 1;
      while (k < w_.size() && k - i_ <= 5 && kLater.count(w_[k]) > 0 &&
             w_[k] != "later") {
        ++k;
      }
      const bool after_that =
          k + 1 < w_.size() && w_[k] == "after" && kAnaphora.count(w_[k + 1]);
      const bool later = k < w_.size() && k > i_ + 1 && w_[k] == "later" &&
                         (w_[i_ + 1] == "some" || w_[i_ + 1] == "at");
      // (A "later" stays with its clause: "at some later step" is strictly
      // after the step before.)
      if (cur_has_atom_ && after_that) return take(k + 2 - i_, Conn::kThen);
      if (cur_has_atom_ && later) return take(1, Conn::kThen);
    }
    if (w == ",") {
      // A leading condition ends at its comma: "whenever a, b ...".
      // ("if any of a, b, c is true": a quantified list goes on.)
      const bool list_goes_on =
          IsAtom(i_ + 1) &&
          (Word(i_ + 2) == "," || Word(i_ + 2) == "and" ||
           Word(i_ + 2) == "or" ||
           (!cur_has_verb_ &&
            HasAnyPhrase(cur_, {"any of", "one of", "all of", "each of",
                                "none of", "both of"})));
      if (in_condition_ && cur_has_atom_ && IsAtom(i_ + 1) && !list_goes_on) {
        return take(1, Conn::kThen);
      }
      // "in the next step, c holds ...": a fronted time phrase ends here.
      if (!in_condition_ && !cur_has_atom_ && TimePhraseSteps(cur_.words) > 0) {
        return take(1, Conn::kThen);
      }
      // "a, b, and c, should never be visited": the subject's comma.
      static const WordSet kPredicate = {
          "should", "must", "can",  "cannot", "cant",  "is",
          "are",    "will", "may",  "shall",  "has",   "have",
          "needs",  "need", "wont", "isnt",   "arent", "shouldnt",
          "mustnt", "was",  "were", "might",  "would"};
      static const WordSet kListWord = {"and",    "or",      "both",
                                        "either", "neither", "nor"};
      const bool subject_only =
          cur_has_atom_ &&
          std::all_of(
              cur_.words.begin(), cur_.words.end(), [&](const std::string& x) {
                return kListWord.count(x) > 0 ||
                       std::find(ph_.begin(), ph_.end(), x) != ph_.end();
              });
      if (subject_only && kPredicate.count(next) > 0) {
        ++i_;
        return std::nullopt;  // dropped
      }
      // "a, b and c" is a list ("c holds infinitely often, and a is true
      // only finitely often" is not: a second subject with its verb).
      const std::size_t subject = IsAtom(i_ + 1) ? i_ + 1 : i_ + 2;
      // (So is "a holds until b, and b holds until c", "a holds only after
      // b, and b is not required to happen".)
      const bool after_until =
          !items_.empty() && (items_.back().conn == Conn::kUntil ||
                              items_.back().conn == Conn::kOnlyAfter);
      const bool second_clause =
          (cur_has_verb_ || after_until) && SubjectVerbAt(subject + 1);
      if (!second_clause &&
          (IsAtom(i_ + 1) ||
           ((next == "and" || next == "or") && IsAtom(i_ + 2)))) {
        ++i_;
        return std::nullopt;  // dropped
      }
      // "a holds until b holds, and c holds eventually": a second property
      // beside the first (steps in order say so: "and then", "after that").
      // (So is "a holds until b, and b holds until c".)
      if (next == "and" && second_clause &&
          (StatesAProperty(cur_.words) || after_until) &&
          StatesAProperty(ClauseWordsAt(i_ + 2))) {
        apart_next_ = true;
        return take(2, Conn::kAnd);
      }
      // Clauses between commas are steps in order; a constraint among
      // them still holds throughout (the sequence's first option).
      return take(1, Conn::kThen);
    }
    if (w == "and" || w == "or") {
      // "a cannot be true and b true in the same state": one state of
      // both, denied.
      if (w == "and" && cur_has_atom_ && DeniedTogetherAhead()) {
        return std::nullopt;
      }
      // "b holds at the same time or in the next step": one deadline.
      if (w == "or" && (prev == "time" || prev == "now" || prev == "step") &&
          next == "in" && Word(i_ + 2) == "the" && Word(i_ + 3) == "next") {
        return std::nullopt;
      }
      if (const std::size_t n = w == "and" ? DoneClauseAt(i_ + 1) : 0; n > 0) {
        return take(1 + n, Conn::kThen);
      }
      if (cur_has_atom_ && FrameAt(w_, i_ + 1, false) != nullptr) {
        return take(1, w == "and" ? Conn::kAnd : Conn::kOr);
      }
      // "x2 holds in the next state and in the state after that x3 holds".
      if (w == "and" && cur_has_atom_ && cur_has_verb_ && next == "in" &&
          Word(i_ + 2) == "the" &&
          (Word(i_ + 3) == "next" || StepUnit(Word(i_ + 3)))) {
        return take(1, Conn::kAnd);
      }
      if (w == "and" &&
          (next == "then" || next == "finally" || next == "lastly" ||
           next == "later" || next == "next" || next == "afterwards")) {
        anchor_next_ = next == "afterwards";
        return take(2, Conn::kThen);
      }
      // "go to a and come back to b afterwards", "go to a and return to
      // b": a step after the one before (a return is one by its verb).
      if (w == "and" && cur_has_atom_) {
        Item ahead;
        ahead.words = ClauseWordsAt(i_ + 1);
        const bool afterwards =
            !ahead.words.empty() && (ahead.words.back() == "afterwards" ||
                                     ahead.words.back() == "afterward");
        if (HasAny(ahead, MotionWords()) && !Negative(cur_) &&
            (afterwards ||
             HasAny(ahead, {"back", "return", "returns", "returning"}))) {
          return take(1, Conn::kThen);
        }
      }
      // "a, and after that never b": b avoided from a's step on.
      if (w == "and" && next == "after" && kAnaphora.count(Word(i_ + 2))) {
        anchor_next_ = true;
        return take(3, Conn::kThen);
      }
      // "a holds and from then on b holds": from a's step on.
      if (w == "and" && (next == "thereafter" ||
                         (next == "from" &&
                          (Word(i_ + 2) == "then" || Word(i_ + 2) == "that" ||
                           Word(i_ + 2) == "there")))) {
        return take(1, Conn::kThen);
      }
      if (w == "and" && next == "also") return take(2, Conn::kAnd);
      // "a holds until b holds or always a holds": a clause with its own
      // predicate (or verb) after a complete one; "a or b holds" is a list.
      if (w == "or" && OrClauseAt(i_)) return take(1, Conn::kOr);
      // "..., and whenever b holds, ...": a new rule.
      // (So is "…, and from any moment at which b occurs, …".)
      const bool quantified_time =
          (next == "from" || next == "in" || next == "at") &&
          (Word(i_ + 2) == "any" || Word(i_ + 2) == "every" ||
           Word(i_ + 2) == "each") &&
          (Word(i_ + 4) == "where" || Word(i_ + 4) == "when" ||
           Word(i_ + 5) == "which");
      if (w == "and" &&
          (next == "if" || next == "whenever" || next == "when" ||
           quantified_time ||
           ((next == "every" || next == "each") && Word(i_ + 2) == "time"))) {
        return take(1, Conn::kAnd);
      }
      // "a always holds and b eventually holds": a second subject.
      // (Inside a leading condition both are the condition: "whenever a
      // holds and b does not, c holds".)
      // ("… and b is true at some later point": b after a.)
      if (w == "and" && cur_has_atom_ && cur_has_verb_ && IsAtom(i_ + 1) &&
          SubjectVerbAt(i_ + 2) && !in_condition_) {
        bool later = false;
        for (std::size_t k = i_ + 1;
             k < w_.size() && w_[k] != "," && w_[k] != "and" && w_[k] != "or";
             ++k) {
          later = later || w_[k] == "later";
        }
        return take(1, later ? Conn::kThen : Conn::kAnd);
      }
      // "a becomes true and stays true": the hold starts where the change
      // happens; "a is true now and false in the next state". (Before the
      // imperative "and stay in b" below: a state's subject goes on.)
      if (w == "and" && ValueChainGoesOnAt(i_)) {
        pending_subject_ = ItSubject() ? "it" : cur_.atoms.front();
        if (HoldWords().count(next) > 0) {
          // ("a will become true and remain true": the subject's verb.)
          if (next == "stay" || next == "remain") w_[i_ + 1] = next + "s";
          anchor_next_ = true;
          return take(1, Conn::kThen);
        }
        if (IsTimeWord(Word(i_ + 2)) || Word(i_ + 2) == "again") {
          pending_copula_ = true;
          return take(1, Conn::kAnd);
        }
        // "a is true now and false afterwards": from the next step on.
        static const WordSet kFromThen = {"afterwards", "afterward",
                                          "thereafter", "forever", "from"};
        if (kFromThen.count(Word(i_ + 2)) > 0) {
          // (Its "afterwards" is every later step, not some later one.)
          if (Word(i_ + 2).starts_with("afterward")) {
            w_[i_ + 2] = "thereafter";
          }
          pending_copula_ = true;
          anchor_next_ = true;
          return take(1, Conn::kThen);
        }
        pending_subject_.clear();
      }
      // ("and just stay there": an adverb before the imperative.)
      const bool adverb = next == "just" || next == "simply";
      const std::string& onset = adverb ? Word(i_ + 2) : next;
      if (w == "and" && cur_has_atom_ && OnsetWords().count(onset) > 0 &&
          onset != "you") {
        return take(1, Conn::kAnd);
      }
      // "c starts true and is false in the next step": a second predicate
      // of the same one subject.
      static const WordSet kCopula = {"is",     "are",  "was",   "becomes",
                                      "turns",  "will", "must",  "should",
                                      "cannot", "does", "doesnt"};
      if (w == "and" && cur_has_verb_ && cur_.atoms.size() == 1 &&
          kCopula.count(next) > 0) {
        pending_subject_ = cur_.atoms.front();
        return take(1, Conn::kAnd);
      }
      return std::nullopt;
    }
    // "a implies (that) b".
    if ((w == "implies" || w == "entails") && cur_has_atom_ &&
        AtomAhead(i_ + 1)) {
      return take(next == "that" ? 2 : 1, Conn::kImplies);
    }
    // "b releases a".
    if ((w == "releases" || w == "release") && cur_has_atom_ &&
        AtomAhead(i_ + 1)) {
      return take(1, Conn::kRelease);
    }
    // "a holds up to and including (the moment when) b": release.
    if (w == "up" && next == "to" && Word(i_ + 2) == "and" &&
        Word(i_ + 3) == "including") {
      std::size_t n = 4;
      static const WordSet kFiller = {"the",   "moment", "point", "time",
                                      "step",  "when",   "that",  "where",
                                      "state", "instant"};
      while (i_ + n < w_.size() && kFiller.count(Word(i_ + n)) > 0) ++n;
      return take(n, Conn::kReleasedBy);
    }
    // "next" opening a step ("first a, next go to b"), not "b next".
    if (w == "next" && (i_ == 0 || prev == "," || prev == "and") &&
        (OnsetWords().count(Word(i_ + 1)) > 0 ||
         MotionWords().count(Word(i_ + 1)) > 0 || Word(i_ + 1) == ",")) {
      return take(1, Conn::kThen);
    }
    // "from then on": an adverb.
    if (w == "then" && (prev == "from" || prev == "since")) {
      return std::nullopt;
    }
    // "b holds thereafter": from then on, an adverb closing its clause.
    // So is a closing "afterwards": later ("c becomes true afterwards").
    // ("a holds now and never afterwards": its subject elided.)
    if ((w == "thereafter" || w == "afterwards" || w == "afterward") &&
        !cur_.words.empty() &&
        (i_ + 1 >= w_.size() || next == "," || next == "and" || next == "or")) {
      return std::nullopt;
    }
    if (w == "then" || w == "finally" || w == "lastly" || w == "afterwards" ||
        w == "afterward" || w == "thereafter" || w == "subsequently") {
      anchor_next_ = w == "afterwards" || w == "afterward" || w == "thereafter";
      return take(1, Conn::kThen);
    }
    // "every a is followed by b" is one response, not a sequence.
    // "a is (always) followed by b" states a response in one clause.
    const bool passive = HasAny(cur_, {"is", "are", "be", "always"});
    if (w == "followed" && next == "by" && !cur_quantified_ && !passive) {
      return take(2, Conn::kThen);
    }
    if (w == "after" && next == "which") {
      anchor_next_ = true;
      return take(2, Conn::kThen);
    }
    // ("in the state after that" is a time phrase; a closing "b holds
    // after that" is "b holds afterwards".)
    if (w == "after" && kAnaphora.count(next) > 0 && !StepUnit(prev)) {
      // (So is "after that point", "after that moment".)
      const std::size_t end =
          i_ + 2 < w_.size() && (StepUnit(w_[i_ + 2]) ||
                                 w_[i_ + 2] == "moment" || w_[i_ + 2] == "time")
              ? i_ + 3
              : i_ + 2;
      if (cur_has_atom_ && cur_has_verb_ &&
          (end == w_.size() || w_[end] == ",")) {
        i_ = end - 1;
        w_[i_] = "afterwards";
        return std::nullopt;
      }
      return take(2, Conn::kThen);
    }
    // "(and) after you are done there, go home": the previous step is done.
    if (const std::size_t n = DoneClauseAt(i_); n > 0) {
      return take(n, Conn::kThen);
    }
    if (w == "once" && kAnaphora.count(next) > 0 && next != "all") {
      return take(2, Conn::kThen);  // "once that is done"
    }
    // "a never holds while b holds", "while b holds, a holds": a standing
    // condition ("go to a while avoiding b" joins two clauses).
    // ("a can only occur while b holds": a necessary condition.)
    if ((w == "while" || w == "whilst") && IsAtom(i_ + 1) &&
        (cur_has_atom_ || cur_.words.empty())) {
      return take(1, cur_has_atom_ && HasAny(cur_, {"only"}) ? Conn::kOnlyIf
                                                             : Conn::kWhile);
    }
    // "it is also on", "b must also hold": an adverb.
    static const WordSet kAuxiliary = {"is",   "are",   "was",    "were",
                                       "will", "must",  "should", "can",
                                       "does", "shall", "would"};
    if (w == "also" && kAuxiliary.count(prev) > 0) return std::nullopt;
    // "anywhere but a": an exception, not a conjunction.
    if (w == "but" && (prev == "anywhere" || prev == "everywhere" ||
                       prev == "anyplace" || prev == "place")) {
      return std::nullopt;
    }
    // ("…, though b might never be acquired": a remark, as after "but".)
    if ((w == "though" || w == "although") && prev == ",") {
      return take(1, Conn::kAnd);
    }
    if (w == "but" || w == "also" || w == ";" || w == "while" ||
        w == "whilst") {
      if (w == "but" && (next == "not" || next == "never") &&
          (Word(i_ + 2) == "until" || Word(i_ + 2) == "before")) {
        return take(3, Conn::kOnlyAfter);
      }
      if (w == "but" && next == "only" &&
          (Word(i_ + 2) == "after" || Word(i_ + 2) == "once")) {
        return take(3, Conn::kOnlyAfter);
      }
      if (w == "but" && next == "not" &&
          (Word(i_ + 2) == "through" || Word(i_ + 2) == "via" ||
           Word(i_ + 2) == "past")) {
        return take(3, Conn::kWithout);
      }
      // "either a or b holds, but not both": one clause.
      if (w == "but" && (next == "not" || next == "never") &&
          Word(i_ + 2) == "both") {
        return std::nullopt;
      }
      if (w == "but" && next == "not" && AtomAhead(i_ + 2)) {
        return take(2, Conn::kWithout);  // "a but not b"
      }
      return take(1, Conn::kAnd);
    }
    if (w == "as" && next == "well" && Word(i_ + 2) == "as") {
      return take(3, Conn::kAnd);
    }
    if (w == "only" && (next == "if" || next == "when")) {
      return take(2, Conn::kOnlyIf);
    }
    if ((w == "exactly" || w == "precisely" || w == "just") &&
        (next == "when" || next == "if" || next == "whenever") &&
        cur_has_atom_ && AtomAhead(i_ + 2)) {
      exact_next_ = true;
      return take(2, Conn::kIff);
    }
    if (w == "if" && next == "and" && Word(i_ + 2) == "only" &&
        Word(i_ + 3) == "if" && cur_has_atom_) {
      return take(4, Conn::kIff);
    }
    // "as long as a holds, b holds": a standing condition.
    if (w == "as" && next == "long" && Word(i_ + 2) == "as" && IsAtom(i_ + 3)) {
      return take(3, Conn::kWhile);
    }
    // "a is true exactly in the states where b is false": equivalence.
    if ((w == "exactly" || w == "precisely") &&
        (next == "in" || next == "at") &&
        (Word(i_ + 2) == "the" || Word(i_ + 2) == "those") &&
        StepUnit(Word(i_ + 3)) &&
        (Word(i_ + 4) == "where" || Word(i_ + 4) == "when" ||
         Word(i_ + 4) == "in")) {
      exact_next_ = true;
      return take(Word(i_ + 4) == "in" && Word(i_ + 5) == "which" ? 6 : 5,
                  Conn::kIff);
    }
    // "in every state where a holds": a standing condition.
    // (So is a closing "at a step where b is false".)
    const bool closing_one =
        cur_has_atom_ && (next == "a" || next == "an" || next == "some");
    // (And "from any moment at which b occurs, …".)
    const std::string& unit = Word(i_ + 2);
    if ((w == "in" || w == "at" || (w == "from" && !closing_one)) &&
        (next == "every" || next == "each" || next == "any" || next == "all" ||
         closing_one) &&
        (StepUnit(unit) || unit == "moment" || unit == "point" ||
         unit == "time")) {
      const std::string& rel = Word(i_ + 3);
      if (rel == "where" || rel == "when" || rel == "that") {
        return take(4, Conn::kWhile);
      }
      // ("from any moment at which b occurs, a is false forever": from
      // each such step on.)
      if ((rel == "in" || rel == "at" || rel == "on") &&
          Word(i_ + 4) == "which") {
        return take(5, w == "from" ? Conn::kWhenever : Conn::kWhile);
      }
    }
    if (w == "only" && (next == "after" || next == "once")) {
      return take(2, Conn::kOnlyAfter);
    }
    // "b becomes true strictly after a does": no b up to and including a.
    // ("at some strictly later step" is an adverb.)
    if (w == "strictly" &&
        (next == "after" || (next == "later" && Word(i_ + 2) == "than"))) {
      strict_next_ = true;
      return take(2, Conn::kOnlyAfter);
    }
    // "b must hold right after": an adverb, not a connective.
    // So is an "after" / "before" that ends its clause ("b holds right
    // after and c ...") or is quantified ("b right after every a").
    static const WordSet kClauseEnd = {",", "and",   "then", "but", "or",
                                       ";", "every", "each", "any", "all"};
    const bool trailing = i_ + 1 >= w_.size() || kClauseEnd.count(next) > 0;
    // "a holds after (exactly) three (or more) steps": a count of steps,
    // no clause. So is "the state after the next state".
    const std::size_t count =
        next == "exactly" || next == "precisely" ? i_ + 2 : i_ + 1;
    if ((w == "after" || w == "before") &&
        ((CountWord(Word(count)) > 0 &&
          (StepUnit(Word(count + 1)) ||
           (Word(count + 1) == "or" && StepUnit(Word(count + 3))))) ||
         (i_ > 0 && StepUnit(prev) && !IsAtom(i_ + 1)))) {
      return std::nullopt;
    }
    // "b can only occur after a has occurred": "only" earlier in the clause.
    if (w == "after" && !trailing && cur_has_atom_ &&
        std::find(cur_.words.begin(), cur_.words.end(), "only") !=
            cur_.words.end()) {
      return take(1, Conn::kOnlyAfter);
    }
    if (w == "after" && !trailing) {
      if (prev == "right" || prev == "immediately" || prev == "directly" ||
          prev == "just") {
        cur_immediate_ = true;
      }
      return take(1, Conn::kAfter);
    }
    // "..., but go to a before that": an adverb of its clause.
    const bool anaphoric =
        (next == "that" || next == "this" || next == "it") &&
        (i_ + 2 >= w_.size() || kClauseEnd.count(Word(i_ + 2)) > 0);
    if (w == "before" && !trailing && !anaphoric) {
      return take(1, Conn::kBefore);
    }
    if (w == "prior" && next == "to") return take(2, Conn::kBefore);
    if (w == "until" || w == "till" || w == "til" || w == "untill") {
      return take(1, Conn::kUntil);
    }
    if (w == "up" && next == "until") return take(2, Conn::kUntil);
    // "avoid a on your way to b": until b is reached.
    if (w == "on" && Word(i_ + 2) == "way" && Word(i_ + 3) == "to" &&
        (next == "your" || next == "the" || next == "its" || next == "my" ||
         next == "our") &&
        cur_has_atom_ && Negative(cur_) && (IsAtom(i_ + 4) || IsAtom(i_ + 5))) {
      return take(4, Conn::kUntil);
    }
    if (w == "en" && next == "route" && Word(i_ + 2) == "to" && cur_has_atom_ &&
        Negative(cur_) && (IsAtom(i_ + 3) || IsAtom(i_ + 4))) {
      return take(3, Conn::kUntil);
    }
    // "a holds at least until b": b need not come.
    if (w == "at" && next == "least" &&
        (Word(i_ + 2) == "until" || Word(i_ + 2) == "till")) {
      return take(3, Conn::kUnless);
    }
    if (w == "unless") {
      // ("unless and until b": unless b.)
      const bool until = next == "and" && Word(i_ + 2) == "until";
      return take(until ? 3 : 1, Conn::kUnless);
    }
    if (w == "if" && next == "not") return take(2, Conn::kOtherwise);
    // "if it isn't,", "if that is not the case,": the condition before
    // denied, its else branch.
    if (w == "if") {
      static const WordSet kDenied = {"it",   "that", "this", "its",    "is",
                                      "not",  "isnt", "does", "doesnt", "the",
                                      "case", "so",   "true"};
      std::size_t end = i_ + 1;
      bool denied = false;
      while (end < w_.size() && kDenied.count(w_[end]) > 0) {
        denied = denied || w_[end] == "not" || w_[end] == "isnt" ||
                 w_[end] == "doesnt";
        ++end;
      }
      if (denied && end < w_.size() && w_[end] == ",") {
        return take(end - i_, Conn::kOtherwise);
      }
    }
    if (w == "otherwise" || w == "else") return take(1, Conn::kOtherwise);
    if (w == "or" && next == "else") return take(2, Conn::kOtherwise);
    // "a is only true when b is": "only" earlier in the clause.
    // (And "while": "b may only be written while a is held".)
    if ((w == "if" || w == "when" || w == "while") && cur_has_atom_ &&
        std::find(cur_.words.begin(), cur_.words.end(), "only") !=
            cur_.words.end()) {
      return take(1, Conn::kOnlyIf);
    }
    if (w == "on" && next == "condition" && Word(i_ + 2) == "that") {
      return take(3, Conn::kIf);
    }
    if (w == "if" || (w == "in" && next == "case") ||
        ((w == "provided" || w == "given" || w == "assuming" ||
          w == "supposing") &&
         next == "that")) {
      if (prev == "even" || prev == "as") return std::nullopt;
      return take(w == "if" ? 1 : 2, Conn::kIf);
    }
    if (w == "whenever" || w == "anytime") return take(1, Conn::kWhenever);
    // "every time a ..." is a condition; "in every time step" an adverb.
    static const WordSet kTimeUnit = {"step",    "steps",    "point", "points",
                                      "instant", "instants", "unit"};
    // ("at any time, a holds": an adverb, always.)
    if ((w == "every" || w == "each" || w == "any") &&
        (next == "time" || next == "moment") &&
        kTimeUnit.count(Word(i_ + 2)) == 0 && Word(i_ + 2) != ",") {
      return take(2, Conn::kWhenever);
    }
    if (w == "when") return take(1, Conn::kWhen);
    // ("as soon as you reach a, go to b" is a step after a, as "once" is;
    // "as soon as a holds, b holds" a standing rule.)
    if (w == "as" && next == "soon" && Word(i_ + 2) == "as") {
      return take(3, Conn::kOnce);
    }
    // "from the moment (that) a holds", "starting from the time when a
    // holds": once a holds.
    if (w == "from" && next == "the" &&
        (Word(i_ + 2) == "moment" || Word(i_ + 2) == "time" ||
         Word(i_ + 2) == "point" || Word(i_ + 2) == "instant" ||
         Word(i_ + 2) == "step")) {
      const std::string& rel = Word(i_ + 3);
      const std::size_t n =
          rel == "that" || rel == "when" || rel == "where" ? 4 : 3;
      if (IsAtom(i_ + n)) return take(n, Conn::kOnce);
    }
    if (w == "once") {
      static const WordSet kCount = {"least", "most",  "exactly", "only",
                                     "just",  "than",  "more",    "one",
                                     "and",   "again", "visit"};
      static const WordSet kSubject = {"you",   "we",   "i",     "it",
                                       "the",   "they", "robot", "drone",
                                       "after", "your", "a",     "an"};
      if (kCount.count(prev) > 0 && !IsAtom(i_ + 1)) return std::nullopt;
      if (IsAtom(i_ + 1) || kSubject.count(next) > 0) {
        return take(1, Conn::kOnce);
      }
      return std::nullopt;
    }
    if (w == "without" && AtomAhead(i_ + 1)) return take(1, Conn::kWithout);
    return std::nullopt;
  }

  // A verb after an atom starts a new clause ("go to a avoiding b"); a
  // second subject does in a leading condition ("whenever a happens b
  // must hold").
  bool ImplicitBreak() const {
    if (!cur_has_atom_ || cur_.words.empty() || cur_quantified_) return false;
    const std::string& w = w_[i_];
    const std::string& prev = cur_.words.back();
    static const WordSet kGlue = {
        "and",  "or",     "nor",   "not",    "to",       "do",       "dont",
        "must", "should", "will",  "can",    "please",   "never",    "always",
        "you",  "also",   "then",  "either", "neither",  "of",       "from",
        "at",   "in",     "the",   "is",     "are",      "be",       "was",
        "were", "has",    "have",  "had",    "followed", "preceded", "shall",
        "may",  "might",  "would", "could"};
    if (kGlue.count(prev) > 0) return false;
    // "b always precedes a", "a never holds while b holds": the adverb of
    // the subject's own verb.
    if (RelationWords().count(Word(i_ + 1)) > 0) return false;
    if ((w == "never" || w == "always" || w == "eventually") &&
        cur_.atoms.size() == 1 && cur_last_atom_ &&
        StateWords().count(Word(i_ + 1)) > 0) {
      return false;
    }
    if (OnsetWords().count(w) > 0 && AtomAhead(i_ + 1)) return true;
    return in_condition_ && IsAtom(i_) && !cur_last_atom_;
  }

  // "go through a to reach b", "stay in a to get to b": a purpose clause,
  // the goal after its means.
  bool PurposeAt() const {
    if (!cur_has_atom_ || cur_.words.empty() || w_[i_] != "to") return false;
    return (OnsetWords().count(Word(i_ + 1)) > 0 ||
            MotionWords().count(Word(i_ + 1)) > 0) &&
           AtomAhead(i_ + 2);
  }

  void AddWord(const std::string& w) {
    const bool atom = std::find(ph_.begin(), ph_.end(), w) != ph_.end();
    cur_.words.push_back(w);
    if (!atom) {
      cur_.atom.push_back(-1);
      cur_last_atom_ = false;
      return;
    }
    auto it = std::find(cur_.atoms.begin(), cur_.atoms.end(), w);
    cur_.atom.push_back(static_cast<int>(it - cur_.atoms.begin()));
    if (it == cur_.atoms.end()) cur_.atoms.push_back(w);
    cur_has_atom_ = true;
    cur_last_atom_ = true;
  }
  void NoteVerb(const std::string& w) {
    if (!cur_has_atom_ &&
        (w == "every" || w == "each" || w == "any" || w == "all")) {
      cur_quantified_ = true;
    }
    if (cur_has_atom_ && IsPredicateWord(w)) cur_has_verb_ = true;
  }
  void FlushClause() {
    if (!cur_.words.empty()) {
      prev_complete_ = cur_has_atom_ && cur_has_verb_;
      items_.push_back(std::move(cur_));
    }
    cur_ = Item{};
    cur_has_atom_ = false;
    cur_last_atom_ = false;
    cur_has_verb_ = false;
    cur_quantified_ = false;
  }
  void Emit(Conn c, bool implicit = false) {
    const bool prefix = cur_.words.empty();
    FlushClause();
    Item item;
    item.conn = c;
    item.implicit = implicit;
    item.strict = strict_next_;
    strict_next_ = false;
    item.exact = exact_next_;
    exact_next_ = false;
    item.apart = apart_next_;
    apart_next_ = false;
    item.immediate = cur_immediate_;
    cur_immediate_ = false;
    items_.push_back(std::move(item));
    // A leading condition ends at its first verb or second subject.
    in_condition_ = prefix && IsPrefixable(c);
  }

  // Merges implicit clauses that name nothing back into their neighbour,
  // collapses runs of connectives and marks the end of leading conditions.
  static std::vector<Item> Tidy(std::vector<Item> items) {
    std::vector<Item> out;
    Words named;  // the placeholders of the clauses so far
    for (std::size_t k = 0; k < items.size(); ++k) {
      Item& it = items[k];
      // ", not counting the step in which a is sent": a remark on the time
      // window before it, of what it names already.
      const bool remark =
          it.conn == Conn::kNone && !out.empty() && out.size() >= 2 &&
          (out.back().conn == Conn::kThen || out.back().conn == Conn::kAnd) &&
          (HasAnyPhrase(it, {"not counting", "not including"}) ||
           (!it.words.empty() && it.words.front() == "excluding")) &&
          std::all_of(it.atoms.begin(), it.atoms.end(), [&](auto& a) {
            return std::find(named.begin(), named.end(), a) != named.end();
          });
      if (remark) {
        out.pop_back();
        continue;
      }
      named.insert(named.end(), it.atoms.begin(), it.atoms.end());
      // (And ", including that one": the clause before it goes on.)
      const bool including = !it.words.empty() &&
                             it.words.front() == "including" &&
                             (out.empty() || out.back().conn == Conn::kThen ||
                              out.back().conn == Conn::kAnd);
      if (it.conn == Conn::kNone && it.atoms.empty() && !out.empty() &&
          ((out.back().conn == Conn::kAnd && out.back().implicit) ||
           including) &&
          out.size() >= 2) {
        out.pop_back();
        Item& prev = out.back();
        for (const std::string& w : it.words) {
          prev.words.push_back(w);
          prev.atom.push_back(-1);
        }
        continue;
      }
      if (it.conn != Conn::kNone && !out.empty() &&
          out.back().conn != Conn::kNone) {
        Conn& last = out.back().conn;
        // "visit a, but only after b": the qualifier is infix; so is a
        // closing "go to a, after going to b".
        const bool closing = IsPrefixable(it.conn) && k + 2 == items.size() &&
                             items[k + 1].conn == Conn::kNone;
        if ((it.conn == Conn::kOnlyAfter || closing) &&
            (last == Conn::kThen || last == Conn::kAnd) && out.size() >= 2) {
          last = it.conn;
          out.back().strict = it.strict;
          continue;
        }
        // ", then" / "then, " -> then; "and if" keeps both.
        if (!IsPrefixable(it.conn) && it.conn != Conn::kOtherwise) {
          // ("otherwise, go to c": the else branch stays.)
          if (it.conn == Conn::kThen || it.conn == Conn::kOr ||
              last == Conn::kAnd) {
            if (!IsPrefixable(last) && last != Conn::kOtherwise) {
              last = it.conn;
            }
          }
          continue;
        }
        // "go to a, and if ...": both stay.
      }
      out.push_back(std::move(it));
    }
    while (!out.empty() && out.back().conn != Conn::kNone) out.pop_back();
    // "so basically if a ...": talk before a leading condition says nothing.
    static const WordSet kTalk = {
        "so",      "basically", "ok",   "okay",       "um",  "uh",
        "alright", "anyway",    "like", "well",       "and", "also",
        "simply",  "honestly",  "just", "essentially"};
    if (out.size() >= 2 && out[0].conn == Conn::kNone && out[0].atoms.empty() &&
        IsPrefixable(out[1].conn) &&
        std::all_of(out[0].words.begin(), out[0].words.end(),
                    [](const std::string& w) { return kTalk.count(w) > 0; })) {
      out.erase(out.begin());
    }
    while (!out.empty() && out.front().conn != Conn::kNone &&
           !IsPrefixable(out.front().conn) &&
           !(out.front().conn == Conn::kWithout && out.size() > 1 &&
             out[1].conn == Conn::kNone)) {
      out.erase(out.begin());
    }
    // A leading condition's clause is followed by what it conditions; so
    // are its clauses joined by "or" or "until" before a "then" ("if a
    // holds or b holds then c holds").
    for (std::size_t k = 0; k + 2 < out.size(); ++k) {
      const bool leading = IsPrefixable(out[k].conn) &&
                           (k == 0 || out[k - 1].conn != Conn::kNone) &&
                           out[k + 1].conn == Conn::kNone;
      if (!leading) continue;
      std::size_t r = k + 2;
      while (r + 2 < out.size() && ConditionJoin(out[r].conn) &&
             out[r + 1].conn == Conn::kNone) {
        r += 2;
      }
      Conn& c = out[r].conn;
      if (c == Conn::kThen || (c == Conn::kAnd && r == k + 2)) {
        c = Conn::kResult;
      }
    }
    return out;
  }

  // A clause of the given words over the given placeholders.
  static Item ClauseOf(const Words& words, const Words& atoms) {
    Item it;
    for (const std::string& w : words) {
      const auto at = std::find(atoms.begin(), atoms.end(), w);
      it.words.push_back(w);
      it.atom.push_back(
          at == atoms.end() ? -1 : static_cast<int>(at - atoms.begin()));
    }
    it.atoms = atoms;
    return it;
  }

  // "either a holds or b holds, but not both": exactly one of them.
  static std::vector<Item> NotBoth(std::vector<Item> items) {
    const std::size_t n = items.size();
    if (n != 5 || items[1].conn != Conn::kOr || items[3].conn == Conn::kNone ||
        items[4].conn != Conn::kNone || !items[4].atoms.empty() ||
        (items[4].words != Words{"not", "both"} &&
         items[4].words != Words{"but", "not", "both"}) ||
        items[0].atoms.size() != 1 || items[2].atoms.size() != 1) {
      return items;
    }
    const Words atoms = {items[0].atoms.front(), items[2].atoms.front()};
    return {ClauseOf(
        {"either", atoms[0], "or", atoms[1], "holds", "but", "not", "both"},
        atoms)};
  }

  // "a holds until b holds, but b need not ever hold": the until is weak,
  // and the last clause says only that.
  static std::vector<Item> UntilNotNeeded(std::vector<Item> items) {
    // ("a holds until b holds, and b must occur", "…, which it must",
    // "…, which it eventually does": what the until says already.)
    if (items.size() >= 5 && items.back().conn == Conn::kNone &&
        items[items.size() - 2].conn != Conn::kNone &&
        SaysItComes(items.back())) {
      const Item& last = items.back();
      for (std::size_t k = items.size() - 2; k-- > 1;) {
        if (items[k].conn != Conn::kUntil) continue;
        if (last.atoms.empty() || items[k + 1].atoms == last.atoms) {
          items.resize(items.size() - 2);
        }
        break;
      }
    }
    // ("…, b need not ever hold, in which case a holds forever": what
    // the weak until says already.)
    if (items.size() >= 7 && HasPhrase(items.back(), "in which case") &&
        items[items.size() - 3].conn == Conn::kNone &&
        SaysNotNeeded(items[items.size() - 3])) {
      items.resize(items.size() - 2);
    }
    const std::size_t n = items.size();
    if (n < 5 || items[n - 2].conn == Conn::kNone) return items;
    const Item& last = items[n - 1];
    // ("a holds until b, and it may hold forever": the end need not come.)
    if (last.conn == Conn::kNone && HasAny(last, {"forever"}) &&
        HasAny(last, {"may", "might", "can", "could"}) &&
        !HasAny(last, NegationWords()) && items[n - 4].conn == Conn::kUntil &&
        (last.atoms.empty() || last.atoms == items[n - 5].atoms)) {
      items[n - 4].weak = true;
      items.resize(n - 2);
      return items;
    }
    if (last.conn != Conn::kNone || last.atoms.size() != 1 ||
        !SaysNotNeeded(last)) {
      return items;
    }
    for (std::size_t k = n - 2; k-- > 1;) {
      // (A precedence, "a only after b", "a never holds before b", is
      // weak already.)
      const Conn c = items[k].conn;
      if ((c == Conn::kUntil || c == Conn::kOnlyAfter || c == Conn::kBefore) &&
          items[k + 1].atoms == last.atoms) {
        if (c == Conn::kUntil) items[k].weak = true;
        items.resize(n - 2);
        break;
      }
    }
    return items;
  }

  // "head to b, but first go to a", "go to b, but visit a first": the
  // step marked first comes before the clause it follows.
  static std::vector<Item> FirstThingsFirst(std::vector<Item> items) {
    static const WordSet kFirst = {"first", "beforehand", "firstly"};
    for (std::size_t k = 1; k + 1 < items.size(); ++k) {
      Item& before = items[k - 1];
      Item& conn = items[k];
      Item& marked = items[k + 1];
      // ("go to a and stay there, and do not pass b on the way": the place
      // "there" is a's.)
      const bool there = HasAny(before, {"there"});
      if ((conn.conn != Conn::kAnd && conn.conn != Conn::kThen) ||
          before.conn != Conn::kNone || marked.conn != Conn::kNone ||
          marked.atoms.empty() || (before.atoms.empty() && !there)) {
        continue;
      }
      // "..., but go to a before that", "..., stopping by a on the way".
      const std::size_t n = marked.words.size();
      const bool before_that =
          n > 2 && marked.words[n - 2] == "before" &&
          (marked.words[n - 1] == "that" || marked.words[n - 1] == "this" ||
           marked.words[n - 1] == "it");
      const bool on_the_way =
          HasAnyPhrase(marked, {"on the way", "on your way", "along the way",
                                "en route", "on the way there"});
      // "head to b, passing by a": a route's via part after its goal.
      // So is "..., going through a", "..., travelling via a".
      static const WordSet kVia = {"passing", "via", "through", "thru"};
      static const WordSet kGoing = {"going",   "travelling", "traveling",
                                     "moving",  "flying",     "walking",
                                     "driving", "heading",    "cutting"};
      const bool via =
          kVia.count(marked.words.front()) > 0 ||
          (n > 1 && kGoing.count(marked.words.front()) > 0 &&
           (marked.words[1] == "through" || marked.words[1] == "via" ||
            marked.words[1] == "thru" || marked.words[1] == "past"));
      const bool leads = marked.words.front() == "first" || via ||
                         (n > 1 && kFirst.count(marked.words.back()) > 0) ||
                         before_that || on_the_way;
      const bool negative = Negative(marked);
      // "reach a, do not touch b on your way", "head to a, but do not pass
      // through b first": b is avoided until a.
      // ("do not first go through b": the negation's own "first")
      const bool marked_first =
          n > 1 &&
          (kFirst.count(marked.words.back()) > 0 ||
           HasAnyPhrase(marked, {"not first", "never first", "dont first"}));
      // ("go to a, but do not go to b before that": b is avoided until a.)
      if ((on_the_way || marked_first || before_that) && negative) {
        conn.conn = Conn::kWithout;
        continue;
      }
      // "go to a but do not enter b first" forbids b, it orders nothing.
      if (!leads || kFirst.count(before.words.front()) > 0 || negative) {
        continue;
      }
      if (k + 2 < items.size()) continue;  // only a command's last clause
      std::swap(before, marked);
      conn.conn = Conn::kThen;
      conn.implicit = false;
    }
    return items;
  }

  Words w_;
  Words ph_;
  std::size_t i_{0};
  std::vector<Item> items_;
  Item cur_;
  bool cur_has_atom_{false};
  bool cur_last_atom_{false};
  bool cur_has_verb_{false};
  bool cur_quantified_{false};
  bool in_condition_{false};
  bool cur_immediate_{false};
  bool prev_complete_{false};    // the last clause had a subject and predicate
  std::string pending_subject_;  // the next clause's elided subject
  bool anchor_next_{false};      // the next clause follows "after which"
  bool pending_copula_{false};   // ... and its elided "is"
  bool strict_next_{false};      // the connective just taken is strict
  bool exact_next_{false};       // ... is an "exactly when"
  bool apart_next_{false};       // the connective just taken is apart
};

// ---------------------------------------------------------------------------
// Clause meanings.

enum class Kind {
  kNone,       // names nothing
  kVisit,      // F a (& F b), or a route F (a & F b)
  kState,      // a holds now (conditions, general specifications)
  kNext,       // X a
  kAvoid,      // G !a
  kStay,       // G a
  kRepeat,     // G F a
  kExclusive,  // G !(a & b)
  kFormula,    // a whole formula (counting, responses)
  kPast,       // "a must have happened before": precedence in a condition
};

struct Meaning {
  Kind kind{Kind::kNone};
  Words atoms;  // temporal order
  bool ordered{false};
  std::string formula;  // kFormula
  double score{0};
  std::string pattern;
  bool spec{false};     // property English (states, no motion)
  bool persist{false};  // "... and stay there"
  int delay{0};         // "from the next step on": holds that many steps on
  bool event{false};    // "a happens", "b becomes true": a change, not a state
};
using Meanings = std::vector<Meaning>;

// The placeholders of a visit clause in temporal order: a route cue after
// a target ("to b through a", "to b by first visiting a", "to b from a")
// puts what follows it first; before every atom ("from a to b", "through a
// to b", "past a to b") the text order stands.
Words RouteOrder(const Item& c, bool* route) {
  static const WordSet kRoute = {"through", "via",    "past", "passing",
                                 "from",    "across", "thru", "first"};
  // Cues only right before a place: "fly over a to b", "walk along a",
  // "go down a" (not "sometime along the way", "go over to b").
  static const WordSet kRouteBeforePlace = {"over", "along", "down"};
  static const WordSet kTo = {"to",    "into",  "toward", "towards",
                              "reach", "until", "then"};
  Words before, moved, after;
  int state = 0;  // 0: before a cue, 1: in the via part, 2: after "to"
  *route = false;
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    // "stop at a on the way to b": what comes before is on the way.
    const bool on_the_way =
        w == "way" && i >= 2 &&
        (c.words[i - 2] == "on" || c.words[i - 2] == "along") &&
        i + 1 < c.words.size() && c.words[i + 1] == "to";
    // "to b by first visiting a", "to b by touching a", "by way of a".
    static const WordSet kByVia = {"way",      "first",    "touching",
                                   "visiting", "passing",  "going",
                                   "crossing", "entering", "stopping"};
    // ("every a from that moment on": a time, no route from a place.)
    const bool from_a_time =
        w == "from" && i + 1 < c.words.size() && c.atom[i + 1] < 0 &&
        (c.words[i + 1] == "that" || c.words[i + 1] == "this" ||
         c.words[i + 1] == "then" || c.words[i + 1] == "now" ||
         c.words[i + 1] == "there");
    const bool cue = (kRoute.count(w) > 0 && !from_a_time) || on_the_way ||
                     (kRouteBeforePlace.count(w) > 0 &&
                      i + 1 < c.words.size() && c.atom[i + 1] >= 0) ||
                     (w == "by" && i + 1 < c.words.size() &&
                      kByVia.count(c.words[i + 1]) > 0);
    if (cue) {
      *route = true;
      if (!before.empty() && state == 0) state = 1;
      continue;
    }
    // "take a to b", "go to a and take b to c": the way in text order.
    if (w == "take" || w == "taking") {
      *route = true;
      continue;
    }
    if (state == 1 && kTo.count(w) > 0) state = 2;
    if (c.atom[i] < 0) continue;
    Words& dst = state == 0 ? before : state == 1 ? moved : after;
    if (std::find(before.begin(), before.end(), w) == before.end() &&
        std::find(moved.begin(), moved.end(), w) == moved.end() &&
        std::find(after.begin(), after.end(), w) == after.end()) {
      dst.push_back(w);
    }
  }
  Words out = moved;
  out.insert(out.end(), before.begin(), before.end());
  out.insert(out.end(), after.begin(), after.end());
  return out;
}

std::string Conj(const Words& atoms, bool negate) {
  std::vector<std::string> fs;
  for (const std::string& a : atoms) fs.push_back(negate ? Not(a) : a);
  return And(fs);
}

bool CountCue(const Item& c) {
  static const WordSet kCount = {"twice", "thrice", "exactly", "precisely"};
  if (HasAny(c, kCount)) return true;
  // "three times", not "at all times".
  for (std::size_t i = 1; i < c.words.size(); ++i) {
    if (c.words[i] == "times" && c.words[i - 1] != "all" &&
        c.words[i - 1] != "future" && c.words[i - 1] != "any") {
      return true;
    }
  }
  if (HasAnyPhrase(
          c, {"at most", "more than", "fewer than", "less than", "only once",
              "just once", "no more than", "a single time"})) {
    return true;
  }
  // "visit a at least once" asks for a visit, no count.
  if (HasAnyPhrase(c, {"at least", "one time"}) &&
      !HasAnyPhrase(c, {"at least once", "at least one time"})) {
    return true;
  }
  // Adverbial "once" after an atom ("visit a once").
  for (std::size_t i = 1; i < c.words.size(); ++i) {
    if (c.words[i] == "once" && c.atom[i - 1] >= 0) return true;
  }
  return false;
}

// "within the next two steps" -> X f | X X f; "two steps later", "after
// two steps", "in two steps" -> X X f. Empty when the clause has no step
// count.
std::string BoundedSteps(const Item& c, const std::string& f) {
  static const WordSet kLater = {"later", "afterwards", "afterward", "after",
                                 "on",    "ahead",      "thereafter"};
  // "in that same step or in one of the next two steps": now too.
  const bool now_too =
      HasAnyPhrase(c, {"same step or", "same state or", "that step or",
                       "this step or", "now or"});
  if (now_too) {
    Item rest = c;
    rest.words.clear();
    bool after = false;
    for (const std::string& w : c.words) {
      if (after) rest.words.push_back(w);
      after = after || w == "or";
    }
    rest.atom.assign(rest.words.size(), -1);
    const std::string later = BoundedSteps(rest, f);
    if (!later.empty()) return Or({f, later});
  }
  // "in the next step or in the step after": one of the next two.
  if (HasAnyPhrase(
          c,
          {"next step or in the step after", "next step or the step after",
           "next state or in the state after", "next state or the state after",
           "next step or the one after", "next state or the one after"})) {
    return WithinSteps(f, 2);
  }
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    const int n = CountWord(c.words[i]);
    if (n <= 0 || n > 8 || !StepUnit(c.words[i + 1])) continue;
    // ("within two steps", "by two steps"; not "followed by b exactly
    // two steps later".)
    bool within = i > 0 && c.words[i - 1] == "by";
    for (std::size_t k = i; k-- > 0 && i - k <= 3;) {
      within = within || c.words[k] == "within";
    }
    if (within) return WithinSteps(f, n);
    // "in one of the next two steps": X f | X X f.
    if (i >= 4 && c.words[i - 1] == "next" && c.words[i - 2] == "the" &&
        c.words[i - 3] == "of" &&
        (c.words[i - 4] == "one" || c.words[i - 4] == "any" ||
         c.words[i - 4] == "some")) {
      return WithinSteps(f, n);
    }
    // "in each of the next two steps": X f & X X f.
    if (i >= 4 && c.words[i - 1] == "next" && c.words[i - 2] == "the" &&
        c.words[i - 3] == "of" &&
        (c.words[i - 4] == "each" || c.words[i - 4] == "all" ||
         c.words[i - 4] == "every")) {
      std::vector<std::string> run;
      for (int k = 1; k <= n; ++k) run.push_back(NextN(f, k));
      return And(run);
    }
    // "in the first three steps": each of them.
    if (i >= 2 && c.words[i - 1] == "first" && c.words[i - 2] == "the") {
      std::vector<std::string> run{f};
      for (int k = 1; k < n; ++k) run.push_back(NextN(f, k));
      return And(run);
    }
    // "in the next two steps" counts the current one, as the experts'
    // corpora read it: f | X f.
    if (i >= 3 && c.words[i - 1] == "next" && c.words[i - 2] == "the" &&
        (c.words[i - 3] == "in" || c.words[i - 3] == "during" ||
         c.words[i - 3] == "over" || c.words[i - 3] == "for")) {
      std::vector<std::string> alts{f};
      for (int k = 1; k < n; ++k) alts.push_back(NextN(f, k));
      // (Denied, "b does not hold in the next two steps", it is none.)
      const bool denied = !f.empty() && f.front() == '!';
      return c.words[i - 3] == "in" && !denied ? Or(alts) : And(alts);
    }
    // "after four or more steps", "at least three steps later": then or
    // any time after.
    const bool or_more =
        HasAnyPhrase(c, {"or more", "at least", "or later", "or after"});
    // ("two steps from now", "after exactly two steps".)
    const std::size_t unit = i + 1;
    const bool later =
        unit + 1 < c.words.size() &&
        (kLater.count(c.words[unit + 1]) > 0 ||
         (c.words[unit + 1] == "from" && unit + 2 < c.words.size() &&
          c.words[unit + 2] == "now"));
    // ("in exactly one state" is a count of states.)
    const bool exactly =
        i > 1 && (c.words[i - 1] == "exactly" || c.words[i - 1] == "precisely");
    const bool before =
        i > 0 && (c.words[i - 1] == "after" || c.words[i - 1] == "in" ||
                  (exactly && c.words[i - 2] == "after"));
    if (later || before) return NextN(or_more ? F(f) : f, n);
  }
  // "or more" between the count and its unit: "after 4 or more steps".
  for (std::size_t i = 0; i + 3 < c.words.size(); ++i) {
    const int n = CountWord(c.words[i]);
    if (n <= 0 || n > 8 || c.words[i + 1] != "or" ||
        (c.words[i + 2] != "more" && c.words[i + 2] != "later") ||
        !StepUnit(c.words[i + 3])) {
      continue;
    }
    return NextN(F(f), n);
  }
  // "in the third state": two steps on.
  static const std::map<std::string, int, std::less<>> kOrdinal = {
      {"first", 1}, {"second", 2}, {"third", 3},   {"fourth", 4},
      {"fifth", 5}, {"sixth", 6},  {"seventh", 7}, {"eighth", 8}};
  // ("b holds in the second step and c in the fourth": the unit elided at
  // the clause's end.)
  for (std::size_t i = 1; i < c.words.size(); ++i) {
    const auto ord = kOrdinal.find(c.words[i]);
    const bool unit =
        i + 1 < c.words.size()
            ? StepUnit(c.words[i + 1])
            : i >= 2 && (c.words[i - 2] == "in" || c.words[i - 2] == "at");
    if (ord != kOrdinal.end() && c.words[i - 1] == "the" && unit &&
        ord->second >= 2) {
      return NextN(f, ord->second - 1);
    }
  }
  // "in the next next state", "in the state after the next state": as
  // many steps as it counts.
  if (const int n = CountedSteps(c.words); n >= 2) return NextN(f, n);
  return "";
}

std::string Pairwise(const Words& atoms) {
  std::vector<std::string> fs;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    for (std::size_t j = i + 1; j < atoms.size(); ++j) {
      fs.push_back(Not(And({atoms[i], atoms[j]})));
    }
  }
  return And(fs);
}

Meanings ReadClauseCore(const Item& c, bool forced_negative);

// The count after `bound` ("at least", "at most"): "twice", "three
// times", "two states"; 0 when there is none.
int BoundCount(const Item& c, std::string_view bound) {
  std::size_t length = 0;
  const std::optional<std::size_t> at = FindPhrase(c, bound, &length);
  if (!at || *at + length >= c.words.size()) return 0;
  const std::string& w = c.words[*at + length];
  if (w == "once") return 1;
  if (w == "twice") return 2;
  if (w == "thrice") return 3;
  const int n = CountWord(w);
  const std::size_t unit = *at + length + 1;
  const bool counted = unit < c.words.size() &&
                       (c.words[unit] == "times" || c.words[unit] == "time" ||
                        StepUnit(c.words[unit]));
  return counted && n <= 8 ? n : 0;
}

// f at n distinct steps: F (f & X F (f & ...)).
std::string Occurrences(const std::string& f, int n) {
  std::string out = f;
  for (int k = 1; k < n; ++k) out = And({f, X(F(out))});
  return F(out);
}

// "stop at a", "stop by a": a place to stop at, a visit.
bool StopsAtAPlace(const Item& c) {
  return HasAnyPhrase(c, {"stop at", "stop in", "stop by"});
}

// "a eventually stops", "eventually b will stop", "it stops a": the
// placeholder is what stops (not "stop at a", a place to stop at).
bool SubjectStops(const Item& c) {
  static const WordSet kBetween = {"eventually", "will",  "must",   "finally",
                                   "never",      "does",  "doesnt", "not",
                                   "wont",       "shall", "should", "later"};
  static const WordSet kStop = {"stop", "stops", "cease", "ceases"};
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    if (c.atom[i] < 0) continue;
    std::size_t k = i + 1;
    while (k < c.words.size() && kBetween.count(c.words[k]) > 0) ++k;
    if (k >= c.words.size() || kStop.count(c.words[k]) == 0) continue;
    return k + 1 == c.words.size() || c.words[k + 1].ends_with("ing");
  }
  // "it will stop a" (a named by its gerund: "trying to print"): what
  // stops is the object.
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    if (kStop.count(c.words[i]) > 0 && c.atom[i + 1] >= 0) return true;
  }
  return false;
}

// "a holds at least three times" of a state: three steps where it holds,
// F (a & X F (a & X F a)) ("visit a three times" counts visits instead).
std::string AtLeastSteps(const std::string& f, int n) {
  std::string out = F(f);
  for (int k = 1; k < n; ++k) out = F(And({f, X(out)}));
  return out;
}
// The count a clause states of its steps ("at least three times", "at
// most once", "exactly twice", "more than two times"), as "at least n and
// at most m" (m < 0: no bound); nullopt when it states none.
std::optional<std::pair<int, int>> StepCount(const Item& c) {
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    int n = w == "once" ? 1 : w == "twice" ? 2 : w == "thrice" ? 3 : 0;
    if (n == 0 && i + 1 < c.words.size() &&
        (c.words[i + 1] == "times" || c.words[i + 1] == "time")) {
      n = CountWord(w);
    }
    if (n <= 0 || n > 6) continue;
    auto before = [&](std::string_view a, std::string_view b) {
      return i >= 2 && c.words[i - 2] == a && c.words[i - 1] == b;
    };
    const bool no_more = before("more", "than") && i >= 3 &&
                         c.words[i - 3] == "no";  // "no more than twice"
    // ("at least once" asks for one step: the plain eventually.)
    if (before("at", "least")) {
      return n > 1 ? std::optional(std::pair{n, -1}) : std::nullopt;
    }
    if (before("at", "most") || no_more) return std::pair{0, n};
    if (before("more", "than")) return std::pair{n + 1, -1};
    if (before("fewer", "than") || before("less", "than")) {
      return std::pair{0, n - 1};
    }
    if (i >= 1 &&
        (c.words[i - 1] == "exactly" || c.words[i - 1] == "precisely")) {
      return std::pair{n, n};
    }
    return std::nullopt;
  }
  return std::nullopt;
}

// Readings of property English that the mission reading lacks: bounded
// next, "from some point on ... forever", "not always", "one of",
// "at most one of", "at most once" for a state. Empty when none applies.
Meanings ReadSpecClause(const Item& c, bool forced_negative, bool neg,
                        bool always, bool eventual, bool stay, bool state,
                        const Words& order) {
  const std::string all = Conj(order, false);
  auto formula = [&](std::string f, std::string pattern, double score = 0) {
    return Meaning{Kind::kFormula, order, false,
                   std::move(f),   score, std::move(pattern)};
  };
  // "c holds at least three times", "a occurs at most once": steps of a
  // state or an event, counted (a visit's count is of arrivals).
  if (state && (!neg || HasPhrase(c, "no more than")) && !forced_negative &&
      order.size() == 1) {
    if (const auto count = StepCount(c)) {
      const auto [least, most] = *count;
      std::vector<std::string> parts;
      if (least > 0) parts.push_back(AtLeastSteps(all, least));
      if (most >= 0) parts.push_back(Not(AtLeastSteps(all, most + 1)));
      return {formula(And(parts), "step_count")};
    }
  }
  // "b holds in the next step at the latest": now or in the next step.
  // So is "at the same time or in the next step".
  if (!neg &&
      HasAnyPhrase(c, {"at the latest", "at latest", "same time or",
                       "same step or", "now or", "or in the next",
                       "or by the next", "no later than", "not later than"}) &&
      HasAnyPhrase(c, {"next step", "next state", "next cycle", "next moment",
                       "next instant", "next time step"})) {
    return {formula(Or({all, X(all)}), "by_the_next_step")};
  }
  bool listed_or = false;  // "sooner or later" lists nothing
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    listed_or = listed_or ||
                (c.words[i] == "or" && (i == 0 || c.words[i - 1] != "sooner"));
  }
  // ("if any of a, b and c is true": one of them; "avoid any of a and b"
  // avoids each.)
  const bool one_of =
      order.size() >= 2 && (HasAnyPhrase(c, {"one of", "either"}) ||
                            ((listed_or || HasPhrase(c, "any of")) && !neg));
  const bool at_most_one =
      order.size() >= 2 &&
      HasAnyPhrase(c, {"at most one", "no two", "only one of", "never two",
                       "not two", "at most 1", "no more than one"});
  // (At every step, unless the clause counts its steps: "exactly one of
  // b and c holds in the next step".)
  auto at_its_steps = [&](const std::string& f) {
    const std::string step = BoundedSteps(c, f);
    if (!step.empty()) return step;
    const int next = always ? 0 : CountedSteps(c.words);
    return next > 0 ? NextN(f, next) : G(f);
  };
  if (at_most_one && !HasAnyPhrase(c, {"at most once"})) {
    const std::string pw = Pairwise(order);
    if (HasAnyPhrase(c, {"exactly one", "precisely one"})) {
      return {formula(at_its_steps(And({Or(order), pw})), "exactly_one")};
    }
    return {formula(at_its_steps(pw), "at_most_one_of"),
            formula(G(Not(all)), "mutual_exclusion", -1.5)};
  }
  if (HasAnyPhrase(c, {"exactly one of", "precisely one of"}) &&
      order.size() >= 2) {
    return {formula(at_its_steps(And({Or(order), Pairwise(order)})),
                    "exactly_one")};
  }
  if (forced_negative) return {};
  // "either a or b holds, but not both (never both)": exactly one.
  if (order.size() >= 2 && HasAnyPhrase(c, {"not both", "never both"}) &&
      HasAny(c, {"either", "or"})) {
    const std::string one = And({Or(order), Pairwise(order)});
    return {formula(always || stay ? G(one) : one, "exactly_one")};
  }
  // Relations between two properties. "p is always followed by s (or
  // t)", "s responds to p", "s always follows p": every p is followed by
  // an s; "s precedes p", "p is preceded by s": no p before an s.
  const bool at_once = HasAny(c, {"immediately", "directly", "next"});
  if (order.size() >= 2 && !neg && HasAny(c, {"followed"}) &&
      HasAny(c, {"is", "are", "be", "always"})) {
    const Words rest(order.begin() + 1, order.end());
    const std::string effect = HasAny(c, {"or"}) ? Or(rest) : And(rest);
    // ("followed by b in the next step or the step after", "... at some
    // (strictly) later step".)
    const std::string bounded = BoundedSteps(c, effect);
    const std::string response = !bounded.empty()   ? bounded
                                 : at_once          ? X(effect)
                                 : StrictlyLater(c) ? X(F(effect))
                                                    : F(effect);
    return {formula(G(Implies(order[0], response)), "response")};
  }
  if (order.size() == 2 && !neg) {
    const std::string& a = order[0];
    const std::string& b = order[1];
    // "a leads to b", "a causes b (to hold in the next step)".
    if (HasAnyPhrase(c, {"leads to", "lead to", "results in", "result in",
                         "brings about"}) ||
        HasAny(c, {"causes", "cause", "triggers", "trigger"})) {
      return {formula(G(Implies(a, at_once ? X(b) : F(b))), "response")};
    }
    // "a is necessary for b" / "a is sufficient for b".
    if (HasAnyPhrase(c, {"necessary for", "required for", "needed for",
                         "a prerequisite for", "a precondition for"})) {
      return {formula(G(Implies(b, a)), "necessary_condition")};
    }
    if (HasAnyPhrase(c, {"sufficient for", "enough for"})) {
      return {formula(G(Implies(a, b)), "sufficient_condition")};
    }
    if (HasAnyPhrase(c, {"mutually exclusive", "exclusive of each other"})) {
      return {formula(G(Not(And({a, b}))), "mutual_exclusion")};
    }
    if (HasAny(c, {"precedes", "precede"})) {
      return {formula(W(Not(order[1]), order[0]), "precedence")};
    }
    if (HasPhrase(c, "preceded by")) {
      return {formula(W(Not(order[0]), order[1]), "precedence")};
    }
    if (HasAnyPhrase(c, {"responds to", "respond to"}) ||
        (HasAny(c, {"follows", "follow"}) && !HasAny(c, {"by"}))) {
      return {formula(G(Implies(order[1], F(order[0]))), "response")};
    }
  }
  // "a and b are the same", "a is the same as b", "a equals b".
  const bool same =
      order.size() == 2 &&
      (HasAnyPhrase(c, {"the same", "same as", "equivalent to",
                        "are equivalent", "same value", "same truth"}) ||
       HasAny(c, {"equals", "equal", "iff"})) &&
      !HasAnyPhrase(c, {"same time", "same moment", "same step", "same instant",
                        "same state", "same time step"});
  // "a and b differ", "a and b are different": not the same.
  const bool differ =
      order.size() == 2 &&
      (HasAny(c, {"differ", "differs", "different", "disagree", "unequal"}) ||
       HasAnyPhrase(c, {"not the same", "opposite values"}));
  if (same || differ) {
    std::string f = Iff(order[0], order[1]);
    if (neg != (differ && !same)) f = Not(f);
    if (always || stay) {
      f = G(f);
    } else if (eventual) {
      f = F(f);
    }
    return {formula(f, "equivalence")};
  }
  // "a alternates", "the truth of a flips at each step".
  if (order.size() == 1 && !neg &&
      (HasAny(c, {"alternates", "toggles", "flips", "alternate", "toggle",
                  "flip"}) ||
       HasAnyPhrase(c, {"every other step", "every other state",
                        "every second step", "every second state"}))) {
    const std::string& a = order.front();
    return {formula(G(And({Implies(a, X(Not(a))), Implies(Not(a), X(a))})),
                    "alternation")};
  }
  // "a holds only finitely often", "a eventually stops holding (for
  // good)": from some point on, never.
  const bool stops =
      HasAnyPhrase(
          c, {"stop holding", "stops holding", "stop being", "stops being",
              "ceases to", "cease to", "stop occurring", "stops occurring",
              "stop happening", "stops happening"}) ||
      SubjectStops(c);
  if (!neg && (HasAny(c, {"finitely"}) || stops)) {
    return {formula(F(G(Not(all))), "finitely_often")};
  }
  // "a never stops holding": it holds from here on.
  if (neg && stops) {
    return {formula(G(all), "never_stops")};
  }
  // "a is false at every later step": from the next step on ("…,
  // including that one": from this step on).
  if (state && HasAnyPhrase(c, {"every later", "all later", "each later",
                                "every subsequent", "all subsequent",
                                "each subsequent"})) {
    const std::string from_here = G(neg ? Not(all) : all);
    const bool including = HasAnyPhrase(
        c, {"including that", "including this", "including the current"});
    return {formula(including ? from_here : X(from_here), "always_later")};
  }
  // "from some point on, b never holds": finitely often.
  if (neg && !forced_negative &&
      HasAnyPhrase(c,
                   {"from some point", "from a certain point", "from some time",
                    "after some point", "from some moment"})) {
    return {formula(F(G(Not(all))), "finitely_often")};
  }
  // "a and b hold in turn", "a and b alternate".
  if (order.size() == 2 && !neg &&
      (HasAnyPhrase(c, {"in turn", "take turns", "by turns"}) ||
       HasAny(c, {"alternate", "alternately", "alternation"}))) {
    const std::string& a = order[0];
    const std::string& b = order[1];
    return {
        formula(G(And({Implies(a, X(b)), Implies(b, X(a))})), "alternation")};
  }
  // "a is true three states in a row": that many consecutive steps.
  // ("in an row": lifting writes an article "a" apart from placeholder a.)
  if (HasAnyPhrase(c, {"in a row", "in an row", "consecutive", "consecutively",
                       "successive", "in succession"})) {
    for (const std::string& w : c.words) {
      const int n = w == "twice" ? 2 : w == "thrice" ? 3 : CountWord(w);
      if (n < 2 || n > 8) continue;
      std::vector<std::string> run;
      for (int k = 0; k < n; ++k) run.push_back(NextN(all, k));
      const std::string f = And(run);
      if (neg) return {formula(G(Not(f)), "never_in_a_row")};
      if (always || stay) return {formula(G(f), "in_a_row")};
      if (eventual || !state) return {formula(F(f), "in_a_row")};
      return {formula(f, "in_a_row"), formula(F(f), "in_a_row", -1)};
    }
  }
  const std::string step = BoundedSteps(c, one_of ? Or(order) : all);
  if (!step.empty() && !neg) {
    return {formula(step, "bounded_next"), formula(F(all), "visit", -2)};
  }
  // "a is not true at all times", "it is not the case that a always holds".
  const bool plain_not =
      HasAny(c, {"not", "isnt", "doesnt", "arent", "dont"}) &&
      !HasAny(c, {"never", "avoid", "avoiding", "no"});
  // ("a and b are not both true at any point": at no point.)
  const bool at_any =
      HasAnyPhrase(c, {"at any point", "at any time", "at any step",
                       "at any moment", "in any state", "at any instant"});
  if (plain_not && (always || stay) && !eventual && !at_any) {
    return {formula(F(Not(all)), "not_always"),
            formula(G(Not(all)), "avoid", -1.5)};
  }
  if (plain_not && ((at_any && !eventual) || (eventual && !always))) {
    return {formula(G(Not(all)), "never")};
  }
  if (neg) return {};
  // "from some point on a holds forever", "a eventually stays true".
  const bool from_some_point = HasAnyPhrase(
      c, {"from some point", "from a certain point", "from some time",
          "after some point", "after a while", "from some moment"});
  // "a is true in every state after the first one": from the second on.
  if (always && !neg &&
      HasAnyPhrase(
          c, {"after the first state", "after the first step",
              "after the first one", "except the first", "but the first"})) {
    return {formula(X(G(all)), "always_after_first")};
  }
  // "b holds from some point on": from then on.
  const bool onwards =
      from_some_point && HasAny(c, {"on", "onwards", "onward"});
  if (onwards && state && !one_of) {
    return {formula(F(G(all)), "persistence")};
  }
  // "either a or b eventually holds forever": one of them for good.
  if (one_of && (eventual || from_some_point) && (always || stay)) {
    std::vector<std::string> each;
    for (const std::string& a : order) each.push_back(F(G(a)));
    return {formula(Or(each), "one_of_persistence")};
  }
  // "a is always eventually true": at every step, a later one: infinitely
  // often ("eventually always" is the persistence below).
  if (state && !one_of &&
      HasAnyPhrase(c, {"always eventually", "always finally",
                       "globally eventually", "always sooner or later"})) {
    std::vector<std::string> each;
    for (const std::string& a : order) each.push_back(G(F(a)));
    return {formula(And(each), "infinitely_often"),
            formula(G(F(all)), "infinitely_often_together", -1)};
  }
  // A motion at every time, eventually ("at any time you will visit a
  // sooner or later"), is a repetition, not a persistence.
  if ((eventual || from_some_point) && (always || stay) && (state || stay)) {
    return {formula(F(G(all)), "persistence"),
            formula(And({F(all), G(all)}), "visit_stay", -2)};
  }
  if (one_of) {
    const std::string d = Or(order);
    // "either a or b holds infinitely often": G F (a | b) is G F a | G F b.
    if (HasAny(c, {"infinitely", "repeatedly"})) {
      return {formula(G(F(d)), "one_of_repeated")};
    }
    if (always || stay) return {formula(G(d), "one_of_always")};
    if (HasAny(c, {"next"})) return {formula(X(d), "one_of_next")};
    // (A step to reach, so "go to a or b, then c" orders it.)
    const Meaning reach{Kind::kVisit, {d}, false, "", 0, "one_of_eventually"};
    if (eventual || !state) return {reach};
    Meaning later = reach;
    later.score = -1;
    return {formula(d, "one_of"), later};
  }
  // "a holds at most once": at most one step (a event's "happens at most
  // once" keeps the datasets' reading: at most one visit).
  const bool holding = HasAny(
      c, {"holds", "hold", "true", "is", "are", "false", "high", "set", "on"});
  if (holding && HasAnyPhrase(c, {"at most once", "no more than once",
                                  "not more than once", "at most one time"})) {
    return {formula(Not(F(And({all, X(F(all))}))), "at_most_once_state")};
  }
  // "a is true in exactly one state": once, and never after.
  const bool still = holding && !HasAny(c, MotionWords());
  if (still &&
      HasAnyPhrase(c, {"exactly once", "exactly one state", "exactly one step",
                       "exactly one time", "exactly one instant",
                       "exactly one moment", "precisely once"})) {
    return {formula(And({F(all), G(Implies(all, X(G(Not(all)))))}),
                    "exactly_once_state")};
  }
  // "a is true at least twice", "in at least two states", "at most three
  // times": steps where it holds, counted.
  if (still) {
    if (const int n = BoundCount(c, "at least"); n >= 2) {
      return {formula(Occurrences(all, n), "at_least_state")};
    }
    if (const int n = BoundCount(c, "at most"); n >= 2) {
      return {formula(Not(Occurrences(all, n + 1)), "at_most_state")};
    }
  }
  return {};
}

// `c` without the first of `phrases` it contains, if any.
std::optional<Item> WithoutPhrase(const Item& c,
                                  std::initializer_list<std::string_view> ps) {
  for (std::string_view phrase : ps) {
    std::size_t length = 0;
    const auto at = FindPhrase(c, phrase, &length);
    if (!at) continue;
    Item out = c;
    const auto from = static_cast<std::ptrdiff_t>(*at);
    const auto to = static_cast<std::ptrdiff_t>(*at + length);
    out.words.erase(out.words.begin() + from, out.words.begin() + to);
    out.atom.erase(out.atom.begin() + from, out.atom.begin() + to);
    return out;
  }
  return std::nullopt;
}

// "x1 is false", "a and b are not true", "the light turns off", "b does
// not hold": a negated proposition, not the clause's avoidance ("never",
// "avoid"). Such a placeholder reads as its negation ("!b") through the
// clause, and the negating words as a plain state ("b is true").
Item WithNegatedLiterals(const Item& c) {
  static const WordSet kFalse = {"false",      "low",      "unset",   "off",
                                 "deasserted", "disabled", "inactive"};
  static const WordSet kFalling = {"drops", "drop", "dropped",  "falls",
                                   "fall",  "fell", "deasserts"};
  static const WordSet kPositive = {
      "true",  "high",   "set",    "on",      "active",  "open",
      "valid", "ready",  "hold",   "holds",   "enabled", "asserted",
      "occur", "occurs", "happen", "happens", "present", "raised"};
  static const WordSet kNegatedCopula = {"isnt", "arent", "wasnt", "doesnt",
                                         "dont"};
  static const WordSet kCopula = {
      "is",    "are",  "be",   "becomes", "become", "was",     "were",
      "turns", "turn", "goes", "stays",   "stay",   "remains", "remain",
      "gets",  "get",  "been", "being",   "does",   "do",      "did"};
  static const WordSet kAux = {"will",       "would",  "must",   "should",
                               "shall",      "can",    "may",    "might",
                               "has",        "have",   "always", "also",
                               "now",        "then",   "again",  "still",
                               "eventually", "never",  "later",  "soon",
                               "finally",    "surely", "indeed", "immediately",
                               "both"};  // "a and b are never both false"
  static const WordSet kList = {"and", "or", ",", "both", "either"};
  struct Marker {
    std::size_t at;
    std::string replacement;  // empty: the word goes
    std::vector<std::size_t> subject;
  };
  std::vector<Marker> markers;
  std::vector<bool> negated(c.words.size(), false);
  // ("a must not be true and b true in the same step" denies the pair.)
  const bool pair_denied =
      HasAny(c, {"same", "simultaneously", "together", "both", "once"});
  for (std::size_t m = 1; m < c.words.size(); ++m) {
    const std::string& w = c.words[m];
    const std::string& next = m + 1 < c.words.size() ? c.words[m + 1] : "";
    Marker marker{m, "", {}};
    std::size_t verb_end = m;  // the verb chain ends before it
    // ("the request drops", "b falls": a value that goes low.)
    const bool falls = kFalling.count(w) > 0;
    if (kFalse.count(w) > 0) {
      marker.replacement = "true";
    } else if (falls) {
      marker.replacement = "holds";
    } else if (w == "not" &&
               (kPositive.count(next) > 0 ||
                (next == "be" && !pair_denied && m + 2 < c.words.size() &&
                 kPositive.count(c.words[m + 2]) > 0))) {
      // "not" goes ("b must not be true": b is false then)
    } else if (kNegatedCopula.count(w) > 0 && kPositive.count(next) > 0) {
      marker.replacement = w == "doesnt" || w == "dont" ? "does" : "is";
      verb_end = m + 1;
    } else if (next.empty() && (w == "not" || kNegatedCopula.count(w) > 0)) {
      // "a holds and b does not": the predicate is the previous clause's.
      marker.replacement = "holds";
      verb_end = w == "not" ? m : m + 1;
    } else {
      continue;
    }
    // The verb chain back to the subject: "x1 will always be false".
    // A time phrase may stand between: "x2 in the next state is false".
    std::size_t k = verb_end;
    bool copula = falls || (w == "not" && next == "be" && !pair_denied);
    while (k-- > 0 && verb_end - k <= 8 && c.atom[k] < 0) {
      const std::string& v = c.words[k];
      if (kCopula.count(v) > 0 || kNegatedCopula.count(v) > 0) {
        copula = true;
      } else if (kAux.count(v) == 0 && !IsTimeWord(v)) {
        break;
      }
    }
    if (!copula || k >= c.words.size() || c.atom[k] < 0) continue;
    // The subject: a list of placeholders ("x1 and x2 are false").
    for (std::size_t s = k + 1; s-- > 0;) {
      if (c.atom[s] >= 0) {
        marker.subject.push_back(s);
        negated[s] = true;
      } else if (kList.count(c.words[s]) == 0) {
        break;
      }
    }
    markers.push_back(std::move(marker));
  }
  if (markers.empty()) return c;
  // A placeholder named both ways in the clause keeps its words.
  std::vector<int> polarity(c.atoms.size(), 0);  // bit 1: plain, 2: negated
  for (std::size_t i = 0; i < c.words.size(); ++i) {
    if (c.atom[i] >= 0) {
      polarity[static_cast<std::size_t>(c.atom[i])] |= negated[i] ? 2 : 1;
    }
  }
  // "a and b do not hold" denies the pair, !(a & b), as the experts'
  // corpora read it; "a and b are false" and "a or b is false" negate each
  // atom.
  std::vector<bool> erase(c.words.size(), false);
  std::map<std::size_t, std::pair<std::size_t, std::string>> collapsed;
  Words words = c.words;
  for (const Marker& marker : markers) {
    const bool whole = std::all_of(
        marker.subject.begin(), marker.subject.end(), [&](std::size_t s) {
          return polarity[static_cast<std::size_t>(c.atom[s])] == 2;
        });
    if (!whole) continue;
    if (marker.replacement.empty()) {
      erase[marker.at] = true;
    } else {
      words[marker.at] = marker.replacement;
    }
    const std::size_t first = marker.subject.back();
    const std::size_t last = marker.subject.front();
    bool pair = false;
    for (std::size_t i = first; i <= last; ++i) {
      pair = pair || c.words[i] == "and" || c.words[i] == "both";
    }
    // ("a and b are false" is each false: !a & !b.)
    if (pair && marker.subject.size() >= 2 && marker.replacement != "true") {
      Words atoms;
      for (std::size_t k = marker.subject.size(); k-- > 0;) {
        atoms.push_back(c.words[marker.subject[k]]);
      }
      collapsed[first] = {last, Not(And(atoms))};
    }
  }
  Item out = c;
  out.words.clear();
  out.atom.clear();
  out.atoms.clear();
  auto add = [&](const std::string& w, bool atom) {
    out.words.push_back(w);
    if (!atom) {
      out.atom.push_back(-1);
      return;
    }
    auto it = std::find(out.atoms.begin(), out.atoms.end(), w);
    out.atom.push_back(static_cast<int>(it - out.atoms.begin()));
    if (it == out.atoms.end()) out.atoms.push_back(w);
  };
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (auto it = collapsed.find(i); it != collapsed.end()) {
      add(it->second.second, true);
      i = it->second.first;
      continue;
    }
    if (erase[i]) continue;
    const int a = c.atom[i];
    if (a < 0) {
      add(words[i], false);
    } else {
      add(polarity[static_cast<std::size_t>(a)] == 2 ? Not(words[i]) : words[i],
          true);
    }
  }
  return out;
}

// "leave a", "get out of a": a step to where a does not hold ("never
// leave a" keeps it).
Item WithLeftPlaces(const Item& c) {
  static const WordSet kLeave = {"leave", "leaves", "leaving",
                                 "exit",  "exits",  "exiting"};
  if (c.atoms.size() != 1 || !HasAny(c, kLeave) || Negative(c)) return c;
  Item out = c;
  for (std::size_t i = 0; i < out.words.size(); ++i) {
    if (kLeave.count(out.words[i]) > 0) out.words[i] = "reach";
    if (out.atom[i] >= 0) out.words[i] = Not(out.words[i]);
  }
  out.atoms = {Not(c.atoms.front())};
  return out;
}

Meanings ReadClause(const Item& item, bool forced_negative) {
  const Item c = WithNegatedLiterals(WithLeftPlaces(item));
  // "b holds eventually from the next step on": the rest of the clause,
  // one step later; a state "from ... on" holds from then on.
  if (auto later = WithoutPhrase(
          c,
          {"from the next step on", "from the next step onwards",
           "from the next step onward", "from the next state on",
           "from the next time step on", "starting from the next step",
           "starting with the next step", "from the following step on",
           "from the second step on", "from the second step onward",
           "from the second step onwards", "from the second state on",
           "from the second state onward", "from the second state onwards"})) {
    Meanings ms = ReadClause(*later, forced_negative);
    for (Meaning& m : ms) {
      if (m.kind == Kind::kState) m.kind = Kind::kStay;
      ++m.delay;
      m.pattern = "delayed_" + m.pattern;
    }
    return ms;
  }
  Meanings ms = ReadClauseCore(c, forced_negative);
  const bool motion = HasAny(c, MotionWords()) && !SubjectStops(c);
  // Property English names states, not a robot's moves.
  const bool spec =
      !motion && !HasAny(c, {"you", "your", "robot", "drone", "we"}) &&
      (HasAny(c, StateWords()) || HasAny(c, RelationWords()) ||
       HasAny(c, {"shall"}) ||
       HasAny(c, {"occur", "occurs", "happen", "happens"}) || SubjectStops(c) ||
       // "if a infinitely often, then b infinitely often"
       (c.conn == Conn::kNone && HasPhrase(c, "infinitely often") &&
        c.words.size() == c.atoms.size() + 2));
  // "b won't happen again": a property's avoidance from the next step on.
  // (So does "no further a holds until b", "no more a".)
  const bool again =
      HasAny(c, {"again", "anymore", "further"}) ||
      HasAnyPhrase(c, {"any more", "any longer", "no more", "not another"});
  const bool event =
      HasAny(c, {"happens", "happen", "occurs", "occur", "becomes", "become",
                 "became", "happened", "occurred", "turns", "gets"});
  for (Meaning& m : ms) {
    m.spec = spec;
    m.event = event;
    m.persist = c.persist && m.kind == Kind::kVisit;
    if (spec && again && m.kind == Kind::kAvoid) m.delay = 1;
  }
  return ms;
}

// "every hour", "every few minutes", "once a day": a period of the clock.
bool EveryPeriod(const Item& c) {
  static const WordSet kPeriod = {
      "hour", "hours",   "minute",  "minutes", "day",     "days", "night",
      "week", "morning", "evening", "second",  "seconds", "few",  "couple"};
  for (std::size_t i = 0; i + 1 < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    const bool every = w == "every" || w == "each" ||
                       (w == "once" && i + 2 < c.words.size() &&
                        (c.words[i + 1] == "a" || c.words[i + 1] == "an" ||
                         c.words[i + 1] == "every"));
    const std::size_t unit = w == "once" ? i + 2 : i + 1;
    if (every && unit < c.words.size() && kPeriod.count(c.words[unit]) > 0 &&
        c.atom[unit] < 0) {
      return true;
    }
  }
  return false;
}

// "the whole trip", "the entire time": the mission's every step.
bool WholeJourney(const Item& c) {
  static const WordSet kSpan = {"time",  "trip", "way",     "route",
                                "run",   "ride", "flight",  "journey",
                                "drive", "walk", "mission", "task"};
  for (std::size_t i = 0; i + 2 < c.words.size(); ++i) {
    if (c.words[i] == "the" &&
        (c.words[i + 1] == "whole" || c.words[i + 1] == "entire") &&
        kSpan.count(c.words[i + 2]) > 0) {
      return true;
    }
  }
  return false;
}

Meanings ReadClauseCore(const Item& c, bool forced_negative) {
  if (c.atoms.empty()) return {{Kind::kNone, {}, false, "", 0, "none"}};
  bool route = false;
  Words order = RouteOrder(c, &route);
  // "you can go anywhere but a and b": everywhere else, never there.
  if (HasAnyPhrase(c, {"anywhere but", "anywhere except", "everywhere but",
                       "everywhere except", "anyplace but", "anyplace except",
                       "any place but", "any place except"})) {
    return {{Kind::kAvoid, order, false, "", 0, "avoid"}};
  }
  const bool neg = forced_negative || Negative(c);
  const bool motion = HasAny(c, MotionWords()) && !SubjectStops(c);
  // (A requirement's "shall raise a": its response, a state then; so is
  // one "in that same step".)
  const bool state = (HasAny(c, StateWords()) || HasAny(c, {"shall"}) ||
                      HasAnyPhrase(c, {"same step", "same state"})) &&
                     !motion;
  const bool eventual = SaysEventually(c);
  // "a holds continuously": at every step (a motion's "continuously"
  // repeats it).
  const bool steady = !motion && HasAny(c, {"continuously", "continually"});
  const bool always =
      HasAny(c, {"always", "globally", "invariably", "constantly", "forever",
                 "permanently"}) ||
      steady ||
      HasAnyPhrase(
          c, {"at all times",      "all the time",      "every step",
              "at every",          "each step",         "from then on",
              "from that moment",  "from that point",   "from now on",
              "from there on",     "ever after",        "every state",
              "any time",          "every time step",   "each time step",
              "every time point",  "all time steps",    "thereafter",
              "from then onwards", "ever since",        "at any point",
              "at any moment",     "at any given time", "all future",
              "every future",      "throughout",        "all states",
              "all steps",         "for good",          "for ever",
              "all the states",    "all the steps",     "all the time"}) ||
      WholeJourney(c);
  const bool next =
      HasAny(c, {"next", "immediately", "instantly"}) ||
      // ("go directly to a": no detour, not the next step.)
      (HasAny(c, {"directly"}) && !motion) ||
      HasAnyPhrase(
          c, {"right after", "right away", "right afterwards", "the step after",
              "one step later", "following state", "following step",
              "subsequent state", "subsequent step", "following instant"});
  const bool repeat =
      !steady &&
      (HasAny(c,
              {"infinitely",  "repeatedly",   "patrol",       "patrolling",
               "endlessly",   "perpetually",  "continuously", "continually",
               "regularly",   "periodically", "recurrently",  "cyclically",
               "circling",    "circle",       "loop",         "looping",
               "alternating", "cycling",      "shuttle",      "shuttling"}) ||
       // ("in cycles"; "in the next cycle" is a step.)
       (HasAny(c, {"cycle", "cycles"}) &&
        !HasAny(c, {"next", "each", "every", "same", "per", "following"})) ||
       // ("every hour or so", "daily": a period, repeated; "at least
       // occasionally, forever")
       HasAny(c, {"hourly", "daily", "nightly"}) || EveryPeriod(c) ||
       (HasAny(c, {"occasionally", "sometimes"}) &&
        HasAny(c, {"forever", "always"})) ||
       HasAnyPhrase(c, {"again and again", "over and over", "every so often",
                        "from time to time", "now and then", "keep visiting",
                        "keep going", "keep returning", "keep coming",
                        "always eventually", "without end", "back and forth",
                        "to and fro"}) ||
       // ("keep swinging by a": a motion kept up)
       KeepsMoving(c) ||
       // ("never stop at b" is no visit at all)
       (HasAnyPhrase(c, {"never stop", "not stop", "dont stop"}) &&
        !StopsAtAPlace(c)));
  const bool stay = HasAny(c, {"stay", "remain", "wait", "staying", "remaining",
                               "stays", "remains", "keep", "keeps", "persist",
                               "persists", "persisting"}) &&
                    !repeat;
  // A permission ("then you may stay at a or go to b", "you can now head
  // to b") obliges nothing; the obligation reading is the alternative.
  // "could you go to a" asks politely: a request, not a permission.
  const bool request =
      HasAnyPhrase(c, {"could you", "can you", "would you", "will you",
                       "may you", "could u", "can u"});
  const bool permission =
      !neg && !request &&
      !HasAny(c, {"only", "must", "have", "need", "should"}) &&
      (HasAny(c, PermissionWords()) ||
       HasAnyPhrase(c, {"free to", "feel free", "as many times as you",
                        "as often as you"})) &&
      (motion || stay);
  if (permission) {
    return {{Kind::kNone, order, false, "", 0, "permission"},
            {Kind::kVisit, order, false, "", -2, "visit"}};
  }
  if (Meanings spec = ReadSpecClause(c, forced_negative, neg, always, eventual,
                                     stay, state, order);
      !spec.empty()) {
    return spec;
  }
  // "go to a by only stepping in b", "only through b", "from b only": b
  // holds throughout, the rest are goals.
  if (!neg) {
    static const WordSet kWithin = {"in",     "through", "within", "on",
                                    "inside", "via",     "along",  "from"};
    Words held, goals;
    for (std::size_t i = 0; i < c.words.size(); ++i) {
      if (c.atom[i] < 0) continue;
      // "only <...> in b" or "in b only".
      const bool place = i > 0 && kWithin.count(c.words[i - 1]) > 0;
      bool only = place && i + 1 < c.words.size() && c.words[i + 1] == "only";
      for (std::size_t k = i; k-- > 0 && i - k <= 4 && c.atom[k] < 0;) {
        only = only || (place && c.words[k] == "only");
      }
      Words& dst = only ? held : goals;
      if (std::find(dst.begin(), dst.end(), c.words[i]) == dst.end()) {
        dst.push_back(c.words[i]);
      }
    }
    if (!held.empty() && goals.empty()) {
      return {{Kind::kStay, held, false, "", 0, "stay_within"},
              {Kind::kVisit, order, false, "", -1.5, "visit"}};
    }
    if (!held.empty()) {
      return {{Kind::kFormula, order, false,
               And({Visit(goals), G(Conj(held, false))}), 0, "stay_within"},
              {Kind::kVisit, order, true, "", -1.5, "route"}};
    }
  }
  // "never move outside of b" stays in b; "stay outside of b" avoids it.
  // ("never move away from b" stays there too; "stay away from b" avoids
  // it.)
  const bool leave =
      HasAny(c, {"leave", "leaves", "leaving", "exit", "exits", "exiting",
                 "depart", "departs", "abandon", "quit"}) ||
      (HasAny(c, {"outside"}) && !KeepsOut(c)) ||
      (HasPhrase(c, "away from") && HasAny(c, MotionWords()) &&
       !HasAny(c, {"stay", "stays", "keep", "keeps", "remain", "remains"}));
  // ("a and b are never both true" is a pair; "avoid both a and b" each.)
  const auto both = std::find(c.words.begin(), c.words.end(), "both");
  const auto first_atom =
      std::find_if(c.atom.begin(), c.atom.end(), [](int k) { return k >= 0; });
  const bool both_of_the_pair =
      both != c.words.end() &&
      first_atom - c.atom.begin() < both - c.words.begin();
  const bool together =
      HasAny(c, {"together", "simultaneously", "concurrently"}) ||
      both_of_the_pair ||
      HasAnyPhrase(c,
                   {"same time", "at once", "mutually exclusive", "same moment",
                    "same step", "same state", "same instant"});

  // "eventually a and b hold together": one state of both ("both" alone
  // does not say at once: "both a and b hold eventually"). So is a list
  // of states after an opening "eventually" ("eventually a and b are
  // true": there is a point where they are; "a and b are eventually true"
  // may be each).
  const std::size_t lead = !c.words.empty() && c.words[0] == "and" ? 1 : 0;
  const bool eventually_the_list =
      c.words.size() > lead + 3 && c.words[lead] == "eventually" &&
      c.atom[lead + 1] >= 0 && c.words[lead + 2] == "and" && state && !motion &&
      !HasAny(c, {"or", "each", "both", "either"});
  const bool at_once =
      eventually_the_list ||
      (together &&
       (!HasAny(c, {"both"}) ||
        HasAny(c, {"together", "simultaneously", "concurrently"}) ||
        HasAnyPhrase(c, {"same time", "at once", "same moment", "same step"})));
  if (at_once && !neg && !forced_negative && c.atoms.size() >= 2 &&
      !HasAny(c, {"all"})) {
    const std::string both = Conj(order, false);
    // ("a and b are true simultaneously infinitely often": G F.)
    const std::string f = HasAny(c, {"infinitely"}) ? G(F(both))
                          : always || stay          ? G(both)
                          : eventual || !state      ? F(both)
                                                    : both;
    return {{Kind::kFormula, order, false, f, 0, "together"},
            {Kind::kVisit, order, false, "", -1.5, "visit"}};
  }
  if (!forced_negative && CountCue(c)) {
    std::ostringstream text;
    for (const std::string& w : c.words) text << w << ' ';
    Meanings out;
    for (const Reading& r : ReadPatterns(text.str(), c.atoms)) {
      out.push_back(
          {Kind::kFormula, c.atoms, false, r.formula, r.score, r.pattern});
    }
    if (!out.empty()) return out;
  }
  // "b right after every a": the quantified atom is the trigger.
  if (c.atoms.size() == 2 && !neg) {
    for (std::size_t i = 1; i < c.words.size(); ++i) {
      if (c.atom[i] <= 0) continue;  // a later atom, quantified
      const std::string& q = c.words[i - 1];
      if (q != "each" && q != "every" && q != "any" && q != "all") continue;
      const std::string& trig = c.atoms[static_cast<std::size_t>(c.atom[i])];
      const std::string& resp = c.atoms[0];
      if (next) {
        return {{Kind::kFormula, c.atoms, false, G(Implies(trig, X(resp))), 0,
                 "response_next"}};
      }
      return {{Kind::kFormula, c.atoms, false, G(Implies(trig, F(resp))), 0,
               "response"}};
    }
  }
  // "each a is followed by b", "every a is answered by b sooner or later"
  // ("visit all three places a, b and c" is a list of goals).
  if (c.atoms.size() >= 2 && !neg && !motion && c.atom[0] < 0) {
    std::size_t first = 0;
    while (first < c.words.size() && c.atom[first] < 0) ++first;
    // ("each of a and b holds infinitely often" lists them.)
    bool quantified = false;
    for (std::size_t i = 0; i < first; ++i) {
      quantified =
          quantified || ((c.words[i] == "each" || c.words[i] == "every" ||
                          c.words[i] == "any" || c.words[i] == "all") &&
                         c.words[i + 1] != "of" && c.words[i + 1] != "one");
    }
    if (quantified) {
      const Words trig(c.atoms.begin(), c.atoms.end() - 1);
      const std::string& resp = c.atoms.back();
      const std::string t = Conj(trig, false);
      // "every process that is a infinitely often gets b infinitely
      // often": a fairness, G F a -> G F b.
      if (std::count(c.words.begin(), c.words.end(), "infinitely") == 2) {
        return {{Kind::kFormula, c.atoms, false, Implies(G(F(t)), G(F(resp))),
                 0, "fairness"}};
      }
      if (next) {
        return {{Kind::kFormula, c.atoms, false, G(Implies(t, X(resp))), 0,
                 "response_next"}};
      }
      return {{Kind::kFormula, c.atoms, false, G(Implies(t, F(resp))), 0,
               "response"},
              {Kind::kFormula, c.atoms, false, G(Implies(t, resp)), -1.5,
               "invariant_implication"}};
    }
  }
  if (neg) {
    // "avoid going to a through b": the way through b is forbidden, a is
    // the goal.
    if (route && order.size() == 2 && !forced_negative &&
        HasAny(c, {"through", "via", "thru", "past"}) &&
        HasAny(c, {"to", "into", "reach", "reaching", "toward", "towards"}) &&
        !HasAny(c, {"or", "and", "nor"})) {
      return {{Kind::kFormula, order, false, U(Not(order[0]), order[1]), 0,
               "avoided_route"},
              {Kind::kAvoid, order, false, "", -1.5, "avoid"}};
    }
    // "never stop visiting a" repeats; "never stop at a" avoids a.
    const bool stop =
        HasAny(c, {"stop", "stopping", "cease", "end"}) && !StopsAtAPlace(c);
    if (stop && !forced_negative) {
      return {{Kind::kRepeat, order, false, "", 0, "patrolling"}};
    }
    // "do not leave a", and "without leaving a" (a forced negation):
    // stay in a.
    if (leave) {
      return {{Kind::kStay, order, false, "", 0, "stay"},
              {Kind::kAvoid, order, false, "", -2, "avoid"}};
    }
    // "b must not hold in the next step": not b then, not for good.
    if (!motion && !forced_negative &&
        (HasAny(c, {"next"}) ||
         HasAnyPhrase(c, {"following step", "following state"}))) {
      return {
          {Kind::kFormula, order, false, X(Conj(order, true)), 0, "next_not"},
          {Kind::kAvoid, order, false, "", -1.5, "avoid"}};
    }
    if (together && c.atoms.size() >= 3 && !HasAny(c, {"all"})) {
      return {{Kind::kFormula, order, false, G(Pairwise(order)), 0,
               "mutual_exclusion_pairwise"},
              {Kind::kExclusive, order, false, "", -1, "mutual_exclusion"}};
    }
    if (together && c.atoms.size() >= 2) {
      return {{Kind::kExclusive, order, false, "", 0, "mutual_exclusion"},
              {Kind::kAvoid, order, false, "", -1.5, "avoid"}};
    }
    return {{Kind::kAvoid, order, false, "", 0, "avoid"}};
  }
  // "a must have happened before", "b happened before": what a condition
  // requires earlier.
  if (HasAny(c, {"have", "has", "had", "happened", "occurred", "held", "was",
                 "were", "became"}) &&
      HasAny(c, {"before", "earlier", "previously", "beforehand", "already",
                 "prior"})) {
    return {{Kind::kPast, order, false, "", 0, "precedence"},
            {Kind::kState, order, false, "", -1.5, "state"}};
  }
  // ("always go through a to get to b": a route, said emphatically)
  if (repeat || (always && motion && !stay && !(route && order.size() >= 2))) {
    return {{Kind::kRepeat, order, false, "", 0, "patrolling"},
            {Kind::kVisit, order, false, "", -2, "visit"}};
  }
  if (stay || (always && !eventual)) {
    return {{Kind::kStay, order, false, "", 0, "stay"},
            {Kind::kVisit, order, false, "", -2, "visit"}};
  }
  if (next && !motion) {
    return {{Kind::kNext, order, false, "", 0, "next"},
            {Kind::kState, order, false, "", -1.5, "state"}};
  }
  if (state && !eventual) {
    return {{Kind::kState, order, false, "", 0, "state"},
            {Kind::kVisit, order, false, "", -1, "visit"}};
  }
  const bool ordered =
      route ||
      HasAny(c, {"order", "sequence", "respectively", "sequentially",
                 "successively", "consecutively", "succession"}) ||
      HasAnyPhrase(c, {"one after the other", "one after another", "one by one",
                       "in turn"});
  if (next && c.atoms.size() == 1) {
    return {{Kind::kNext, order, false, "", 0, "next"},
            {Kind::kVisit, order, false, "", -1, "visit"}};
  }
  if (c.atoms.size() == 1)
    return {{Kind::kVisit, order, false, "", 0, "visit"}};
  const bool any_order =
      HasAnyPhrase(c, {"any order", "no order", "no particular", "no specific",
                       "whatever order", "either order", "whichever order",
                       "not matter", "doesnt matter", "which first"});
  if (ordered && !any_order) {
    return {{Kind::kVisit, order, true, "", 0, "route"},
            {Kind::kVisit, order, false, "", -1.5, "visit"}};
  }
  return {{Kind::kVisit, order, false, "", 0, "visit"},
          {Kind::kVisit, order, true, "", -1.5, "route"}};
}

// ---------------------------------------------------------------------------
// The tree and its missions.

struct Node {
  enum class Type {
    kLeaf,
    kSeq,
    kAnd,
    kOr,
    kUntil,
    kCond,
    kOnlyAfter,
    kWithout,
    kRelease,  // kids: {released, releaser}: releaser R released
    kDelay,    // "in the next step, <rest>": the rest `steps` steps on
    kPrecedes  // kids: {p, r}: "p holds (at least once) before r holds"
  };
  Type type{Type::kAnd};
  Conn conn{Conn::kNone};
  bool immediate{false};   // "right after"
  bool weak{false};        // kUntil: "unless", a precedence (W)
  bool strict{false};      // kOnlyAfter: "strictly after", not at the same step
  bool every_step{false};  // kCond: "unless", "only if", "a always holds if b"
  int leaf{-1};            // index into the leaves' meanings
  int steps{0};            // kDelay
  std::vector<Node> kids;
};

// A mission: steps reached in order, each optionally guarded ("!b until
// a") or immediate (the step right after the previous one), plus standing
// constraints.
struct Step {
  std::string event;
  std::string guard;
  bool immediate{false};
  std::vector<std::string> scoped;  // constraints from this step on
  bool weak{false};                 // the guard may hold for good (W)
  bool initial{false};  // a property's state: holds where the step starts
  bool strict{false};   // a property's "at some later point": X F
};
struct Mission {
  std::vector<Step> steps;
  std::vector<std::string> constraints;
};

std::string ToFormula(const Mission& m) {
  std::string tail;
  for (std::size_t i = m.steps.size(); i-- > 0;) {
    const Step& s = m.steps[i];
    std::vector<std::string> inner{s.event};
    inner.insert(inner.end(), s.scoped.begin(), s.scoped.end());
    if (!tail.empty()) inner.push_back(tail);
    const std::string in = And(inner);
    tail = !s.guard.empty()      ? (s.weak ? W(s.guard, in) : U(s.guard, in))
           : s.immediate         ? X(in)
           : s.initial && i == 0 ? in
           : s.strict            ? X(F(in))
                                 : F(in);
  }
  std::vector<std::string> parts;
  if (!tail.empty()) parts.push_back(tail);
  parts.insert(parts.end(), m.constraints.begin(), m.constraints.end());
  if (parts.empty()) return "";
  return And(parts);
}

class Composer {
 public:
  explicit Composer(std::vector<Item> items) : items_(std::move(items)) {}

  std::optional<Node> Parse() {
    if (items_.empty()) return std::nullopt;
    return Parse(0, items_.size());
  }
  int clauses() const { return static_cast<int>(leaves_.size()); }
  // A bare "always" / "at every step" qualified the whole command.
  void set_global(bool g) { global_ = g; }
  void set_framed(bool f) { framed_ = f; }
  void set_denied(bool d) { denied_ = d; }
  int dangling() const {
    return static_cast<int>(
        std::count_if(leaves_.begin(), leaves_.end(), [](const Meanings& m) {
          return m.front().kind == Kind::kNone &&
                 m.front().pattern != "permission";
        }));
  }

  // "go to b avoiding a; once you reach b you may go to a": a place the
  // mission avoids and later permits is avoided only until the goal.
  void PermittedAfterTheGoal(Mission& m) const {
    if (m.steps.empty()) return;
    const std::string& goal = m.steps.back().event;
    for (const Meanings& leaf : leaves_) {
      if (leaf.front().pattern != "permission") continue;
      for (const std::string& a : leaf.front().atoms) {
        if (a == goal) continue;
        for (std::string& c : m.constraints) {
          if (c == G(Not(a))) c = U(Not(a), goal);
        }
      }
    }
  }

  // Every clause that names something reads as property English.
  bool spec() const {
    bool any = false;
    for (const Meanings& m : leaves_) {
      if (m.front().kind == Kind::kNone) continue;
      if (!m.front().spec) return false;
      any = true;
    }
    return any;
  }

  // Alternative readings: every choice at its first option, then each
  // choice point in turn at each of its other options.
  Readings Emit(const Node& root) {
    // The choice points are the leaves plus node-level options, numbered
    // while walking; a first walk counts them.
    choice_.clear();
    options_.clear();
    Walk(root);
    Readings out;
    const std::vector<int> counts = options_;
    choice_.assign(counts.size(), 0);
    auto add = [&] {
      score_ = 0;
      pattern_.clear();
      next_point_ = 0;
      Mission m = MissionOf(root, false);
      PermittedAfterTheGoal(m);
      std::string f = ToFormula(m);
      if (global_ && !f.empty() && f.rfind("G ", 0) != 0) f = G(f);
      if (!f.empty()) out.push_back({f, score_, "reader:" + pattern_});
    };
    add();
    for (std::size_t p = 0; p < counts.size(); ++p) {
      for (int o = 1; o < counts[p]; ++o) {
        choice_.assign(counts.size(), 0);
        choice_[p] = o;
        add();
        if (out.size() >= 24) return out;
      }
    }
    return out;
  }

 private:
  // ---- parsing -------------------------------------------------------
  Node Leaf(std::size_t k, bool forced_negative) {
    Node n;
    n.type = Node::Type::kLeaf;
    n.leaf = static_cast<int>(leaves_.size());
    leaves_.push_back(ReadClause(items_[k], forced_negative));
    leaf_items_.push_back(k);
    return n;
  }

  // The clause a leaf reads (an empty one for other nodes).
  const Item& Clause(const Node& n) const {
    static const Item kNoClause;
    return n.type == Node::Type::kLeaf
               ? items_[leaf_items_[static_cast<std::size_t>(n.leaf)]]
               : kNoClause;
  }

  // A clause of placeholders alone ("b", "b and c"): after "implies" it
  // is a state, not a goal.
  bool BareLeaf(const Node& n) const {
    if (n.type != Node::Type::kLeaf) return false;
    const Item& item = Clause(n);
    for (std::size_t i = 0; i < item.words.size(); ++i) {
      const std::string& w = item.words[i];
      if (item.atom[i] < 0 && w != "and" && w != "both") return false;
    }
    return true;
  }

  // The steps of item k if it is a clause of time words alone.
  int TimeClauseSteps(std::size_t k) const {
    const Item& it = items_[k];
    return it.conn == Conn::kNone && it.atoms.empty()
               ? TimePhraseSteps(it.words)
               : 0;
  }

  Node Parse(std::size_t lo, std::size_t hi) {
    if (lo >= hi) return Node{};
    if (IsPrefixable(items_[lo].conn)) return ParseLeading(lo, hi);
    // "in the next step, c holds until a holds or always c holds": the
    // fronted time scopes the rest, up to the next fronted time ("…, and
    // in the state after the next state c is false") or a time counted
    // from now ("…, and two steps from now c holds").
    if (const int steps = TimeClauseSteps(lo);
        steps > 0 && lo + 2 < hi && items_[lo + 1].conn != Conn::kNone &&
        !IsPrefixable(items_[lo + 1].conn)) {
      std::size_t end = lo + 2;
      while (end + 1 < hi && !(items_[end].conn != Conn::kNone &&
                               (TimeClauseSteps(end + 1) > 0 ||
                                HasPhrase(items_[end + 1], "from now")))) {
        ++end;
      }
      if (end + 1 >= hi) end = hi;
      Node delayed;
      delayed.type = Node::Type::kDelay;
      delayed.steps = steps;
      delayed.kids = {Parse(lo + 2, end)};
      if (end == hi) return delayed;
      Node n;
      n.type = items_[end].conn == Conn::kOr     ? Node::Type::kOr
               : items_[end].conn == Conn::kThen ? Node::Type::kSeq
                                                 : Node::Type::kAnd;
      n.kids = {delayed, Parse(end + 1, hi)};
      return n;
    }
    // "without ever using b, go to a": b is avoided throughout.
    if (items_[lo].conn == Conn::kWithout && lo + 1 < hi &&
        items_[lo + 1].conn == Conn::kNone) {
      Node n;
      n.type = Node::Type::kAnd;
      n.kids = {Leaf(lo + 1, true)};
      std::size_t rest = lo + 2;
      if (rest < hi && items_[rest].conn != Conn::kNone &&
          !IsPrefixable(items_[rest].conn)) {
        ++rest;
      }
      if (rest < hi) n.kids.push_back(Parse(rest, hi));
      return n.kids.size() == 1 ? n.kids.front() : n;
    }
    // The first leading condition takes the rest of the command.
    std::size_t end = hi;
    for (std::size_t k = lo + 1; k < hi; ++k) {
      if (IsPrefixable(items_[k].conn) && items_[k - 1].conn != Conn::kNone) {
        end = k;
        break;
      }
    }
    // "or" between clauses binds loosest, then "and", then sequence.
    for (Conn split : {Conn::kOr, Conn::kAnd, Conn::kThen}) {
      std::vector<std::size_t> at;
      for (std::size_t k = lo; k < end; ++k) {
        // (A time phrase's own break, "then in the next step | b holds",
        // stays with its clause: the fronted time below.)
        const bool time_break = split == Conn::kThen && items_[k].implicit &&
                                k > lo + 1 && TimeClauseSteps(k - 1) > 0 &&
                                items_[k - 2].conn != Conn::kNone;
        if (items_[k].conn == split && !UntilsStates(k) && !time_break) {
          at.push_back(k);
        }
      }
      // Before a leading condition only the connective right before it
      // splits ("go to a and if ...").
      if (at.empty() || (end < hi && at.back() != end - 1)) continue;
      Node n;
      n.type = split == Conn::kOr    ? Node::Type::kOr
               : split == Conn::kAnd ? Node::Type::kAnd
                                     : Node::Type::kSeq;
      std::size_t from = lo;
      for (std::size_t k : at) {
        n.kids.push_back(Parse(from, k));
        from = k + 1;
      }
      n.kids.push_back(Parse(from, hi));
      // "a holds, then in the next step b holds": the time phrase orders
      // the properties; "then" adds nothing.
      if (n.type == Node::Type::kSeq && n.kids.size() == 2 &&
          n.kids[1].type == Node::Type::kDelay && AllSpec(n.kids[0]) &&
          AllSpec(n.kids[1].kids[0])) {
        n.type = Node::Type::kAnd;
      }
      return AnchoredAfter(std::move(n));
    }
    if (hi - lo == 1) {
      return items_[lo].conn == Conn::kNone ? Leaf(lo, false) : Node{};
    }
    // Infix: <clause> <connective> <rest>.
    const Conn c = items_[lo + 1].conn;
    const bool left_negative =
        items_[lo].conn == Conn::kNone && Negative(items_[lo]);
    Node left = Leaf(lo, false);
    Node n;
    switch (c) {
      case Conn::kRelease:
        // "b releases a": the right clause holds until the left one.
        n.type = Node::Type::kRelease;
        n.kids = {Parse(lo + 2, hi), left};
        return n;
      case Conn::kReleasedBy:
        n.type = Node::Type::kRelease;
        n.kids = {left, Parse(lo + 2, hi)};
        return n;
      case Conn::kUntil:
      case Conn::kUnless:
        // "a never holds unless b holds": a property's necessary condition,
        // G (a -> b).
        if (c == Conn::kUnless && left_negative && IsSpecLeaf(left) &&
            lo + 3 == hi) {
          items_.push_back(WithoutNegation(items_[lo]));
          Node held = Leaf(items_.size() - 1, false);
          n.type = Node::Type::kCond;
          n.conn = Conn::kIf;
          n.every_step = true;
          n.kids = {held, Parse(lo + 2, hi)};
          return n;
        }
        // "go to a unless b is true": an order unless a state holds, "if b
        // is not true, go to a" (a mission's "do not go to b unless ..."
        // orders the visits, below).
        if (c == Conn::kUnless && !left_negative && !IsSpecLeaf(left) &&
            HasAny(items_[lo], MotionWords()) && lo + 3 == hi &&
            items_[lo + 2].conn == Conn::kNone &&
            HasAny(items_[lo + 2], {"is", "are"}) &&
            !Negative(items_[lo + 2])) {
          items_.push_back(DeniedState(items_[lo + 2]));
          n.type = Node::Type::kCond;
          n.conn = Conn::kIf;
          n.kids = {Leaf(items_.size() - 1, false), left};
          return n;
        }
        n.type = Node::Type::kUntil;
        // "a holds unless b" (a property) is W; a mission's "do not go to b
        // unless you have visited a" keeps the datasets' U. (An until whose
        // end "need not" come is W too.)
        // ("stay in a unless b" too: b need not come.)
        n.weak = items_[lo + 1].weak ||
                 (c == Conn::kUnless &&
                  (leaves_[static_cast<std::size_t>(left.leaf)].front().spec ||
                   (!left_negative &&
                    leaves_[static_cast<std::size_t>(left.leaf)].front().kind ==
                        Kind::kStay)));
        n.kids = {left, Parse(lo + 2, hi)};
        return n;
      case Conn::kBefore:
        // ("b is false at every step before a": universality before a.)
        if (left_negative ||
            (IsSpecLeaf(left) &&
             HasAnyPhrase(items_[lo], {"every step", "every state", "all steps",
                                       "all states", "at all times"}))) {
          // "b never occurs before a" states a property: a need not occur
          // ("... before a eventually holds": it must).
          n.type = Node::Type::kUntil;
          n.kids = {left, Parse(lo + 2, hi)};
          n.weak = leaves_[static_cast<std::size_t>(left.leaf)].front().spec &&
                   !(n.kids[1].type == Node::Type::kLeaf &&
                     HasAny(Clause(n.kids[1]), {"eventually", "finally"}));
        } else {
          // "b holds at least once before a holds": a property's existence
          // before a, which need not come; a mission's "visit b before a"
          // is a sequence.
          Node right = Parse(lo + 2, hi);
          SharePredicate(left, right);
          n.type = IsSpecLeaf(left) && IsSpecLeaf(right) ? Node::Type::kPrecedes
                                                         : Node::Type::kSeq;
          n.kids = {left, right};
        }
        return n;
      case Conn::kAfter:
      case Conn::kOnce:
        n.type = Node::Type::kCond;
        n.conn = c;
        n.immediate = items_[lo + 1].immediate;
        n.kids = {Parse(lo + 2, hi), left};
        return n;
      case Conn::kIf:
      case Conn::kWhen:
      case Conn::kWhenever:
      case Conn::kWhile:
      case Conn::kIff:
        n.type = Node::Type::kCond;
        n.conn = c;
        n.kids = {ExceptedCondition(lo + 2, hi), left};
        SharePredicate(left, n.kids[0]);
        SharePredicate(n.kids[0], left);
        n.every_step = c == Conn::kIff ? items_[lo + 1].exact
                                       : AlwaysAtTheConditionsSteps(left, c);
        return n;
      case Conn::kImplies:
        // Logic's vocabulary: bare placeholders on either side are states
        // of property English.
        n.type = Node::Type::kCond;
        n.conn = c;
        n.kids = {left, Parse(lo + 2, hi)};
        for (const Node& k : n.kids) {
          if (!BareLeaf(k)) continue;
          for (Meaning& m : leaves_[static_cast<std::size_t>(k.leaf)]) {
            m.spec = true;
          }
        }
        return n;
      case Conn::kOnlyIf:
        // "a is true only when b is": a property's necessary condition; a
        // mission's "visit b only if you have seen a" is a precedence.
        // "a can only happen if b happened before" is a precedence.
        if (IsSpecLeaf(left)) {
          Node right = Parse(lo + 2, hi);
          SharePredicate(left, right);
          n.type =
              IsPastLeaf(right) ? Node::Type::kOnlyAfter : Node::Type::kCond;
          n.conn = Conn::kIf;
          n.every_step = true;
          n.kids = {left, right};
          return n;
        }
        {
          // ("enter a only when the light is on": a visit's necessary
          // state, at every step.)
          Node right = Parse(lo + 2, hi);
          if (AllSpec(right) && !HasPastLeaf(right) && StatesOnly(right)) {
            n.type = Node::Type::kCond;
            n.conn = Conn::kIf;
            n.every_step = true;
            n.kids = {left, right};
            return n;
          }
          n.type = Node::Type::kOnlyAfter;
          n.kids = {left, std::move(right)};
          return n;
        }
      case Conn::kOnlyAfter:
        n.type = Node::Type::kOnlyAfter;
        n.strict = items_[lo + 1].strict;
        n.kids = {left, Parse(lo + 2, hi)};
        return n;
      case Conn::kWithout: {
        // "a is never true without b": a property's necessary condition, at
        // the same step, G (a -> b) (a mission's "do not visit a without
        // visiting b" orders the visits).
        // ("b never holds twice without a in between", "no p without a q
        // before it" count or order steps.)
        if (left_negative && IsSpecLeaf(left) && lo + 3 == hi &&
            items_[lo + 2].conn == Conn::kNone &&
            !HasAny(items_[lo], {"twice", "again", "more"}) &&
            !HasAny(items_[lo + 2], {"before", "after", "between", "earlier",
                                     "first", "previously", "beforehand"})) {
          items_.push_back(WithoutNegation(items_[lo]));
          Node held = Leaf(items_.size() - 1, false);
          // (A bare "b" is b holding.)
          Item needed = items_[lo + 2];
          if (!HasAny(needed, StateWords())) {
            needed.words.emplace_back("holds");
            needed.atom.push_back(-1);
          }
          items_.push_back(std::move(needed));
          Node right = Leaf(items_.size() - 1, false);
          n.type = Node::Type::kCond;
          n.conn = Conn::kIf;
          n.every_step = true;
          n.kids = {held, right};
          return n;
        }
        n.type = left_negative ? Node::Type::kUntil : Node::Type::kWithout;
        Node right = lo + 3 == hi && items_[lo + 2].conn == Conn::kNone
                         ? Leaf(lo + 2, !left_negative)
                         : Parse(lo + 2, hi);
        n.kids = {left, right};
        return n;
      }
      default:
        n.type = c == Conn::kOr ? Node::Type::kOr : Node::Type::kAnd;
        n.kids = {left, Parse(lo + 2, hi)};
        return AnchoredAfter(std::move(n));
    }
  }

  // "b holds whenever a holds, unless c is true": the exception denies a
  // state in the condition, a & !c (not a weak until).
  Node ExceptedCondition(std::size_t lo, std::size_t hi) {
    if (hi != lo + 3 || items_[lo + 1].conn != Conn::kUnless ||
        items_[lo].conn != Conn::kNone || items_[lo + 2].conn != Conn::kNone ||
        !HasAny(items_[lo + 2], {"is", "are"}) || Negative(items_[lo + 2])) {
      return Parse(lo, hi);
    }
    items_.push_back(DeniedState(items_[lo + 2]));
    Node n;
    n.type = Node::Type::kAnd;
    n.kids = {Leaf(lo, false), Leaf(items_.size() - 1, false)};
    return n;
  }

  // "a holds now and never afterwards": a conjunct anchored at the step
  // before it follows that step.
  Node AnchoredAfter(Node n) const {
    if (n.type == Node::Type::kAnd &&
        std::any_of(n.kids.begin() + 1, n.kids.end(),
                    [&](const Node& k) { return Anchored(k); })) {
      n.type = Node::Type::kSeq;
    }
    return n;
  }

  // "a holds until b is false and c is true": the "and" at k joins the
  // states the until waits for.
  bool UntilsStates(std::size_t k) const {
    auto plain_state = [&](const Item& it) {
      return it.conn == Conn::kNone && !it.atoms.empty() &&
             HasAny(it, StateWords()) && !HasAny(it, MotionWords()) &&
             !HasAny(it,
                     {"eventually", "always",      "never",        "finally",
                      "later",      "forever",     "next",         "not",
                      "every",      "each",        "all",          "some",
                      "infinitely", "thereafter",  "afterwards",   "again",
                      "ever",       "permanently", "continuously", "constantly",
                      "globally",   "sometime"});
    };
    // (A clause of its own time is no goal state: "a holds until b holds,
    // or c holds at every step".)
    // (Or waiting for one of them: "a holds until b is true or c is true".)
    // (Not a condition's consequent: "a holds until b holds and b holds if
    // c holds" states two properties.)
    auto condition = [&](std::size_t j) {
      const Conn c = items_[j].conn;
      return c == Conn::kIf || c == Conn::kWhen || c == Conn::kWhenever ||
             c == Conn::kIff || c == Conn::kOnlyIf;
    };
    // (So does the "and" of a trailing condition's states: "a holds only if
    // b is true and c is true".)
    const Conn waits = k >= 2 ? items_[k - 2].conn : Conn::kNone;
    const bool trailing =
        k >= 3 && items_[k - 3].conn == Conn::kNone &&
        (waits == Conn::kIf || waits == Conn::kOnlyIf || waits == Conn::kWhen ||
         waits == Conn::kWhenever || waits == Conn::kWhile);
    return (items_[k].conn == Conn::kAnd || items_[k].conn == Conn::kOr) &&
           !items_[k].apart && k >= 2 && k + 1 < items_.size() &&
           (waits == Conn::kUntil || trailing) && plain_state(items_[k - 1]) &&
           plain_state(items_[k + 1]) &&
           (k + 2 >= items_.size() ||
            (items_[k + 2].conn != Conn::kNone && !condition(k + 2)));
  }

  Node ParseLeading(std::size_t lo, std::size_t hi) {
    const Conn c = items_[lo].conn;
    if (lo + 1 >= hi || items_[lo + 1].conn != Conn::kNone) return Node{};
    // The condition's clauses, up to what it conditions.
    std::size_t r = lo + 2;
    while (r + 1 < hi && ConditionJoin(items_[r].conn) &&
           items_[r + 1].conn == Conn::kNone) {
      r += 2;
    }
    if (r >= hi || items_[r].conn != Conn::kResult) {
      // A dangling condition; what follows it would be lost.
      return lo + 2 >= hi ? Leaf(lo + 1, false) : Node{};
    }
    // "whenever a, b; and whenever b, c": the next condition is a sibling;
    // so is a property that opens with "always" after a stated one ("if a
    // holds then b holds, and always c holds": "eventually c" may be the
    // response's).
    static const WordSet kAlways = {"always", "globally", "invariably"};
    for (std::size_t k = r + 1; k + 1 < hi; ++k) {
      const Conn j = items_[k].conn;
      const Conn nxt = items_[k + 1].conn;
      const Words& after = items_[k + 1].words;
      const std::size_t opening = !after.empty() && after[0] == "and" ? 1 : 0;
      const bool own_time =
          (j == Conn::kAnd || j == Conn::kThen) && nxt == Conn::kNone &&
          items_[k - 1].conn == Conn::kNone &&
          StatesAProperty(items_[k - 1].words) && opening < after.size() &&
          kAlways.count(after[opening]) > 0 && StatesAProperty(after);
      if (own_time || ((j == Conn::kAnd || j == Conn::kThen) &&
                       (nxt == Conn::kIf || nxt == Conn::kWhenever ||
                        nxt == Conn::kWhile || nxt == Conn::kWhen))) {
        Node n;
        n.type = Node::Type::kAnd;
        n.kids = {ParseLeading(lo, k), Parse(k + 1, hi)};
        return n;
      }
    }
    Node cond = r == lo + 2 ? Leaf(lo + 1, false) : Parse(lo + 1, r);
    std::size_t otherwise = hi;
    for (std::size_t k = r + 1; k < hi; ++k) {
      if (items_[k].conn == Conn::kOtherwise) {
        otherwise = k;
        break;
      }
    }
    Node result = Parse(r + 1, otherwise);
    Node n;
    switch (c) {
      case Conn::kBefore:
        // "before b, visit a"; "before reaching b, never enter c".
        n.type = Node::Type::kUntil;
        n.kids = {result, cond};
        if (!IsNegativeLeaf(result)) {
          n.type = Node::Type::kSeq;
          n.kids = {result, cond};
        }
        return n;
      case Conn::kUntil:
      case Conn::kUnless:
        n.type = Node::Type::kUntil;
        n.weak = c == Conn::kUnless && IsSpecLeaf(result);
        n.kids = {result, cond};
        return n;
      case Conn::kOnlyAfter:
        n.type = Node::Type::kOnlyAfter;
        n.kids = {result, cond};
        return n;
      default:
        n.type = Node::Type::kCond;
        n.conn = c;
        n.immediate = items_[lo].immediate;
        SharePredicate(cond, result);
        SharePredicate(result, cond);
        n.kids = {cond, result};
        if (otherwise < hi) n.kids.push_back(Parse(otherwise + 1, hi));
        return n;
    }
  }

  bool IsSpecLeaf(const Node& n) const {
    return n.type == Node::Type::kLeaf &&
           leaves_[static_cast<std::size_t>(n.leaf)].front().spec;
  }
  // Whether every clause under n states a property.
  bool AllSpec(const Node& n) const {
    if (n.type == Node::Type::kLeaf) return IsSpecLeaf(n);
    return !n.kids.empty() &&
           std::all_of(n.kids.begin(), n.kids.end(),
                       [&](const Node& k) { return AllSpec(k); });
  }
  // The clause a leaf reads, to rewrite before Reread.
  Item& LeafItem(const Node& n) {
    return items_[leaf_items_[static_cast<std::size_t>(n.leaf)]];
  }
  void Reread(const Node& n) {
    leaves_[static_cast<std::size_t>(n.leaf)] = ReadClause(LeafItem(n), false);
  }

  // "a is true if and only if b or c", "if a holds then b", "a holds only
  // if b does": a clause of placeholders alone (and an elided verb) beside
  // a stated property shares its predicate, so it is a state, not a goal.
  void SharePredicate(const Node& stated, const Node& bare) {
    if (!IsSpecLeaf(stated) || bare.type != Node::Type::kLeaf) return;
    static const WordSet kList = {"and",  "or",   "both", "either", "too", "so",
                                  "also", "does", "do",   "is",     "are"};
    Item& item = LeafItem(bare);
    bool placeholders = false;
    for (std::size_t i = 0; i < item.words.size(); ++i) {
      if (item.atom[i] >= 0) {
        placeholders = true;
      } else if (kList.count(item.words[i]) == 0) {
        return;
      }
    }
    if (!placeholders) return;
    // "if a holds infinitely often, then so does b" (too, as well): the
    // whole predicate, its adverbs with it.
    const Item& said = LeafItem(stated);
    if (HasAny(item, {"so", "too"}) && item.atoms.size() == 1 &&
        said.atoms.size() == 1) {
      Item copy = said;
      for (std::size_t i = 0; i < copy.words.size(); ++i) {
        if (copy.atom[i] >= 0) copy.words[i] = item.atoms.front();
      }
      copy.atoms = item.atoms;
      item = std::move(copy);
      Reread(bare);
      return;
    }
    while (!item.words.empty() && item.atom.back() < 0 &&
           kList.count(item.words.back()) > 0 && item.words.back() != "and" &&
           item.words.back() != "or") {
      item.words.pop_back();
      item.atom.pop_back();
    }
    item.words.push_back("holds");
    item.atom.push_back(-1);
    Reread(bare);
  }

  // "a is always true when b is true": the "always" ranges over b's steps
  // (every step where b holds, a holds), not over the rest of the trace.
  // ("the pump is never on when the tank is empty": not at those steps.)
  // Whether it took the "always" to the rule.
  bool AlwaysAtTheConditionsSteps(const Node& response, Conn c) {
    if (!IsSpecLeaf(response)) return false;
    Item& item = LeafItem(response);
    if (HasAny(item, {"stays", "remains", "forever", "thereafter", "onwards",
                      "eventually", "again", "anymore", "afterwards"}) ||
        HasPhrase(item, "from then on")) {
      return false;
    }
    auto at = std::find(item.words.begin(), item.words.end(), "always");
    if (at == item.words.end() && (c == Conn::kWhen || c == Conn::kWhenever)) {
      at = std::find(item.words.begin(), item.words.end(), "never");
      if (at != item.words.end()) {
        *at = "not";
        Reread(response);
      }
      return false;
    }
    if (at == item.words.end() || HasAny(item, {"never"})) return false;
    item.atom.erase(item.atom.begin() + (at - item.words.begin()));
    item.words.erase(at);
    Reread(response);
    return true;
  }

  bool HasPastLeaf(const Node& n) const {
    if (n.type == Node::Type::kLeaf) return IsPastLeaf(n);
    return std::any_of(n.kids.begin(), n.kids.end(),
                       [&](const Node& k) { return HasPastLeaf(k); });
  }
  // Whether the clauses under n state values, no visit or event: "the light
  // is on", "b is true" (not "a is visited", "you reached a").
  bool StatesOnly(const Node& n) const {
    if (n.type != Node::Type::kLeaf) {
      return std::all_of(n.kids.begin(), n.kids.end(),
                         [&](const Node& k) { return StatesOnly(k); });
    }
    const Item& c = Clause(n);
    return HasAny(c, {"is", "are", "true", "false", "holds", "hold"}) &&
           !HasAny(c, MotionWords()) &&
           !HasAny(c, {"visited", "reached", "seen", "been", "observed",
                       "entered", "done", "finished", "completed"});
  }
  bool IsPastLeaf(const Node& n) const {
    return n.type == Node::Type::kLeaf &&
           leaves_[static_cast<std::size_t>(n.leaf)].front().kind ==
               Kind::kPast;
  }

  bool IsNegativeLeaf(const Node& n) const {
    return n.type == Node::Type::kLeaf &&
           leaves_[n.leaf].front().kind == Kind::kAvoid;
  }

  // ---- choice points ---------------------------------------------------
  // Walks the tree in the same order as MissionOf, recording how many
  // options each choice point has.
  void Walk(const Node& n) {
    if (n.type == Node::Type::kLeaf) {
      options_.push_back(static_cast<int>(leaves_[n.leaf].size()));
      return;
    }
    options_.push_back(NodeOptions(n));
    for (const Node& k : n.kids) Walk(k);
  }
  static int NodeOptions(const Node& n) {
    switch (n.type) {
      case Node::Type::kSeq:
      case Node::Type::kUntil:
      case Node::Type::kWithout:
        return 2;
      case Node::Type::kCond:
        return EveryStep(n.conn) || n.conn == Conn::kIff ? 1 : 2;
      default:
        return 1;
    }
  }
  // The option at the next choice point, with its score cost.
  int Choose(double cost_per_option = 1.5) {
    const int o = choice_[next_point_++];
    score_ -= cost_per_option * o;
    return o;
  }

  // ---- missions ----------------------------------------------------------
  Mission MissionOf(const Node& n, bool under_cond) {
    switch (n.type) {
      case Node::Type::kLeaf:
        return LeafMission(n);
      case Node::Type::kSeq:
        return SeqMission(n, under_cond);
      case Node::Type::kAnd: {
        Choose();
        if (under_cond) {
          // "whenever a, b holds right after and c eventually": each
          // conjunct is its own response.
          Mission out;
          for (const Node& k : n.kids) {
            state_leaf_ = false;
            const std::string r = Response(MissionOf(k, under_cond));
            if (!r.empty()) out.constraints.push_back(r);
          }
          state_leaf_ = false;
          return out;
        }
        std::vector<Mission> parts;
        for (const Node& k : n.kids) parts.push_back(MissionOf(k, under_cond));
        return Conjoin(parts);
      }
      case Node::Type::kOr: {
        // Each alternative is a whole formula (a response under a
        // condition).
        Choose();
        std::vector<std::string> alternatives;
        for (const Node& k : n.kids) {
          state_leaf_ = false;
          Mission m = MissionOf(k, under_cond);
          const std::string f = under_cond ? Response(m) : ToFormula(m);
          if (!f.empty()) alternatives.push_back(f);
        }
        state_leaf_ = false;
        pattern_ += "disjunction;";
        Mission out;
        if (!alternatives.empty()) out.constraints.push_back(Or(alternatives));
        return out;
      }
      case Node::Type::kRelease: {
        Choose();
        // ("a stays true up to and including b": the state held, not G a.)
        const std::string held =
            Trigger(n.kids[0], under_cond, /*temporal=*/false);
        const std::string releaser = Trigger(n.kids[1], under_cond);
        pattern_ += "release;";
        Mission out;
        if (!held.empty() && !releaser.empty()) {
          out.constraints.push_back(R(releaser, held));
        }
        return out;
      }
      case Node::Type::kUntil:
        return UntilMission(n, under_cond);
      case Node::Type::kOnlyAfter: {
        Choose();
        // "b can only occur after a", "b succeeds only after a" (a
        // property, its subject first): no b before a.
        const bool statement =
            n.kids[0].type == Node::Type::kLeaf &&
            (IsSpecLeaf(n.kids[0]) || (!Clause(n.kids[0]).atom.empty() &&
                                       Clause(n.kids[0]).atom.front() >= 0));
        // ("b holds at some step strictly after a step where a holds":
        // one b after an a, F (a & X F b).)
        if (statement && n.strict && n.kids[1].type == Node::Type::kLeaf &&
            SaysEventually(Clause(n.kids[0]))) {
          const std::string b = Trigger(n.kids[0], under_cond, false);
          const std::string a = Trigger(n.kids[1], under_cond, false);
          pattern_ += "later_step;";
          Mission out;
          out.constraints.push_back(F(And({a, X(F(b))})));
          return out;
        }
        if (statement && n.kids[1].type == Node::Type::kLeaf) {
          // ("b eventually holds, but only after a": F b too.)
          const bool eventual = SaysEventually(Clause(n.kids[0]));
          const std::string b = Trigger(n.kids[0], under_cond, !eventual);
          const std::string a = Trigger(n.kids[1], under_cond);
          pattern_ += "precedence;";
          Mission out;
          out.constraints.push_back(W(Not(b), n.strict ? And({a, Not(b)}) : a));
          if (eventual) out.constraints.push_back(F(b));
          return out;
        }
        // "b only after a": !b until a, and b.
        Mission left = MissionOf(n.kids[0], under_cond);
        Mission right = MissionOf(n.kids[1], under_cond);
        pattern_ += "only_after;";
        Mission m = right;
        if (m.steps.empty() || left.steps.empty())
          return Conjoin({left, right});
        m.steps.front().guard = Conj(Events(left), true);
        for (const Step& s : left.steps) m.steps.push_back(s);
        m.constraints.insert(m.constraints.end(), left.constraints.begin(),
                             left.constraints.end());
        return m;
      }
      case Node::Type::kWithout: {
        // ("go to a without ever stopping at b": b at no time, first.)
        const Node* first = &n.kids[1];
        while (first->type != Node::Type::kLeaf && !first->kids.empty()) {
          first = &first->kids.front();
        }
        const bool ever = HasAny(Clause(*first), {"ever"});
        const int o = Choose() ^ (ever ? 1 : 0);
        Mission goal = MissionOf(n.kids[0], under_cond);
        Mission avoid = MissionOf(n.kids[1], under_cond);
        if (o == 0 && !goal.steps.empty() && !avoided_.empty()) {
          // "go to a without touching b": b is avoided on the way to a.
          pattern_ += "restricted_avoidance;";
          goal.steps.front().guard = Conj(avoided_, true);
          return goal;
        }
        pattern_ += "global_avoidance;";
        return Conjoin({goal, avoid});
      }
      case Node::Type::kCond:
        return CondMission(n, under_cond);
      case Node::Type::kPrecedes: {
        Choose();
        const std::string p = Trigger(n.kids[0], under_cond, false);
        const std::string r = Trigger(n.kids[1], under_cond, false);
        pattern_ += "existence_before;";
        Mission out;
        // ("a holds before b holds at some point": b comes.)
        const bool comes =
            HasAny(Clause(n.kids[1]), {"eventually", "will"}) ||
            HasAnyPhrase(Clause(n.kids[1]), {"at some point", "sooner or later",
                                             "some time", "at some time"});
        out.constraints.push_back(comes ? And({F(r), U(Not(r), p)})
                                        : W(Not(r), And({p, Not(r)})));
        return out;
      }
      case Node::Type::kDelay: {
        Choose();
        const std::string f = ToFormula(MissionOf(n.kids[0], under_cond));
        pattern_ += "fronted_next;";
        Mission out;
        if (!f.empty()) out.constraints.push_back(NextN(f, n.steps));
        return out;
      }
    }
    return {};
  }

  Mission LeafMission(const Node& n) {
    const Meanings& ms = leaves_[n.leaf];
    const int o = choice_[next_point_++];
    const Meaning& m = ms[static_cast<std::size_t>(o)];
    last_leaf_kind_ = m.kind;
    score_ += m.score;
    pattern_ += m.pattern + ";";
    Mission out;
    avoided_.clear();
    held_.clear();
    switch (m.kind) {
      case Kind::kNone:
        break;
      case Kind::kVisit:
      case Kind::kPast:
        if (m.ordered || m.atoms.size() == 1) {
          for (const std::string& a : m.atoms)
            out.steps.push_back({a, "", false, {}});
        } else {
          for (const std::string& a : m.atoms) out.constraints.push_back(F(a));
        }
        if (m.persist) {
          // "... and stay there": the last place holds for good.
          if (!out.steps.empty()) {
            out.steps.back().event = G(out.steps.back().event);
          } else if (!m.atoms.empty()) {
            out.constraints.back() = F(G(m.atoms.back()));
          }
        }
        break;
      case Kind::kState:
        out.steps.push_back({Conj(m.atoms, false),
                             "",
                             false,
                             {},
                             false,
                             /*initial=*/m.spec && !m.event});
        state_leaf_ = true;
        held_ = m.atoms;  // "a holds until b"
        break;
      case Kind::kNext:
        out.steps.push_back({Conj(m.atoms, false), "", true, {}});
        break;
      case Kind::kAvoid:
        avoided_ = m.atoms;
        out.constraints.push_back(GlobalAvoidance(m.atoms));
        break;
      case Kind::kStay:
        out.constraints.push_back(G(Conj(m.atoms, false)));
        held_ = m.atoms;
        break;
      case Kind::kRepeat:
        out.constraints.push_back(Patrolling(m.atoms));
        break;
      case Kind::kExclusive:
        out.constraints.push_back(G(Not(Conj(m.atoms, false))));
        break;
      case Kind::kFormula:
        out.constraints.push_back(m.formula);
        break;
    }
    // "b holds at some later step": strictly after the step before.
    if (m.spec && out.steps.size() == 1 && StrictlyLater(Clause(n))) {
      out.steps.front().strict = true;
    }
    delay_ = m.delay;
    if (m.delay > 0) {
      const std::string f = ToFormula(out);
      out = Mission{};
      if (!f.empty()) out.constraints.push_back(NextN(f, m.delay));
    }
    return out;
  }

  static Words Events(const Mission& m) {
    Words out;
    for (const Step& s : m.steps) out.push_back(s.event);
    return out;
  }

  static Mission Conjoin(const std::vector<Mission>& parts) {
    // One part with steps keeps them; the others' constraints join it.
    int with_steps = 0;
    for (const Mission& p : parts) with_steps += p.steps.empty() ? 0 : 1;
    Mission out;
    for (const Mission& p : parts) {
      if (with_steps == 1 && !p.steps.empty()) {
        out.steps = p.steps;
        out.constraints.insert(out.constraints.end(), p.constraints.begin(),
                               p.constraints.end());
      } else if (with_steps <= 1) {
        out.constraints.insert(out.constraints.end(), p.constraints.begin(),
                               p.constraints.end());
      } else {
        const std::string f = ToFormula(p);
        if (!f.empty()) out.constraints.push_back(f);
      }
    }
    return out;
  }

  Mission SeqMission(const Node& n, bool under_cond) {
    // Option 0: a constraint stated after a step holds throughout; option
    // 1: only from that step on ("go to a, then avoid b").
    const int scope = Choose();
    Mission out;
    for (const Node& k : n.kids) {
      Mission m = MissionOf(k, under_cond);
      // "a is true at some point and b is true at some later point".
      if (!out.steps.empty() && !m.steps.empty() && IsSpecLeaf(k) &&
          HasAny(Clause(k), {"later"})) {
        m.steps.front().strict = true;
      }
      // "a holds now, and later stays false": a stay after a step holds
      // from that step on.
      const bool stays_on = k.type == Node::Type::kLeaf &&
                            last_leaf_kind_ == Kind::kStay && IsSpecLeaf(k);
      if ((scope == 1 || Anchored(k) || stays_on) && !out.steps.empty()) {
        Step& at = out.steps.back();
        for (std::string& c : m.constraints) {
          // "a holds now and never afterwards", "a is false initially and
          // true thereafter": the other value of the step's own atom holds
          // only after it (the same value holds from the step on).
          const bool denies_the_step =
              Names(at.event, Clause(k).atoms) &&
              (c.find('!') != std::string::npos) !=
                  (at.event.find('!') != std::string::npos);
          at.scoped.push_back(denies_the_step ? X(c) : std::move(c));
        }
        m.constraints.clear();
      }
      // "go to a and then b, and do not pass c on the way to a": a guard
      // on the way to an earlier step is that step's.
      if (m.steps.size() == 1 && !m.steps[0].guard.empty()) {
        auto earlier = std::find_if(
            out.steps.begin(), out.steps.end(), [&](const Step& s) {
              return s.event == m.steps[0].event && s.guard.empty();
            });
        // (From the start: "go to a, then b, but stay out of c until you
        // have reached b" guards the way to a too.)
        if (earlier != out.steps.end()) {
          for (auto s = out.steps.begin(); s != earlier + 1; ++s) {
            if (!s->guard.empty()) continue;
            s->guard = m.steps[0].guard;
            s->weak = m.steps[0].weak;
          }
          m.steps.clear();
        }
      }
      out.steps.insert(out.steps.end(), m.steps.begin(), m.steps.end());
      out.constraints.insert(out.constraints.end(), m.constraints.begin(),
                             m.constraints.end());
    }
    pattern_ += scope == 1 ? "sequence_scoped;" : "sequence;";
    return out;
  }

  // Whether formula text `f` names one of `atoms` (as a whole word).
  static bool Names(const std::string& f, const Words& atoms) {
    auto word = [&](std::size_t k) {
      return k < f.size() &&
             (std::isalnum(static_cast<unsigned char>(f[k])) != 0 ||
              f[k] == '_');
    };
    for (const std::string& a : atoms) {
      for (std::size_t at = f.find(a); at != std::string::npos;
           at = f.find(a, at + 1)) {
        if ((at == 0 || !word(at - 1)) && !word(at + a.size())) return true;
      }
    }
    return false;
  }

  // "after which b holds forever", "and from then on b holds": a clause
  // that starts where the step before it is reached.
  bool Anchored(const Node& n) const {
    if (n.type != Node::Type::kLeaf) return false;
    const Item& it = Clause(n);
    return it.anchored ||
           HasAnyPhrase(it, {"from then on", "from that point on",
                             "from that moment on", "from there on",
                             "from then onwards", "from that point onwards",
                             "for the rest of", "for the remainder of"}) ||
           (!it.words.empty() && it.words.front() == "thereafter") ||
           // "a holds now and never afterwards", "b never holds after that"
           (!it.words.empty() && (it.words.back() == "afterwards" ||
                                  it.words.back() == "afterward" ||
                                  it.words.back() == "thereafter")) ||
           (it.words.size() > 2 && it.words[it.words.size() - 2] == "after" &&
            (it.words.back() == "that" || it.words.back() == "this"));
  }

  Mission UntilMission(const Node& n, bool under_cond) {
    // Option 0: the left clause holds until the right one ("avoid b until
    // a": !b U a; "stay at a until b": a U b); option 1: the left clause
    // holds throughout and the right one is a goal.
    const int o = Choose();
    avoided_.clear();
    held_.clear();
    delay_ = 0;
    Mission left = MissionOf(n.kids[0], under_cond);
    const Words avoided = avoided_;
    const Words held = held_;
    const Kind left_kind = last_leaf_kind_;
    // "a cannot hold again until b": the until starts a step later.
    const int delay = n.kids[0].type == Node::Type::kLeaf ? delay_ : 0;
    Mission right = MissionOf(n.kids[1], under_cond);
    // "a holds until b is false and c is true": the states together (or
    // one of them, "until b is true or c is true": the disjunction is the
    // right side's one constraint).
    if (right.steps.empty() && n.kids[1].type == Node::Type::kOr &&
        right.constraints.size() == 1 && !Temporal(right.constraints[0])) {
      right.steps.push_back({right.constraints[0], "", false, {}});
      right.constraints.clear();
    }
    if (right.steps.empty() && n.kids[1].type == Node::Type::kAnd &&
        !right.constraints.empty() &&
        std::none_of(right.constraints.begin(), right.constraints.end(),
                     [](const std::string& f) { return Temporal(f); })) {
      right.steps.push_back({And(right.constraints), "", false, {}});
      right.constraints.clear();
    }
    std::string guard;
    if (!avoided.empty()) guard = Conj(avoided, true);
    if (!held.empty()) guard = Conj(held, false);
    // "a holds until b holds forever", "a holds until b holds until c
    // holds": the state until a property of its own time.
    const bool property =
        (right.steps.empty() && right.constraints.size() == 1 &&
         Temporal(right.constraints[0])) ||
        (!right.steps.empty() && !right.steps.front().guard.empty());
    if (property && left.constraints.empty() && !guard.empty() &&
        AllSpec(n.kids[0]) && AllSpec(n.kids[1]) && o == 0 && delay == 0) {
      pattern_ += "until_property;";
      const std::string goal = ToFormula(right);
      Mission m;
      m.constraints.push_back(n.weak ? W(guard, goal) : U(guard, goal));
      return m;
    }
    if (right.steps.empty()) return Conjoin({left, right});
    // "eventually a is false until b holds": from some step on, F (!a U b).
    const bool eventual =
        n.kids[0].type == Node::Type::kLeaf && left_kind == Kind::kVisit &&
        IsSpecLeaf(n.kids[0]) && SaysEventually(Clause(n.kids[0])) &&
        left.steps.size() == 1 && left.steps[0].guard.empty() &&
        left.constraints.empty() && delay == 0;
    if (guard.empty() && eventual && o == 0) {
      pattern_ += "eventual_until;";
      Mission until = right;
      until.steps.front().guard = left.steps[0].event;
      until.steps.front().weak = n.weak;
      Mission m;
      m.constraints.push_back(F(ToFormula(until)));
      return m;
    }
    if (guard.empty() || o == 1) {
      pattern_ += "until_goal;";
      // "keep going until you reach b": b is the goal.
      Mission m = left;
      m.steps.insert(m.steps.end(), right.steps.begin(), right.steps.end());
      m.constraints.insert(m.constraints.end(), right.constraints.begin(),
                           right.constraints.end());
      return m;
    }
    pattern_ += n.weak ? "weak_until;" : "until;";
    Mission m = right;
    m.steps.front().guard = guard;
    m.steps.front().weak = n.weak;
    // The left clause's own constraints other than the guarded one stay.
    for (const std::string& c : left.constraints) {
      if (c != NextN(GlobalAvoidance(avoided), delay) &&
          c != NextN(G(Conj(held, false)), delay)) {
        m.constraints.push_back(c);
      }
    }
    if (delay == 0) return m;
    Mission later;
    later.constraints.push_back(NextN(ToFormula(m), delay));
    return later;
  }

  // The present-tense reading of a condition: "you visit a" -> a. A
  // property keeps its temporal meaning: "if a holds infinitely often" is
  // G F a, "if a always holds" G a, "if a eventually holds" F a.
  std::string Trigger(const Node& n, bool under_cond, bool temporal = true) {
    if (n.type == Node::Type::kLeaf) {
      const int o = choice_[next_point_++];
      const Meaning& m = leaves_[n.leaf][static_cast<std::size_t>(o)];
      score_ += m.score;
      pattern_ += "trigger;";
      // ("if a never holds": a property of the whole trace, G !a.)
      if (m.kind == Kind::kAvoid) {
        const bool never = temporal && m.spec && HasAny(Clause(n), {"never"});
        return never ? G(Conj(m.atoms, true)) : Conj(m.atoms, true);
      }
      if (m.kind == Kind::kFormula) return m.formula;
      // "if in the next state a is false": the condition is a step ahead.
      if (m.kind == Kind::kNext && m.spec) return X(Conj(m.atoms, false));
      if (temporal && m.spec) {
        if (m.kind == Kind::kRepeat) return Patrolling(m.atoms);
        if (m.kind == Kind::kStay) return G(Conj(m.atoms, false));
        // ("if the system starts in a": a state of the first step.)
        if (m.kind == Kind::kVisit && !BareLeaf(n) && !StartsIn(Clause(n)) &&
            !HasAny(Clause(n), {"initially", "initial"})) {
          return F(Conj(m.atoms, false));
        }
      }
      return Conj(m.atoms, false);
    }
    return ToFormula(MissionOf(n, under_cond));
  }

  // Whether a formula of formula_text.h has a temporal operator.
  // (`with_next` false: one that speaks of more than the next step).
  static bool Temporal(const std::string& f, bool with_next = true) {
    for (std::string_view op : {"F (", "G (", "X (", " U ", " W ", " R "}) {
      if (!with_next && op == "X (") continue;
      if (f.find(op) != std::string::npos) return true;
    }
    return false;
  }

  // The response: "go to b" -> F b, "b holds" -> b, "b next" -> X b.
  std::string Response(const Mission& m) {
    if (m.steps.size() == 1 && m.steps.front().guard.empty() &&
        m.steps.front().scoped.empty()) {
      std::vector<std::string> parts;
      const Step& s = m.steps.front();
      if (s.immediate) {
        parts.push_back(X(s.event));
      } else if (s.strict) {
        parts.push_back(X(F(s.event)));
      } else if (state_leaf_) {
        parts.push_back(s.event);
      } else {
        parts.push_back(F(s.event));
      }
      parts.insert(parts.end(), m.constraints.begin(), m.constraints.end());
      return And(parts);
    }
    return ToFormula(m);
  }

  // "G !b" read at one step: "!b".
  static Mission NextOnly(Mission m) {
    for (std::string& c : m.constraints) {
      if (c.rfind("G (", 0) == 0 && c.back() == ')') {
        c = c.substr(3, c.size() - 4);
      }
    }
    return m;
  }

  // Whether a condition's consequent ends before the condition's own
  // place: "if a ever holds, b does not hold before a".
  bool BeforeTheCondition(const Node& n) const {
    if (n.kids.size() != 2 || n.kids[0].type != Node::Type::kLeaf) return false;
    const Node& r = n.kids[1];
    if (!(r.type == Node::Type::kUntil && r.weak) &&
        r.type != Node::Type::kPrecedes) {
      return false;
    }
    const Node& scope = r.kids[1];
    return scope.type == Node::Type::kLeaf &&
           Clause(scope).atoms == Clause(n.kids[0]).atoms;
  }

  // "if a ever holds, then b holds at some point": a property of the whole
  // trace, F a -> F b, when the consequent speaks of no step of a's ("if
  // a ever holds, b holds at the same time", "… afterwards" is a rule; so
  // is a consequent without its own time, "… then b holds": CondMission
  // asks for an eventual one).
  bool EverOnce(const Node& n) const {
    if (n.conn != Conn::kIf || n.kids.size() != 2 ||
        n.kids[0].type != Node::Type::kLeaf ||
        !HasAny(Clause(n.kids[0]), {"ever"}) || !AllSpec(n.kids[1])) {
      return false;
    }
    static const WordSet kRelative = {
        "same", "after",      "afterwards", "afterward",    "later",
        "then", "thereafter", "before",     "beforehand",   "earlier",
        "next", "following",  "again",      "subsequently", "immediately",
        "it",   "previous",   "preceding",  "until",        "unless"};
    // (An until or an order in the consequent relates its own steps.)
    return OnlyAndOr(n.kids[1]) && !AnyClauseHas(n.kids[1], kRelative);
  }
  // Whether n is a leaf or conjunctions and disjunctions of leaves.
  static bool OnlyAndOr(const Node& n) {
    return n.type == Node::Type::kLeaf ||
           ((n.type == Node::Type::kAnd || n.type == Node::Type::kOr) &&
            std::all_of(n.kids.begin(), n.kids.end(),
                        [](const Node& k) { return OnlyAndOr(k); }));
  }
  // Whether a clause under n has one of `words`.
  bool AnyClauseHas(const Node& n, const WordSet& words) const {
    if (n.type == Node::Type::kLeaf) return HasAny(Clause(n), words);
    return std::any_of(n.kids.begin(), n.kids.end(),
                       [&](const Node& k) { return AnyClauseHas(k, words); });
  }

  Mission CondMission(const Node& n, bool under_cond) {
    const int o = Choose();
    const bool spec_trigger = IsSpecLeaf(n.kids[0]);
    // "if b happens (at some point), a must have happened before" orders
    // the steps: the trigger is b at its step.
    const bool precedence = IsPastLeaf(n.kids[1]) && n.kids.size() == 2;
    std::string trigger = Trigger(n.kids[0], true, !precedence);
    // "if a ever holds, b does not hold before a" scopes the consequent by
    // the condition's step: F a -> (!b W a).
    const bool before_scope = BeforeTheCondition(n);
    if (before_scope && !Temporal(trigger, false)) trigger = F(trigger);
    // "if a holds infinitely often, then b does too" relates two
    // properties of the whole trace: one implication, not a standing rule
    // (which is the alternative); so does a literal "a implies b".
    // A condition one step ahead ("if in the next step a holds") is still
    // read at every step.
    bool temporal_trigger =
        Temporal(trigger, /*with_next=*/false) || n.conn == Conn::kImplies;
    if (precedence) {
      // No b before a; "beforehand", "earlier": a at a step before b's.
      const bool strict = HasAny(Clause(n.kids[1]), {"beforehand", "earlier",
                                                     "previously", "strictly"});
      const std::string before = Trigger(n.kids[1], true);
      pattern_ += "precedence;";
      Mission out;
      out.constraints.push_back(
          W(Not(trigger), strict ? And({before, Not(trigger)}) : before));
      return out;
    }
    state_leaf_ = false;
    Mission result = MissionOf(n.kids[1], true);
    // "it is never the case that a holds while b holds": both at once,
    // denied by the frame.
    if (denied_ && n.conn == Conn::kWhile) {
      Mission out;
      out.constraints.push_back(And({trigger, Response(result)}));
      return out;
    }
    // "while b holds, a never holds": at b's steps only. So is a plain
    // denial after "when", "whenever" or "if" ("when the pump is on, the
    // alarm shall not sound"; "never", "again" and a motion keep theirs).
    const bool plain_denial =
        (n.conn == Conn::kWhen || n.conn == Conn::kWhenever ||
         n.conn == Conn::kIf) &&
        n.kids[1].type == Node::Type::kLeaf &&
        HasAny(Clause(n.kids[1]), {"not", "dont", "doesnt", "wont", "cannot",
                                   "cant", "shouldnt", "mustnt"}) &&
        !HasAny(Clause(n.kids[1]),
                {"never", "ever", "again", "anymore", "longer", "avoid",
                 "forever", "always", "until", "after", "afterwards"}) &&
        !HasAny(Clause(n.kids[1]), MotionWords());
    if (n.conn == Conn::kWhile || plain_denial) {
      result = NextOnly(std::move(result));
    }
    std::string response =
        n.conn == Conn::kImplies && BareLeaf(n.kids[1])
            ? Conj(leaves_[static_cast<std::size_t>(n.kids[1].leaf)]
                       .front()
                       .atoms,
                   false)
            : Response(result);
    std::string otherwise;
    if (n.kids.size() > 2) {
      state_leaf_ = false;
      otherwise = Response(MissionOf(n.kids[2], true));
    }
    Mission out;
    if (response.empty()) return out;
    if (EverOnce(n) && response.rfind("F ", 0) == 0 &&
        !Temporal(trigger, false)) {
      trigger = F(trigger);
      temporal_trigger = true;
    }
    if ((n.conn == Conn::kAfter || n.conn == Conn::kOnce) && !spec_trigger) {
      if (!result.steps.empty() && o == 0) {
        // "after a, go to b": a sequence.
        pattern_ += "after_sequence;";
        out.steps.push_back({trigger, "", false, {}});
        out.steps.insert(out.steps.end(), result.steps.begin(),
                         result.steps.end());
        if (n.immediate) out.steps[1].immediate = true;
        out.constraints = result.constraints;
        return out;
      }
      pattern_ += "after_reaction;";
      // "after a, avoid b": from the step after a on ("once in a, it never
      // leaves a": a from that step on, its own included).
      std::string r = result.steps.empty() && response != G(trigger)
                          ? X(response)
                          : response;
      if (n.immediate && result.steps.empty()) {
        // "never b right after a": not b at the next step.
        r = X(ToFormula(NextOnly(result)));
      }
      out.constraints.push_back(G(Implies(trigger, r)));
      return out;
    }
    // "whenever a holds, b held in the previous state": read forwards, b
    // holds one step before each a ("a holds if b held in the previous
    // step": a one step after each b).
    auto previous = [&](const Node& k) {
      return HasAnyPhrase(
          Clause(k), {"previous state", "previous step", "previous time",
                      "the state before", "the step before", "one step earlier",
                      "one step before", "preceding state", "preceding step"});
    };
    const bool earlier_result = previous(n.kids[1]);
    const std::string cause = earlier_result ? X(trigger) : trigger;
    const std::string effect =
        !earlier_result && previous(n.kids[0]) ? X(response) : response;
    std::string rule =
        n.conn == Conn::kIff ? Iff(cause, effect) : Implies(cause, effect);
    if (!otherwise.empty()) {
      rule = And({rule, Implies(Not(cause), otherwise)});
    }
    // "if b holds now, …", "if a is true in the current state": once, at
    // the start.
    const Item& condition = Clause(n.kids[0]);
    const bool at_start =
        HasAny(condition, {"now", "currently", "initially"}) ||
        HasAnyPhrase(
            condition,
            {"current state", "current step", "first state", "first step",
             "at the start", "at the beginning", "very start", "very beginning",
             "the outset", "initial state", "initial step"}) ||
        // ("if the system starts in a": its first step.)
        (n.conn == Conn::kIf && StartsIn(condition));
    // A bare "if" between two statements ("if a is true then b is true in
    // the next step") speaks of the first step, as an LTL formula does;
    // "ever", "whenever", an instruction after it ("if you reach a, go to
    // b"), a necessary condition ("a cannot hold unless b does") or the
    // response pattern ("if a then eventually b") make it a rule for every
    // step.
    const std::string_view eventual = std::string_view(response).substr(
        response.rfind("X (F ", 0) == 0 ? 3 : 0);
    const bool response_pattern =
        eventual.rfind("F ", 0) == 0 &&
        !Temporal(std::string(eventual.substr(2)), true);
    // (A relation to the previous step is one of every step but the first.)
    // (A requirement's "shall" holds at every step: "if the level rises,
    // the reactor shall be tripped".)
    const bool statement =
        (n.conn == Conn::kIf || n.conn == Conn::kIff) && !n.every_step &&
        !earlier_result && !previous(n.kids[0]) && !response_pattern &&
        AllSpec(n.kids[0]) && AllSpec(n.kids[1]) &&
        !HasAny(condition, {"ever"}) && !AnyClauseHas(n.kids[1], {"shall"});
    // "if the door is not open, go to the lobby": an order on a state is
    // checked once, now ("if you see a, go to b" reacts to every a).
    const bool state_check =
        n.conn == Conn::kIf && !n.every_step &&
        n.kids[0].type == Node::Type::kLeaf && IsSpecLeaf(n.kids[0]) &&
        HasAny(condition, {"is", "are", "true", "false", "holds"}) &&
        !HasAny(condition, {"ever", "happens", "occurs", "becomes", "turns"}) &&
        AnyClauseHas(n.kids[1], MotionWords()) &&
        !AnyClauseHas(n.kids[1], {"shall"});
    const bool standing =
        !under_cond && !at_start && (!framed_ || EveryStep(n.conn)) &&
        (EveryStep(n.conn) || (n.conn == Conn::kIff && !statement) ||
         (temporal_trigger || statement || state_check
              ? o == 1
              : o == 0 || (spec_trigger && n.conn != Conn::kIf &&
                           n.conn != Conn::kWhen)));
    pattern_ += standing ? "reaction;" : "implication;";
    out.constraints.push_back(standing ? G(rule) : rule);
    return out;
  }

  std::vector<Item> items_;
  std::vector<Meanings> leaves_;
  std::vector<std::size_t> leaf_items_;  // per leaf: its item
  std::vector<int> choice_;
  std::vector<int> options_;
  std::size_t next_point_{0};
  double score_{0};
  std::string pattern_;
  Words avoided_;
  Words held_;
  bool state_leaf_{false};
  Kind last_leaf_kind_{Kind::kNone};  // the meaning the last leaf read
  bool global_{false};
  bool framed_{false};
  bool denied_{false};  // under a denying frame ("it is never the case that")
  int delay_{0};        // the last leaf's delay
};

// Clauses that name no placeholder but qualify their neighbour: a bare
// temporal adverb ("always, if a then b"; "..., at all times") makes the
// whole command hold at every step (returned), "stay there" keeps the
// previous clause's last place for good, and a relative clause (", which
// must ...") belongs to the clause before it.
bool AttachBareClauses(std::vector<Item>& items) {
  static const WordSet kAdverb = {
      "always",  "globally", "invariably", "at",   "all", "times", "every",
      "each",    "step",     "moment",     "time", "any", "state", "point",
      "forever", "instant",  "constantly", "in",   "and", "also"};
  static const WordSet kAnaphora = {"there", "here",  "put",
                                    "in",    "place", "it"};
  static const WordSet kStay = {"stay",    "remain", "wait", "stays",
                                "remains", "hover",  "keep", "park"};
  bool global = false;
  std::vector<Item> out;
  for (std::size_t k = 0; k < items.size(); ++k) {
    Item& it = items[k];
    // "head to b through a, then stay at b": the place just reached, for
    // good (not b at every step from the start).
    const Conn after = k + 1 < items.size() ? items[k + 1].conn : Conn::kThen;
    if (it.conn == Conn::kNone && it.atoms.size() == 1 && HasAny(it, kStay) &&
        !Negative(it) && out.size() >= 2 &&
        (after == Conn::kThen || after == Conn::kAnd) &&
        (out.back().conn == Conn::kThen || out.back().conn == Conn::kAnd) &&
        out[out.size() - 2].conn == Conn::kNone &&
        !Negative(out[out.size() - 2]) &&
        (HasAny(out[out.size() - 2], MotionWords()) ||
         !HasAny(out[out.size() - 2], StateWords()))) {
      bool route = false;
      const Words order = RouteOrder(out[out.size() - 2], &route);
      if (!order.empty() && order.back() == it.atoms.front()) {
        out.pop_back();
        out.back().persist = true;
        continue;
      }
    }
    const bool bare = it.conn == Conn::kNone && it.atoms.empty();
    // "b must sound now and keep sounding until c": the subject before
    // stays true.
    if (bare && it.words.size() <= 3 && !it.words.empty() &&
        (it.words[0] == "keep" || it.words[0] == "keeps") && out.size() >= 2 &&
        (out.back().conn == Conn::kAnd || out.back().conn == Conn::kThen) &&
        out[out.size() - 2].conn == Conn::kNone &&
        out[out.size() - 2].atoms.size() == 1 &&
        !HasAny(out[out.size() - 2], MotionWords())) {
      const std::string atom = out[out.size() - 2].atoms.front();
      Item kept;
      kept.words = {atom, "stays", "true"};
      kept.atom = {0, -1, -1};
      kept.atoms = {atom};
      out.push_back(std::move(kept));
      continue;
    }
    if (!bare) {
      out.push_back(std::move(it));
      continue;
    }
    const bool adverb = std::all_of(it.words.begin(), it.words.end(),
                                    [](const std::string& w) {
                                      return kAdverb.count(w) > 0;
                                    }) &&
                        HasAny(it, {"always", "globally", "invariably", "times",
                                    "step", "constantly", "moment"});
    // "stay there", "never leave it": the last place for good.
    // ("and don't ever leave": a leave with no object is the place's.)
    static const WordSet kLeave = {"leave", "exit", "leaving", "exiting"};
    const bool never_leave =
        HasAny(it, {"never", "not", "dont"}) && HasAny(it, kLeave) &&
        (HasAny(it, kAnaphora) ||
         (!it.words.empty() && kLeave.count(it.words.back()) > 0));
    const bool stay_there =
        (HasAny(it, kStay) && HasAny(it, kAnaphora)) || never_leave;
    // "..., which must ...", "visit a, b and c, infinitely": the clause
    // before it goes on.
    static const WordSet kRepeat = {"infinitely", "repeatedly", "endlessly",
                                    "continuously", "periodically"};
    // (So is a count after its comma: "make your way to a, at least three
    // times", "visit a, an infinite number of times".)
    const bool count = it.words.size() <= 6 &&
                       (CountCue(it) || HasAny(it, {"once", "infinite"}));
    // (So is "..., but never both".)
    const bool not_both =
        it.words.size() <= 6 && HasAnyPhrase(it, {"not both", "never both"});
    const bool relative =
        !it.words.empty() &&
        (it.words.front() == "which" || it.words.front() == "who" ||
         (it.words.size() <= 3 && HasAny(it, kRepeat)) || count || not_both);
    const bool after_clause = !out.empty() && out.back().conn != Conn::kNone &&
                              out.size() >= 2 &&
                              out[out.size() - 2].conn == Conn::kNone;
    if (adverb) {
      // Drop the adverb and the connective that joins it.
      global = true;
      if (after_clause) {
        out.pop_back();
      } else if (k + 1 < items.size() && items[k + 1].conn != Conn::kNone &&
                 !IsPrefixable(items[k + 1].conn)) {
        ++k;
      }
      continue;
    }
    if ((stay_there || relative) && after_clause) {
      out.pop_back();
      Item& prev = out.back();
      if (stay_there) {
        prev.persist = true;
      } else {
        for (const std::string& w : it.words) {
          prev.words.push_back(w);
          prev.atom.push_back(-1);
        }
      }
      continue;
    }
    out.push_back(std::move(it));
  }
  items = std::move(out);
  return global;
}

// "whenever a holds, it cannot hold again until b does": a clause that
// names nothing and speaks of "it" speaks of the one placeholder of the
// clause before it.
void ResolvePronouns(std::vector<Item>& items) {
  // The pronoun at `at` becomes the one place of `to`.
  auto substitute = [](Item& it, Words::iterator at, const Item& to) {
    *at = to.atoms.front();
    it.atom[static_cast<std::size_t>(at - it.words.begin())] = 0;
    it.atoms = to.atoms;
  };
  const Item* antecedent = nullptr;
  const Item* goal = nullptr;     // the last place to reach, for "there"
  const Item* subject = nullptr;  // the last main clause
  for (std::size_t k = 0; k < items.size(); ++k) {
    Item& it = items[k];
    if (it.conn != Conn::kNone) continue;
    // "stay out of b until you get there": "there" is the last goal; so
    // is a wait's ("go to a and wait there until b happens"; a plain "stay
    // there" is the persistence of AttachBareClauses).
    if (it.atoms.empty() && goal != nullptr) {
      const auto at = std::find(it.words.begin(), it.words.end(), "there");
      const bool until_next =
          k + 1 < items.size() && items[k + 1].conn == Conn::kUntil;
      const bool motion = HasAny(it, MotionWords()) ||
                          (until_next && HasAny(it, {"wait", "stay", "remain",
                                                     "waiting", "staying"}));
      if (at != it.words.end() && motion &&
          (at + 1 == it.words.end() ||
           (*(at + 1) != "is" && *(at + 1) != "are"))) {
        substitute(it, at, *goal);
        // The wait follows the arrival: "and" is "then".
        if (until_next && k > 0 && items[k - 1].conn == Conn::kAnd) {
          items[k - 1].conn = Conn::kThen;
        }
      }
    }
    if (it.atoms.empty() && antecedent != nullptr &&
        antecedent->atoms.size() == 1) {
      static const WordSet kPredicate = {
          "is",    "was",    "will",       "must",   "should",
          "shall", "may",    "can",        "cannot", "cant",
          "does",  "doesnt", "has",        "never",  "always",
          "holds", "stays",  "remains",    "turns",  "becomes",
          "isnt",  "wont",   "eventually", "keeps",  "continues"};
      const auto at = std::find(it.words.begin(), it.words.end(), "it");
      // The subject "it" ("it must hold"), not "make it to b" or "it is
      // the case that".
      const bool subject = at != it.words.end() && at + 1 != it.words.end() &&
                           kPredicate.count(*(at + 1)) > 0 &&
                           !HasPhrase(it, "it is the case");
      if (subject) substitute(it, at, *antecedent);
    }
    // "a is on for a while, and then turns off and stays off": a clause
    // that opens with its verb shares the subject of the one before it.
    static const WordSet kVerbFirst = {
        "turns",   "becomes", "remains", "stays", "holds",   "switches",
        "changes", "goes",    "is",      "keeps", "returns", "occurs",
        "happens", "will",    "must",    "stay",  "remain",  "become",
        "turn",    "hold",    "never"};  // "and never afterwards"
    // (The base forms after a modal: "b will be true at some point and
    // stay true thereafter".)
    // (The subject of a main clause: "b is false until a holds, and then
    // becomes true" speaks of b.)
    if (it.atoms.empty() && subject != nullptr && subject->atoms.size() == 1 &&
        !it.words.empty() && kVerbFirst.count(it.words.front()) > 0 &&
        HasAny(*subject, StateWords())) {
      it.words.insert(it.words.begin(), subject->atoms.front());
      it.atom.insert(it.atom.begin(), 0);
      it.atoms = subject->atoms;
    }
    const Conn before = k > 0 ? items[k - 1].conn : Conn::kNone;
    // (So is a condition's consequent: "whenever a holds, b is false
    // then but holds later".)
    if (before == Conn::kNone || before == Conn::kAnd ||
        before == Conn::kThen || before == Conn::kOr ||
        before == Conn::kResult) {
      subject = &it;
    }
    // "a and b never hold together, but one of them always holds": "them",
    // "they" are the places of the clause before.
    if (it.atoms.empty() && antecedent != nullptr &&
        antecedent->atoms.size() >= 2) {
      const auto at = std::find_if(
          it.words.begin(), it.words.end(),
          [](const std::string& w) { return w == "them" || w == "they"; });
      if (at != it.words.end()) {
        const auto pos = static_cast<std::size_t>(at - it.words.begin());
        Words words(it.words.begin(), at);
        std::vector<int> atom(it.atom.begin(),
                              it.atom.begin() + static_cast<long>(pos));
        for (std::size_t j = 0; j < antecedent->atoms.size(); ++j) {
          if (j > 0) {
            words.emplace_back("and");
            atom.push_back(-1);
          }
          words.push_back(antecedent->atoms[j]);
          atom.push_back(static_cast<int>(j));
        }
        words.insert(words.end(), at + 1, it.words.end());
        atom.insert(atom.end(), it.atom.begin() + static_cast<long>(pos) + 1,
                    it.atom.end());
        it.words = std::move(words);
        it.atom = std::move(atom);
        it.atoms = antecedent->atoms;
      }
    }
    // "enter a, leave it, and enter it again": the object "it" is the
    // last place reached.
    // ("never leave it" is the persistence of AttachBareClauses.)
    if (it.atoms.empty() && goal != nullptr && !Negative(it)) {
      static const WordSet kVerb = {"enter",   "leave", "exit",  "visit",
                                    "reach",   "into",  "to",    "reenter",
                                    "revisit", "of",    "return"};
      for (auto at = it.words.begin(); at != it.words.end(); ++at) {
        if (*at == "it" && at != it.words.begin() &&
            kVerb.count(*(at - 1)) > 0) {
          substitute(it, at, *goal);
          break;
        }
      }
    }
    antecedent = &it;
    if (it.atoms.size() == 1 && HasAny(it, MotionWords()) && !Negative(it)) {
      goal = &it;
    }
  }
}

// "a is false in the next state and true in the state after that": a
// step counted from the clause before ("after that") is written out from
// the start, "in the next next state".
void ChainTimePhrases(std::vector<Item>& items) {
  int previous = 0;  // the steps of the last clause
  bool fronted = false;
  // An opening time phrase scopes the rest of the command (Parse): a step
  // after it is counted from there ("in the next step b holds, and in the
  // step after that c holds": X (b & X c)).
  bool scoped = false;
  for (Item& it : items) {
    if (it.conn != Conn::kNone) continue;
    Words& w = it.words;
    // ("in the step after", closing its clause, is "after that".)
    for (std::size_t j = 2; j < w.size(); ++j) {
      const bool that =
          j + 1 < w.size() && (w[j + 1] == "that" || w[j + 1] == "this");
      if (w[j] != "after" || !StepUnit(w[j - 1]) ||
          !(that || j + 1 == w.size())) {
        continue;
      }
      const int count = CountWord(w[j - 2]);
      if (count == 0 && w[j - 2] != "the") continue;
      const int steps = (scoped ? 0 : previous) + std::max(count, 1);
      if (previous == 0 || steps > 8) break;
      Words phrase = {"the"};
      phrase.insert(phrase.end(), static_cast<std::size_t>(steps), "next");
      phrase.push_back("state");
      const auto at = static_cast<std::ptrdiff_t>(j - 2);
      const std::ptrdiff_t length = that ? 4 : 3;
      w.erase(w.begin() + at, w.begin() + at + length);
      w.insert(w.begin() + at, phrase.begin(), phrase.end());
      it.atom.erase(it.atom.begin() + at, it.atom.begin() + at + length);
      it.atom.insert(it.atom.begin() + at, phrase.size(), -1);
      break;
    }
    // A fronted time phrase ("then in the next step, b holds") counts for
    // the clause it opens.
    const int own = CountedSteps(w);
    previous = own > 0 || !fronted ? own : previous;
    fronted = it.atoms.empty() && own > 0;
    scoped = scoped || (fronted && &it == &items.front());
  }
}

Words Tokenize(std::string_view text) {
  Words out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(std::move(cur));
    cur.clear();
  };
  for (char ch : text) {
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
    if ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_') {
      cur += ch;
    } else if (ch == '\'') {
      // "don't" -> "dont"
    } else if (ch == ',' || ch == ';' || ch == '.' || ch == ':') {
      flush();
      out.push_back(ch == ';' ? ";" : ch == '.' ? "." : ",");
    } else {
      flush();
    }
  }
  flush();
  return out;
}

}  // namespace

namespace {

// Whether `words` has every word of `named` (the placeholders a
// restatement or a correction names again).
bool NamesAll(const Words& words, const Words& named) {
  return std::all_of(named.begin(), named.end(), [&](const std::string& w) {
    return std::find(words.begin(), words.end(), w) != words.end();
  });
}

// Whether `w` is one of the command's placeholders.
bool IsPlaceholder(std::span<const std::string> placeholders,
                   std::string_view w) {
  return std::find(placeholders.begin(), placeholders.end(), w) !=
         placeholders.end();
}

// "the system eventually reaches a state from which a always holds": a
// state reached is a time, "at some point" ("reach" is no motion there).
Words ReachedState(Words words) {
  static const WordSet kReach = {"reach",  "reaches", "reached", "enter",
                                 "enters", "arrive",  "arrives"};
  static const WordSet kTime = {"state", "point", "moment", "step", "time"};
  static const WordSet kRelative = {"where", "from", "in",  "at",
                                    "after", "such", "when"};
  for (std::size_t k = 0; k + 4 < words.size(); ++k) {
    std::size_t at = k + 1;
    if (words[at] == "at") ++at;  // "arrive at a state"
    // "a holds until a point from which b holds": until b holds.
    const bool until = words[k] == "until" || words[k] == "till";
    const bool there_is = k > 0 && words[k - 1] == "there" && words[k] == "is";
    if ((kReach.count(words[k]) == 0 && !until && !there_is) ||
        (words[at] != "a" && words[at] != "an" && words[at] != "some" &&
         (!until || words[at] != "the")) ||
        kTime.count(words[at + 1]) == 0 || at + 2 >= words.size() ||
        kRelative.count(words[at + 2]) == 0) {
      continue;
    }
    std::size_t end = at + 3;  // past "where", "from which", "such that"
    if (words[at + 2] != "where" && words[at + 2] != "when" &&
        end < words.size()) {
      ++end;
    }
    // "there is a step after which a never holds": from some point on
    // ("there is a state where ..." reads as it is).
    if (there_is && words[at + 2] != "after" && words[at + 2] != "from") {
      continue;
    }
    if (there_is) {
      Words out(words.begin(),
                words.begin() + static_cast<std::ptrdiff_t>(k) - 1);
      out.insert(out.end(), {"from", "some", "point", "on", ","});
      out.insert(out.end(), words.begin() + static_cast<std::ptrdiff_t>(end),
                 words.end());
      return out;
    }
    if (until) {
      Words out(words.begin(),
                words.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      out.insert(out.end(), words.begin() + static_cast<std::ptrdiff_t>(end),
                 words.end());
      return out;
    }
    // "the system never reaches a state where ...": there is no such state.
    static const WordSet kDenial = {"never", "not", "cannot", "cant"};
    Words out;
    if (k > 0 && kDenial.count(words[k - 1]) > 0) {
      out = {"there", "is", "no", "state", "where"};
    } else {
      out.assign(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(k));
      out.insert(out.end(), {"at", "some", "point"});
    }
    out.insert(out.end(), words.begin() + static_cast<std::ptrdiff_t>(end),
               words.end());
    return out;
  }
  return words;
}

// "a holds now and never again", "... and is never true again": a closing
// "again" after a denial is "afterwards" (not a second visit to count).
Words NeverAgain(Words words) {
  const std::size_t n = words.size();
  if (n < 4 || words[n - 1] != "again") return words;
  const auto join = std::find(words.rbegin(), words.rend(), "and");
  if (join == words.rend() ||
      std::find(words.rbegin(), join, "never") == join) {
    return words;
  }
  words[n - 1] = "afterwards";
  return words;
}

// "b holds at some point, and before that a holds", "b eventually holds,
// and a does not hold before that": a before b.
Words BeforeThat(Words words) {
  static const WordSet kThat = {"that", "this", "it", "then"};
  for (std::size_t k = 1; k + 3 < words.size(); ++k) {
    if (words[k - 1] != ",") continue;
    std::size_t at = k;
    if (words[at] == "and" || words[at] == "but") ++at;
    const std::size_t n = words.size();
    if (n >= at + 4 && words[n - 2] == "before" &&
        kThat.count(words[n - 1]) > 0 &&
        std::find(words.begin() + static_cast<std::ptrdiff_t>(at),
                  words.end() - 2, ",") == words.end() - 2) {
      Words out(words.begin() + static_cast<std::ptrdiff_t>(at),
                words.end() - 1);
      out.insert(out.end(), words.begin(),
                 words.begin() + static_cast<std::ptrdiff_t>(k - 1));
      return out;
    }
    if (at + 2 >= words.size() || words[at] != "before" ||
        kThat.count(words[at + 1]) == 0) {
      continue;
    }
    std::size_t rest = at + 2;
    if (words[rest] == ",") ++rest;
    if (rest >= words.size()) return words;
    // (Only its own clause: "a, but before that, b, and avoid c the whole
    // time" keeps the avoidance apart.)
    const auto end = std::find(
        words.begin() + static_cast<std::ptrdiff_t>(rest), words.end(), ",");
    Words out(words.begin() + static_cast<std::ptrdiff_t>(rest), end);
    out.emplace_back("before");
    out.insert(out.end(), words.begin(),
               words.begin() + static_cast<std::ptrdiff_t>(k - 1));
    out.insert(out.end(), end, words.end());
    return out;
  }
  return words;
}

// "a eventually holds and b holds until then": b until a.
Words UntilThen(Words words) {
  const std::size_t n = words.size();
  if (n < 6 || words[n - 1] != "then" ||
      (words[n - 2] != "until" && words[n - 2] != "till")) {
    return words;
  }
  const auto join = std::find(words.begin(), words.end(), "and");
  if (join == words.begin() ||
      std::count(words.begin(), words.end(), "and") != 1) {
    return words;
  }
  Words out(join + 1, words.end() - 2);
  out.push_back("until");
  out.insert(out.end(), words.begin(), join);
  return out;
}

// "always go through a to get to b", "always go from a to b", "always
// visit a before b": an opening "always" on a route or a sequence of
// places stresses the order, it repeats nothing.
Words WithoutEmphaticAlways(Words words,
                            std::span<const std::string> placeholders) {
  if (words.size() < 4 || words[0] != "always" ||
      MotionWords().count(words[1]) == 0) {
    return words;
  }
  std::set<std::string> places;
  bool order = false, from = false, to = false;
  static const WordSet kOrder = {"through", "via", "past", "before", "then"};
  for (const std::string& w : words) {
    if (IsPlaceholder(placeholders, w)) {
      places.insert(w);
    }
    order = order || kOrder.count(w) > 0;
    from = from || w == "from";
    to = to || w == "to";
  }
  if (places.size() < 2 || !(order || (from && to))) return words;
  words.erase(words.begin());
  return words;
}

// "the alarm sounds" lifted to "a sounds", "a rings": a placeholder's own
// verb (one WordNet knows, in its -s form, no motion, relation or
// negation) says that it holds.
Words OwnVerbsAsHolds(Words words, std::span<const std::string> placeholders) {
  // The verbs the reader reads for themselves.
  static const WordSet kRead = {
      "stops",    "releases", "entails",  "equals",  "alternates", "differs",
      "changes",  "switches", "starts",   "ends",    "begins",     "continues",
      "persists", "flips",    "toggles",  "keeps",   "lasts",      "repeats",
      "implies",  "means",    "requires", "needs",   "waits",      "visits",
      "enters",   "leaves",   "reaches",  "returns", "exits",      "passes",
      "succeeds", "fails",    "ceases",   "matches", "does",       "has",
      "gets",     "lets",     "makes",    "takes",   "uses",       "goes",
      "comes",    "says",     "seems",    "appears", "drops",      "falls",
      "deasserts"};  // (a value going low: WithNegatedLiterals)
  for (std::size_t k = 1; k < words.size(); ++k) {
    const std::string& w = words[k];
    if (!IsPlaceholder(placeholders, words[k - 1]) ||
        IsPlaceholder(placeholders, w) || w.size() <= 3 || w.back() != 's' ||
        StateWords().count(w) > 0 || MotionWords().count(w) > 0 ||
        RelationWords().count(w) > 0 || NegationWords().count(w) > 0 ||
        HoldWords().count(w) > 0 || OnsetWords().count(w) > 0 ||
        kRead.count(w) > 0 || internal::LookUp(w).verb_bases.empty()) {
      continue;
    }
    words[k] = "holds";
  }
  return words;
}

// "a holds until b holds, and at the step where b holds, c holds too":
// c is part of the until's goal, "a holds until b holds and c holds too".
Words AtTheGoal(Words words, std::span<const std::string> placeholders) {
  auto atoms = [&](std::size_t from, std::size_t to) {
    Words out;
    for (std::size_t k = from; k < to; ++k) {
      if (IsPlaceholder(placeholders, words[k])) {
        out.push_back(words[k]);
      }
    }
    return out;
  };
  const auto until = std::find(words.begin(), words.end(), "until");
  if (until == words.end()) return words;
  const std::size_t u = static_cast<std::size_t>(until - words.begin());
  for (std::size_t k = u + 1; k + 6 < words.size(); ++k) {
    if (words[k] != "," || words[k + 1] != "and" ||
        (words[k + 2] != "at" && words[k + 2] != "in") ||
        words[k + 3] != "the" || !StepUnit(words[k + 4]) ||
        (words[k + 5] != "where" && words[k + 5] != "when")) {
      continue;
    }
    const auto comma = std::find(
        words.begin() + static_cast<std::ptrdiff_t>(k) + 6, words.end(), ",");
    const std::size_t c = static_cast<std::size_t>(comma - words.begin());
    if (comma == words.end() || atoms(u + 1, k) != atoms(k + 6, c) ||
        atoms(u + 1, k).empty()) {
      return words;
    }
    Words out(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(k));
    out.emplace_back("and");
    out.insert(out.end(), comma + 1, words.end());
    return out;
  }
  return words;
}

// "b holds (exactly) two steps after each a": a response counted in
// steps, "whenever a holds, b holds two steps later".
Words DelayedAfter(Words words, std::span<const std::string> placeholders) {
  auto atom_in = [&](auto from, auto to) {
    return std::any_of(from, to, [&](const std::string& w) {
      return IsPlaceholder(placeholders, w);
    });
  };
  for (std::size_t k = 2; k + 1 < words.size(); ++k) {
    if (words[k] != "after" || !StepUnit(words[k - 1]) ||
        CountWord(words[k - 2]) == 0) {
      continue;
    }
    std::size_t begin = k - 2;
    if (begin > 0 && words[begin - 1] == "exactly") --begin;
    std::size_t cause = k + 1;
    static const WordSet kEvery = {"each", "every", "any", "a", "an", "the"};
    if (kEvery.count(words[cause]) > 0 && cause + 1 < words.size()) ++cause;
    const auto stop = std::find_if(
        words.begin() + static_cast<std::ptrdiff_t>(cause), words.end(),
        [](const std::string& w) { return w == "," || w == "."; });
    if (stop != words.end() || !atom_in(words.begin(), words.begin() + begin) ||
        !atom_in(words.begin() + static_cast<std::ptrdiff_t>(cause),
                 words.end())) {
      return words;
    }
    Words out{"whenever"};
    out.insert(out.end(), words.begin() + static_cast<std::ptrdiff_t>(cause),
               words.end());
    // ("after each request": the request happens.)
    if (words.end() - (words.begin() + static_cast<std::ptrdiff_t>(cause)) ==
        1) {
      out.emplace_back("holds");
    }
    out.emplace_back(",");
    out.insert(out.end(), words.begin(),
               words.begin() + static_cast<std::ptrdiff_t>(begin));
    out.insert(out.end(), {words[k - 2], words[k - 1], "later"});
    return out;
  }
  return words;
}

// Phrases rewritten to the words the reader reads them by: "at any time"
// in a condition, "every x that a ... must", "a stays true and b stays on
// until", "hold position", corrections' "if none arrives", "a with b"
// denied, "stop trying to", "check on", "every hour or so", elided values
// over steps.
Words PhrasesAsRead(Words words, std::span<const std::string> placeholders) {
  // "if a spill is detected at any time, ...": in a condition, "at any
  // time" is "ever", not "always".
  for (std::size_t k = 0, opened = 0; k + 2 < words.size(); ++k) {
    const std::string& w = words[k];
    if (w == "if" || w == "when" || w == "whenever" || w == "once") {
      opened = k + 1;
    } else if (w == "," || w == "then") {
      opened = 0;
    } else if (opened > 0 && w == "at" && words[k + 1] == "any" &&
               (words[k + 2] == "time" || words[k + 2] == "point" ||
                words[k + 2] == "moment" || words[k + 2] == "stage")) {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k),
                  words.begin() + static_cast<std::ptrdiff_t>(k) + 2);
      words[k] = "ever";
    }
  }
  // "every hour or so, check on a": a leading period repeats the clause
  // after it.
  if (const auto comma = std::find(words.begin(), words.end(), ",");
      comma != words.end() && comma - words.begin() <= 6 &&
      std::none_of(words.begin(), comma, [&](const std::string& w) {
        return IsPlaceholder(placeholders, w);
      })) {
    Item lead;
    lead.words.assign(words.begin(), comma);
    lead.atom.assign(lead.words.size(), -1);
    if (EveryPeriod(lead) ||
        HasAnyPhrase(lead, {"every so often", "from time to time",
                            "now and then", "every now and then"})) {
      const auto end = std::find(comma + 1, words.end(), ",");
      Words moved(comma + 1, end);
      moved.insert(moved.end(), lead.words.begin(), lead.words.end());
      moved.insert(moved.end(), end, words.end());
      words = std::move(moved);
    }
  }
  // "checking out with an empty cart must be impossible": "a with b"
  // denied is the pair at once.
  // (Denied in its own clause.)
  for (std::size_t k = 1; k + 1 < words.size(); ++k) {
    if (words[k] != "with" || !IsPlaceholder(placeholders, words[k - 1]) ||
        !IsPlaceholder(placeholders, words[k + 1])) {
      continue;
    }
    auto stop = [](const std::string& w) {
      return w == "," || w == ";" || w == "." || w == "and";
    };
    std::size_t from = k, to = k + 2;
    while (from > 0 && !stop(words[from - 1])) --from;
    while (to < words.size() && !stop(words[to])) ++to;
    if (std::none_of(words.begin() + static_cast<std::ptrdiff_t>(from),
                     words.begin() + static_cast<std::ptrdiff_t>(to),
                     [](const std::string& w) {
                       return NegationWords().count(w) > 0;
                     })) {
      continue;
    }
    words[k] = "and";
    const auto at = words.begin() + static_cast<std::ptrdiff_t>(k) + 2;
    words.insert(at, {"at", "the", "same", "time"});
  }
  // "it stops trying to a" stops a.
  for (std::size_t k = 1; k + 2 < words.size(); ++k) {
    if ((words[k - 1] == "stop" || words[k - 1] == "stops") &&
        words[k] == "trying" && words[k + 1] == "to") {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k),
                  words.begin() + static_cast<std::ptrdiff_t>(k) + 2);
    }
  }
  // "every packet that a on a port must eventually be b": each step of a
  // is the rule's trigger, "whenever a holds, it must eventually be b".
  for (std::size_t k = 0; k + 3 < words.size(); ++k) {
    if (words[k] != "every" && words[k] != "each") continue;
    std::size_t that = k + 1;
    while (that < words.size() && that - k <= 3 && words[that] != "that" &&
           words[that] != "which" &&
           !IsPlaceholder(placeholders, words[that])) {
      ++that;
    }
    if (that + 1 >= words.size() ||
        (words[that] != "that" && words[that] != "which") ||
        !IsPlaceholder(placeholders, words[that + 1])) {
      continue;
    }
    static const WordSet kModal = {"must", "shall", "should", "will",
                                   "is",   "has",   "gets",   "needs"};
    std::size_t modal = that + 2;
    while (modal < words.size() && modal - that <= 8 &&
           kModal.count(words[modal]) == 0 &&
           !IsPlaceholder(placeholders, words[modal]) && words[modal] != ",") {
      ++modal;
    }
    if (modal >= words.size() || kModal.count(words[modal]) == 0) continue;
    Words out(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(k));
    out.insert(out.end(), {"whenever", words[that + 1], "holds", ",", "it"});
    out.insert(out.end(), words.begin() + static_cast<std::ptrdiff_t>(modal),
               words.end());
    words = std::move(out);
    break;
  }
  // "a stays true and b stays on until c": both values kept until c,
  // "a and b stay true until c".
  static const WordSet kKeeps = {"stays", "remains", "stay", "remain"};
  static const WordSet kOn = {"true", "on", "high", "active", "enabled", "set"};
  for (std::size_t k = 0; k + 7 < words.size(); ++k) {
    if (IsPlaceholder(placeholders, words[k]) &&
        kKeeps.count(words[k + 1]) > 0 && kOn.count(words[k + 2]) > 0 &&
        words[k + 3] == "and" && IsPlaceholder(placeholders, words[k + 4]) &&
        kKeeps.count(words[k + 5]) > 0 && kOn.count(words[k + 6]) > 0 &&
        words[k + 7] == "until") {
      const std::string a = words[k], b = words[k + 4];
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k),
                  words.begin() + static_cast<std::ptrdiff_t>(k) + 7);
      words.insert(words.begin() + static_cast<std::ptrdiff_t>(k),
                   {a, "and", b, "stay", "true"});
    }
  }
  // "hold position over a", "hold your position at a": stay there.
  for (std::size_t k = 0; k + 1 < words.size(); ++k) {
    if (words[k] != "hold") continue;
    const std::size_t at = k + (words[k + 1] == "your" ? 2 : 1);
    if (at < words.size() && words[at] == "position") {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k) + 1,
                  words.begin() + static_cast<std::ptrdiff_t>(at) + 1);
      words[k] = "stay";
    }
  }
  // "..., and it may listen forever if none arrives": the closing "if
  // none arrives" is the until's end not coming, which "forever" says.
  if (words.size() > 4 &&
      std::find(words.begin(), words.end(), "forever") != words.end()) {
    std::size_t end = words.size();
    while (end > 0 && words[end - 1] == ".") --end;
    if (end >= 3 && words[end - 3] == "if" &&
        (words[end - 2] == "none" || words[end - 2] == "nothing")) {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(end) - 3,
                  words.begin() + static_cast<std::ptrdiff_t>(end));
    }
  }
  // "a holds, then in the next step b, and in the step after c": a value
  // over steps, elided ("in the step after that c holds").
  if (std::find(words.begin(), words.end(), "holds") != words.end() ||
      std::find(words.begin(), words.end(), "true") != words.end()) {
    auto ends = [&](std::size_t k) {
      return k >= words.size() || words[k] == "," || words[k] == "." ||
             words[k] == "and";
    };
    for (std::size_t k = 3; k < words.size(); ++k) {
      if (!IsPlaceholder(placeholders, words[k]) || !ends(k + 1)) continue;
      const bool next_step =
          words[k - 1] == "step" &&
          (words[k - 2] == "next" || words[k - 2] == "following") &&
          words[k - 3] == "the";
      const bool step_after = words[k - 1] == "after" &&
                              words[k - 2] == "step" && words[k - 3] == "the";
      if (!next_step && !step_after) continue;
      if (step_after) {
        words.insert(words.begin() + static_cast<std::ptrdiff_t>(k), "that");
        ++k;
      }
      words.insert(words.begin() + static_cast<std::ptrdiff_t>(k) + 1, "holds");
    }
  }
  // "check on a" looks in on a place ("on" states no value).
  for (std::size_t k = 1; k + 1 < words.size(); ++k) {
    if (words[k] == "on" && (words[k - 1] == "check" || words[k - 1] == "in") &&
        IsPlaceholder(placeholders, words[k + 1])) {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  return words;
}

Composition ReadWords(Words words, std::span<const std::string> placeholders) {
  Composition out;
  std::string frame;
  words = OwnVerbsAsHolds(std::move(words), placeholders);
  words = ReachedState(std::move(words));
  words = DelayedAfter(std::move(words), placeholders);
  words = AtTheGoal(std::move(words), placeholders);
  words = PhrasesAsRead(std::move(words), placeholders);
  // "the very next step" is the next step.
  for (std::size_t k = 1; k + 1 < words.size(); ++k) {
    if (words[k] == "very" && words[k - 1] == "the" && words[k + 1] == "next") {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  // "check that a holds and that b never holds": the second "that" opens
  // the second clause, as the first did.
  for (std::size_t k = 1; k + 1 < words.size(); ++k) {
    if (words[k] == "that" && words[k - 1] == "and" &&
        (words[k + 1] == "it" || IsPlaceholder(placeholders, words[k + 1]))) {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  // A frame before a condition scopes the whole rule ("it eventually holds
  // that if a holds then it always holds that b holds").
  static const WordSet kCondition = {"if", "whenever", "when", "once"};
  // "in the next state, it is always the case that ...": a time before a
  // frame is the outermost frame.
  if (const auto comma = std::find(words.begin(), words.end(), ",");
      comma != words.end() && comma - words.begin() <= 8 &&
      FrameAt(words, static_cast<std::size_t>(comma - words.begin()) + 1) !=
          nullptr) {
    const int steps = TimePhraseSteps(Words(words.begin(), comma));
    if (steps > 0) {
      frame.assign(static_cast<std::size_t>(steps), 'X');
      words.erase(words.begin(), comma + 1);
    }
  }
  const Frame* lead = FrameAt(words, 0);
  if (!InlineFrames(words) ||
      (lead != nullptr && words.size() > lead->words.size() &&
       kCondition.count(words[lead->words.size()]) > 0)) {
    words = WithoutFraming(std::move(words), &frame);
  }
  words = WithoutEmphaticAlways(std::move(words), placeholders);
  words = UntilThen(std::move(words));
  words = BeforeThat(std::move(words));
  words = NeverAgain(std::move(words));
  std::vector<Item> items = Splitter(std::move(words), placeholders).Run();

  ResolvePronouns(items);
  ChainTimePhrases(items);
  bool global = AttachBareClauses(items);
  // The innermost "always" is the composer's; the rest wrap its readings.
  if (!frame.empty() && frame.back() == 'G') {
    global = true;
    frame.pop_back();
  }
  Composer composer(std::move(items));
  composer.set_global(global);
  // Under "it eventually holds that" a condition is the frame's, not a
  // standing rule.
  composer.set_framed(!frame.empty());
  composer.set_denied(!frame.empty() && frame.back() == '!');
  out.denied_frame = frame.find('!') != std::string::npos;
  std::optional<Node> root = composer.Parse();
  if (!root) return out;
  out.clauses = composer.clauses();
  out.dangling = composer.dangling();
  out.spec = composer.spec();
  out.readings = composer.Emit(*root);
  for (Reading& r : out.readings) {
    for (std::size_t k = frame.size(); k-- > 0;) {
      r.formula = frame[k] == 'G'   ? G(r.formula)
                  : frame[k] == 'F' ? F(r.formula)
                  : frame[k] == 'X' ? X(r.formula)
                                    : Not(r.formula);
    }
  }
  return out;
}

// Whether a sentence continues the one before it: it opens with a
// connective ("then go to b", "but first a") or refers back to it ("do not
// touch c on the way", "stay there", "after that ...", "it must not hold
// again"), or lifts one of its constraints ("you may now enter b"). An
// opening frame ("it is always the case that") and an
// existential "there is" refer to nothing.
bool ContinuesTheSentenceBefore(const Words& sentence) {
  static const WordSet kOpening = {
      "and",       "but",        "then",       "so",        "or",    "once",
      "after",     "afterwards", "afterward",  "finally",   "next",  "lastly",
      "later",     "before",     "thereafter", "meanwhile", "until", "till",
      "otherwise", "else",       "from",       "while",     "when",  "there"};
  static const WordSet kBack = {
      "then",       "there",      "thereafter", "afterwards", "afterward",
      "again",      "back",       "way",        "first",      "same",
      "previous",   "earlier",    "meanwhile",  "otherwise",  "it",
      "its",        "them",       "they",       "here",       "later",
      "previously", "beforehand", "firstly",    "such",       "now",
      "already"};
  static const WordSet kDemonstrative = {"that", "this", "these", "those"};
  static const WordSet kBeforeDemonstrative = {
      "after",    "before", "from",     "until", "till", "than",
      "do",       "doing",  "done",     "with",  "of",   "reach",
      "reaching", "visit",  "visiting", "at"};
  static const WordSet kExistential = {
      "is", "are", "was", "were", "will", "must", "should", "exists", "exist"};
  // ". And eventually a and b hold", ". And it is always the case that
  // ...": a new property of the whole trace, joined to the one before.
  static const WordSet kOwnTime = {"eventually", "always",     "globally",
                                   "infinitely", "invariably", "never"};
  if (sentence.size() > 2 && sentence.front() == "and" &&
      (kOwnTime.count(sentence[1]) > 0 || FrameAt(sentence, 1) != nullptr)) {
    return false;
  }
  Words w = sentence;
  std::string frame;
  w = WithoutFraming(std::move(w), &frame);
  if (w.empty()) return true;
  if (frame.empty() && kOpening.count(w.front()) > 0) return true;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::string& x = w[k];
    const std::string& next = k + 1 < w.size() ? w[k + 1] : std::string();
    if (x == "there" && kExistential.count(next) > 0) continue;
    // A permission ("you can now go to b") lifts a constraint before it.
    if (kBack.count(x) > 0 || PermissionWords().count(x) > 0) return true;
    if (kDemonstrative.count(x) > 0 &&
        (k + 1 == w.size() || next == "," ||
         (k > 0 && kBeforeDemonstrative.count(w[k - 1]) > 0))) {
      return true;
    }
  }
  return false;
}

// A command's statements, read apart and conjoined: its sentences ("go to
// a. avoid b.") unless one continues the sentence before it, and a clause
// that opens with its own frame after "and" ("..., and it is always the
// case that ..."). A statement that names no placeholder joins its
// neighbour. Inside a statement a full stop is a comma.
std::vector<Words> Statements(const Words& words,
                              std::span<const std::string> placeholders) {
  auto names = [&](const Words& w) {
    return std::any_of(w.begin(), w.end(), [&](const std::string& x) {
      return IsPlaceholder(placeholders, x);
    });
  };
  // Cut at full stops and at "and" before a frame of its own.
  struct Piece {
    Words words;
    bool framed{false};
  };
  std::vector<Piece> pieces(1);
  for (std::size_t k = 0; k < words.size(); ++k) {
    const std::string& x = words[k];
    if (x == ".") {
      pieces.emplace_back();
      continue;
    }
    const Frame* own = x == "and" ? FrameAt(words, k + 1, false) : nullptr;
    if (own != nullptr && !own->ops.empty() && own->words.front() == "it" &&
        names(pieces.back().words)) {
      Words& before = pieces.back().words;
      if (!before.empty() && before.back() == ",") before.pop_back();
      pieces.push_back({{}, true});
      continue;
    }
    pieces.back().words.push_back(x);
  }
  std::vector<Words> out;
  for (Piece& piece : pieces) {
    if (piece.words.empty()) continue;
    // ("…. Note that b might never happen": a remark on the one before.)
    Item remark;
    remark.words = piece.words;
    const bool own =
        piece.framed ||
        (!ContinuesTheSentenceBefore(piece.words) && !SaysNotNeeded(remark) &&
         names(piece.words) && !out.empty() && names(out.back()));
    if (own || out.empty()) {
      out.push_back(std::move(piece.words));
    } else {
      out.back().emplace_back(",");
      out.back().insert(out.back().end(), piece.words.begin(),
                        piece.words.end());
    }
  }
  // A leading statement that names nothing joins the one after it.
  if (out.size() > 1 && !names(out.front())) {
    out[1].insert(out[1].begin(), ",");
    out[1].insert(out[1].begin(), out[0].begin(), out[0].end());
    out.erase(out.begin());
  }
  return out;
}

Composition ReadStatement(Words words,
                          std::span<const std::string> placeholders);

}  // namespace

namespace {

std::string Joined(const Words& words) {
  std::string text;
  for (const std::string& w : words) {
    if (!text.empty() && w != "," && w != ";" && w != ".") text += ' ';
    text += w;
  }
  return text;
}

}  // namespace

std::vector<std::string> SplitStatements(
    std::string_view lifted_text, std::span<const std::string> placeholders) {
  std::vector<std::string> out;
  for (const Words& st : Statements(Tokenize(lifted_text), placeholders)) {
    out.push_back(Joined(st));
  }
  return out;
}

std::string WithoutSelfCorrections(std::string_view lifted_text,
                                   std::span<const std::string> placeholders) {
  const Words words = Tokenize(lifted_text);
  auto is_atom = [&](const std::string& w) {
    return IsPlaceholder(placeholders, w);
  };
  // The first ", no wait," / ", sorry, I meant" / ", or rather" /
  // ", actually scratch that," (a marker of two words needs no comma:
  // "go to a no wait go to b first").
  std::size_t at = words.size(), len = 0;
  for (std::size_t k = 1; k < words.size() && at == words.size(); ++k) {
    const std::size_t m = CorrectionMarkerAt(words, k);
    // ("... is hot. Correction: ...": a marker after a full stop.)
    const bool opens = words[k - 1] == "," || words[k - 1] == ".";
    if (m > 0 && (opens || (m >= 2 && words[k] != "i"))) {
      at = k;
      len = m;
    }
  }
  if (at == words.size()) return std::string(lifted_text);
  Words before(words.begin(),
               words.begin() + static_cast<std::ptrdiff_t>(at) -
                   (words[at - 1] == "," || words[at - 1] == "." ? 1 : 0));
  std::size_t from = at + len;
  // (", no sorry, I meant b": the rest after every marker word.)
  static const WordSet kFiller = {
      ",",       "i",    "meant",    "mean",  "no",   "sorry",     "wait",
      "scratch", "that", "actually", "never", "mind", "correction"};
  while (from < words.size() && kFiller.count(words[from]) > 0) ++from;
  const Words rest(words.begin() + from, words.end());
  Words said, corrected;
  for (const std::string& w : before) {
    if (is_atom(w)) said.push_back(w);
  }
  for (const std::string& w : rest) {
    if (is_atom(w)) corrected.push_back(w);
  }
  if (corrected.empty()) return std::string(lifted_text);
  Words out;
  // "go to the lobby, no sorry, I meant b" with no landmark before: the
  // correction in the taken-back object's place, or as said.
  if (said.empty()) {
    static const WordSet kCue = {"to",      "into",   "at",
                                 "visit",   "reach",  "enter",
                                 "through", "toward", "towards"};
    const bool own_verb = std::any_of(
        rest.begin(), rest.end(),
        [](const std::string& w) { return MotionWords().count(w) > 0; });
    const auto cue =
        std::find_if(before.rbegin(), before.rend(),
                     [](const std::string& w) { return kCue.count(w) > 0; });
    if (!own_verb && cue != before.rend()) {
      out.assign(before.begin(), cue.base());
    }
    out.insert(out.end(), rest.begin(), rest.end());
    return Joined(out);
  }
  const bool restated = NamesAll(corrected, said);
  // "a holds whenever b holds. correction: whenever b or c holds": the
  // clause its connective opens again, replaced.
  static const WordSet kOpeners = {"whenever", "when",   "if",    "until",
                                   "unless",   "before", "after", "while"};
  const auto opener =
      rest.empty() || kOpeners.count(rest.front()) == 0
          ? before.end()
          : std::find(before.begin(), before.end(), rest.front());
  if (opener != before.end()) {
    const auto clause_end =
        std::find_if(opener, before.end(),
                     [](const std::string& w) { return w == "," || w == "."; });
    out.assign(before.begin(), opener);
    out.insert(out.end(), rest.begin(), rest.end());
    out.insert(out.end(), clause_end, before.end());
  } else if (restated) {
    // "go to a, then b, no wait, b first, then a": the rest is the
    // command, after the words that led to the first place.
    const auto first = std::find_if(before.begin(), before.end(), is_atom);
    out.assign(before.begin(), first);
    out.insert(out.end(), rest.begin(), rest.end());
  } else if (std::find(rest.begin(), rest.end(), "first") != rest.end()) {
    // "go to a, no wait, b first": a step before the rest.
    out = before;
    out.emplace_back(",");
    out.emplace_back("but");
    out.insert(out.end(), rest.begin(), rest.end());
  } else {
    // "go to a, sorry, I meant b": b in a's place.
    const auto last = std::find_if(before.rbegin(), before.rend(), is_atom);
    out.assign(before.begin(), last.base() - 1);
    out.insert(out.end(), rest.begin(), rest.end());
    out.insert(out.end(), last.base(), before.end());
  }
  return Joined(out);
}

std::string WithoutRestatedClauses(std::string_view lifted_text,
                                   std::span<const std::string> placeholders) {
  auto is_atom = [&](const std::string& w) {
    return IsPlaceholder(placeholders, w);
  };
  // "a stops when b is pressed: at every step where b is pressed, a holds
  // in the next step": what follows a colon and names every placeholder of
  // its sentence again restates it.
  if (const std::size_t colon = lifted_text.find(':');
      colon != std::string_view::npos) {
    const std::size_t stop = lifted_text.rfind('.', colon);
    const std::size_t start = stop == std::string_view::npos ? 0 : stop + 1;
    const Words before = Tokenize(lifted_text.substr(start, colon - start));
    const Words after = Tokenize(lifted_text.substr(colon + 1));
    Words said, restated;
    for (const std::string& w : before) {
      if (is_atom(w)) said.push_back(w);
    }
    for (const std::string& w : after) {
      if (w == ".") break;
      if (is_atom(w)) restated.push_back(w);
    }
    if (!said.empty() && NamesAll(restated, said)) {
      return WithoutRestatedClauses(
          std::string(lifted_text.substr(0, start)) + " " +
              std::string(lifted_text.substr(colon + 1)),
          placeholders);
    }
  }
  Words words = Tokenize(lifted_text);
  static const std::vector<Words> kMarkers = {{"that", "is"},
                                              {"i", ".", "e"},
                                              {"i", "e"},
                                              {"ie"},
                                              {"in", "other", "words"}};
  for (std::size_t k = 1; k < words.size(); ++k) {
    if (words[k - 1] != "," && words[k - 1] != ";") continue;
    const auto marker =
        std::find_if(kMarkers.begin(), kMarkers.end(), [&](const Words& m) {
          return k + m.size() < words.size() &&
                 std::equal(m.begin(), m.end(), words.begin() + k);
        });
    if (marker == kMarkers.end()) continue;
    std::size_t from = k + marker->size();
    while (from < words.size() && (words[from] == "," || words[from] == ".")) {
      ++from;
    }
    // The statement restated, and the restatement, up to their stops.
    std::size_t start = k - 1;
    while (start > 0 && words[start - 1] != ".") --start;
    std::size_t end = from;
    while (end < words.size() && words[end] != ".") ++end;
    Words said, restated;
    for (std::size_t i = start; i < k; ++i) {
      if (is_atom(words[i])) said.push_back(words[i]);
    }
    for (std::size_t i = from; i < end; ++i) {
      if (is_atom(words[i])) restated.push_back(words[i]);
    }
    const bool all = !restated.empty() && NamesAll(restated, said);
    if (!all) continue;
    words.erase(words.begin() + static_cast<std::ptrdiff_t>(start),
                words.begin() + static_cast<std::ptrdiff_t>(from));
    return Joined(words);
  }
  return std::string(lifted_text);
}

Composition ReadClauses(std::string_view lifted_text,
                        std::span<const std::string> placeholders) {
  return ReadStatement(Tokenize(lifted_text), placeholders);
}

namespace {

Composition ReadStatement(Words words,
                          std::span<const std::string> placeholders) {
  std::replace(words.begin(), words.end(), std::string("."), std::string(","));
  // "between q and r, p never holds": the property's readings restricted
  // to the scope, when they have a shape the scope knows.
  Words body = words;
  if (const std::optional<Scope> scope = TakeScope(body, placeholders)) {
    Composition inner = ReadWords(std::move(body), placeholders);
    // (Only when the best reading has a pattern's shape: "after a becomes
    // true, b is true in the following step" is a response, not a scope.)
    Readings scoped;
    for (const Reading& r : inner.readings) {
      if (auto f = Scoped(*scope, r.formula)) {
        scoped.push_back({*f, r.score, r.pattern + "scope;"});
      } else if (scoped.empty()) {
        break;
      }
    }
    if (inner.spec && !scoped.empty()) {
      inner.readings = std::move(scoped);
      return inner;
    }
  }
  return ReadWords(std::move(words), placeholders);
}

}  // namespace

}  // namespace selp::translate::internal
