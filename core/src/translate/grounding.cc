#include "selp/translate/grounding.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "lexicon.h"

namespace selp::translate {
namespace {

// Longest mention, in words.
constexpr std::size_t kMaxMentionWords = 12;
// Grammar words that may stand between two pieces of one name.
constexpr std::size_t kMaxGrammarGap = 3;
// Quality of a word match by kind: the same word after normalisation, a
// WordNet synonym, initials, a category word (hypernym).
constexpr double kSynonymQuality = 0.8;
constexpr double kInitialsQuality = 0.8;
constexpr double kCategoryQuality = 0.6;
// A misspelt name word ("Outfiters" for "Outfitters") counts as spelled,
// a little less.
constexpr double kMisspellingQuality = 0.85;
// A name word cut short that no dictionary knows ("ack" for
// "acknowledged", "req" for "request").
constexpr double kTruncationQuality = 0.8;
// A mention of a name's head noun alone ("the bakery") scores at least
// this (times the match quality) when it misses the rest of the name.
constexpr double kHeadScore = 0.55;

std::unordered_set<std::string> WordSet(std::string_view words) {
  std::unordered_set<std::string> out;
  std::istringstream in{std::string(words)};
  for (std::string w; in >> w;) out.insert(w);
  return out;
}

// Adverbs a clause-like name may have inside it in a command.
const std::unordered_set<std::string>& ClauseAdverbs() {
  static const auto kWords =
      WordSet("eventually ever never always not still also finally");
  return kWords;
}

// Words that do not name landmarks on their own: articles, prepositions,
// conjunctions, pronouns, auxiliaries and the command words of robot
// missions. They match a name's word only when spelled the same.
const std::unordered_set<std::string>& FunctionWords() {
  static const auto kWords = WordSet(
      "a an the this that these those some any each every all both "
      "either neither no none other another to of in on at by for "
      "from with without into onto through via past over under near "
      "around toward towards across along between behind beyond "
      "inside outside within upon up down out off away back and or "
      "nor but so yet if then than else otherwise when whenever "
      "while until till unless before after once twice thrice again "
      "also as because since where wherever which who what how i you "
      "we it its they them your my our their he she me us is are was "
      "were be been being am isnt arent wasnt werent wont do does did dont "
      "doesnt not never "
      "always eventually finally last next later now soon still ever "
      "must should shall will would can cannot cant could may might "
      "have has had having go goes going went gone visit visits "
      "visiting visited reach reaching reached move moving head "
      "heading walk fly drive travel navigate enter entering leave "
      "leaving avoid avoiding stay staying remain keep make sure "
      "ensure get come return pass find arrive touch put pick place "
      "there here only just even very too least most more less same "
      "whole way times time order end ltl ltlf ctl turns turned turning "
      "becomes became become");
  return kWords;
}

bool IsFunction(const std::string& w) { return FunctionWords().count(w) > 0; }

// Nouns that follow "the" without naming a landmark.
bool IsGenericNoun(const std::string& w) {
  static const auto kWords = WordSet(
      "end beginning start rest following order sequence route path "
      "task mission same moment meantime time way process number "
      "list former latter previous above below aforementioned robot "
      "drone arm user goal target location locations place places "
      "landmark landmarks area areas spot point points destination "
      "destinations one ones others opposite side middle front top "
      "bottom left right world environment map city building "
      "waypoint waypoints state states step steps instant instants "
      "transition transitions cycle cycles moments");
  return kWords.count(w) > 0;
}

// "two" -> "2", "second" / "2nd" -> "2"; "" for other words.
std::string NumberValue(const std::string& w) {
  static const std::map<std::string, int> kNumbers = {
      {"zero", 0},        {"one", 1},          {"two", 2},
      {"three", 3},       {"four", 4},         {"five", 5},
      {"six", 6},         {"seven", 7},        {"eight", 8},
      {"nine", 9},        {"ten", 10},         {"eleven", 11},
      {"twelve", 12},     {"thirteen", 13},    {"fourteen", 14},
      {"fifteen", 15},    {"sixteen", 16},     {"seventeen", 17},
      {"eighteen", 18},   {"nineteen", 19},    {"twenty", 20},
      {"thirty", 30},     {"forty", 40},       {"fifty", 50},
      {"first", 1},       {"second", 2},       {"third", 3},
      {"fourth", 4},      {"fifth", 5},        {"sixth", 6},
      {"seventh", 7},     {"eighth", 8},       {"ninth", 9},
      {"tenth", 10},      {"eleventh", 11},    {"twelfth", 12},
      {"thirteenth", 13}, {"fourteenth", 14},  {"fifteenth", 15},
      {"sixteenth", 16},  {"seventeenth", 17}, {"eighteenth", 18},
      {"nineteenth", 19}, {"twentieth", 20}};
  if (auto it = kNumbers.find(w); it != kNumbers.end()) {
    return std::to_string(it->second);
  }
  // "2nd" with its digit spelled out: "twond", "onest", "threerd".
  for (std::string_view suffix : {"st", "nd", "rd", "th"}) {
    if (w.size() <= suffix.size() ||
        w.compare(w.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    auto it = kNumbers.find(w.substr(0, w.size() - suffix.size()));
    if (it != kNumbers.end() && it->second <= 10) {
      return std::to_string(it->second);
    }
  }
  std::size_t digits = 0;
  while (digits < w.size() &&
         std::isdigit(static_cast<unsigned char>(w[digits])) != 0) {
    ++digits;
  }
  if (digits == 0) return "";
  const std::string suffix = w.substr(digits);
  if (suffix.empty() || suffix == "st" || suffix == "nd" || suffix == "rd" ||
      suffix == "th") {
    std::string value = w.substr(0, digits);
    value.erase(0, std::min(value.find_first_not_of('0'), value.size() - 1));
    return value;
  }
  return "";
}

bool EndsWith(const std::string& w, std::string_view s) {
  return w.size() >= s.size() &&
         w.compare(w.size() - s.size(), s.size(), s) == 0;
}

// British spellings in American form, by rule (both sides are rewritten,
// so a rule only has to map the two spellings to one form): theatre /
// theater, colour / color, organise / organize, analyse / analyze,
// travelling / traveling, catalogue / catalog.
std::string CanonicalSpelling(std::string w) {
  if (w.size() < 5) return w;
  auto replace_end = [&](std::string_view from, std::string_view to) {
    if (!EndsWith(w, from)) return false;
    w.replace(w.size() - from.size(), from.size(), to);
    return true;
  };
  replace_end("tre", "ter") || replace_end("tres", "ters") ||
      replace_end("bre", "ber") || replace_end("our", "or") ||
      replace_end("ours", "ors") || replace_end("ise", "ize") ||
      replace_end("yse", "yze") || replace_end("ogue", "og");
  if (auto p = w.find("ll");
      p != std::string::npos && p + 2 < w.size() &&
      (w.compare(p + 2, 3, "ing") == 0 || w.compare(p + 2, 2, "ed") == 0)) {
    w.erase(p, 1);
  }
  if (auto p = w.find("our");
      p != std::string::npos && p > 0 && p + 3 < w.size()) {
    w.erase(p + 1, 1);  // "neighbourhood", "colours"
  }
  return w;
}

// Singular by rule, for words WordNet does not know ("donuts", "marlows").
std::string RuleSingular(const std::string& w) {
  if (w.size() <= 3) return w;
  if (EndsWith(w, "ies")) return w.substr(0, w.size() - 3) + "y";
  if (EndsWith(w, "ss") || EndsWith(w, "us") || EndsWith(w, "is")) return w;
  if (EndsWith(w, "ches") || EndsWith(w, "shes") || EndsWith(w, "xes")) {
    return w.substr(0, w.size() - 2);
  }
  if (EndsWith(w, "s")) return w.substr(0, w.size() - 1);
  return w;
}

// What a word is compared by.
struct WordFacts {
  std::string word;
  std::vector<std::string> keys;  // sorted, unique
  internal::WordSense sense;
  bool function{false};
  bool number{false};
  bool generic{false};  // IsGenericNoun: matched as spelled, not by meaning
};

WordFacts FactsOf(const std::string& word, bool possessive) {
  WordFacts f;
  f.word = word;
  f.function = IsFunction(word);
  f.generic = IsGenericNoun(word);
  std::vector<std::string> keys{word};
  if (f.function) {
    f.keys = keys;
    return f;
  }
  if (std::string n = NumberValue(word); !n.empty()) {
    keys.push_back(n);
    f.number = true;
  }
  if (possessive && EndsWith(word, "s") && word.size() > 2) {
    keys.push_back(word.substr(0, word.size() - 1));
  }
  f.sense = internal::LookUp(word);
  for (const std::string& b : f.sense.bases) keys.push_back(b);
  if (f.sense.bases.empty()) keys.push_back(RuleSingular(word));
  // A participle or past names its verb's noun ("granted" the `grant`,
  // "requested" the `request`); not a gerund ("parking" is no park).
  // A noun names its verb's event ("acknowledgement" is "acknowledged").
  // (A progressive names a verb that is no place: "keeps retransmitting"
  // the `retransmit`.)
  if (!EndsWith(word, "ing")) {
    for (const std::string& b : f.sense.verb_bases) keys.push_back(b);
    for (const std::string& v : f.sense.derived_verbs) keys.push_back(v);
  } else {
    for (const std::string& b : f.sense.verb_bases) {
      if (!internal::LookUp(b).place) keys.push_back(b);
    }
  }
  const std::size_t plain = keys.size();
  for (std::size_t i = 0; i < plain; ++i) {
    keys.push_back(CanonicalSpelling(keys[i]));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  f.keys = std::move(keys);
  return f;
}

bool ShareAny(const std::vector<std::string>& x,
              const std::vector<std::string>& y) {
  for (const std::string& a : x) {
    if (std::binary_search(y.begin(), y.end(), a)) return true;
  }
  return false;
}

bool ShareAnyId(const std::vector<long>& x, const std::vector<long>& y) {
  for (long a : x) {
    if (std::find(y.begin(), y.end(), a) != y.end()) return true;
  }
  return false;
}

// A word no dictionary knows, one or two edits from a name word as long as
// itself: a misspelling (one edit from five letters, two from nine).
bool Misspelling(const WordFacts& t, const WordFacts& n) {
  if (t.sense.known || t.word.size() < 5 || n.word.size() < 5) return false;
  const int limit = std::min(t.word.size(), n.word.size()) >= 9 ? 2 : 1;
  return internal::WithinEdits(t.word, n.word, limit);
}

// A short word no dictionary knows that cuts a known word short ("ack" for
// "acknowledged", "req" for "request"), or, written in a command
// (`letters`), keeps its first letter and some of the rest in order
// ("recv" for "receive"; a name's "Ren" abbreviates no "response").
bool Abbreviates(const WordFacts& s, const WordFacts& l, bool letters) {
  if (s.word.size() < 3 || s.word.size() > 4 || s.sense.known || s.function ||
      s.number || !l.sense.known || l.word.size() < s.word.size() + 2 ||
      s.word[0] != l.word[0]) {
    return false;
  }
  if (!letters) return l.word.starts_with(s.word);
  std::size_t at = 0;
  for (char c : s.word) {
    at = l.word.find(c, at);
    if (at == std::string::npos) return false;
    ++at;
  }
  return true;
}

// How well a command word matches a name word, in [0, 1].
double Quality(const WordFacts& t, const WordFacts& n) {
  if (t.word == n.word) return 1.0;
  if (t.function || n.function) return 0.0;
  if (ShareAny(t.keys, n.keys)) return 1.0;
  if (t.number || n.number || t.word.size() < 3 || n.word.size() < 3 ||
      t.generic) {
    return 0.0;
  }
  if (ShareAnyId(t.sense.synsets, n.sense.synsets)) return kSynonymQuality;
  // A category word: the command's noun is a hypernym of the name's.
  std::vector<long> t_nouns;
  for (long s : t.sense.synsets) {
    if (s > 0) t_nouns.push_back(s);
  }
  if (ShareAnyId(t_nouns, n.sense.hypernyms)) return kCategoryQuality;
  return 0.0;
}

std::vector<std::string> SplitSpaces(std::string_view phrase) {
  std::vector<std::string> words;
  std::istringstream in{std::string(phrase)};
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// A landmark's name as word ids into the vocabulary.
struct Name {
  std::vector<int> words;
  std::vector<double> weights;
  double total{0};
  int head{-1};  // index of the last content word, or -1
};

struct Vocabulary {
  std::vector<WordFacts> words;
  std::vector<std::vector<Name>> names;  // per landmark
};

Vocabulary BuildVocabulary(std::span<const Landmark> landmarks) {
  Vocabulary v;
  std::unordered_map<std::string, int> index;
  std::vector<std::unordered_set<int>> landmarks_of;
  auto word_id = [&](const std::string& w) {
    auto [it, added] = index.emplace(w, static_cast<int>(v.words.size()));
    if (added) {
      WordFacts facts = FactsOf(w, false);
      // A single letter in a name is a label, like a number ("room a").
      if (w.size() == 1 && std::isalpha(static_cast<unsigned char>(w[0]))) {
        facts.function = false;
        facts.number = true;
      }
      v.words.push_back(std::move(facts));
      landmarks_of.emplace_back();
    }
    return it->second;
  };
  v.names.resize(landmarks.size());
  for (std::size_t l = 0; l < landmarks.size(); ++l) {
    std::set<std::vector<int>> seen;
    for (const std::string& phrase : landmarks[l].phrases) {
      std::vector<std::string> words = SplitSpaces(phrase);
      // A name a person wrote opens with its article ("A request is
      // made"); only an id's words make "a" a label ("room_a").
      if (&phrase != &landmarks[l].phrases.front() && words.size() > 1 &&
          (words[0] == "a" || words[0] == "an")) {
        words.erase(words.begin());
      }
      std::vector<int> ids;
      for (const std::string& w : words) ids.push_back(word_id(w));
      if (ids.empty()) continue;
      for (int id : ids) landmarks_of[id].insert(static_cast<int>(l));
      std::vector<std::vector<int>> variants{ids};
      // "floor 2" is also said "the second floor".
      if (ids.size() > 1 && v.words[ids.back()].number) {
        std::vector<int> front{ids.back()};
        front.insert(front.end(), ids.begin(), ids.end() - 1);
        variants.push_back(std::move(front));
      }
      for (std::vector<int>& words : variants) {
        if (seen.insert(words).second) {
          v.names[l].push_back({std::move(words), {}, 0, -1});
        }
      }
    }
  }
  // Rarity: inverse document frequency over the landmarks.
  const double n =
      static_cast<double>(std::max<std::size_t>(1, landmarks.size()));
  for (std::vector<Name>& names : v.names) {
    for (Name& name : names) {
      // Function words ("of", "the") weigh nothing unless the name has
      // nothing else.
      const bool all_function =
          std::all_of(name.words.begin(), name.words.end(),
                      [&](int w) { return v.words[w].function; });
      for (std::size_t k = 0; k < name.words.size(); ++k) {
        const WordFacts& f = v.words[name.words[k]];
        double w = std::log(
            1.0 + n / static_cast<double>(landmarks_of[name.words[k]].size()));
        if (f.function && !all_function) w = 0;
        name.weights.push_back(w);
        name.total += w;
        if (!f.function && !f.number) name.head = static_cast<int>(k);
      }
    }
  }
  return v;
}

// A command word with its matches against the vocabulary.
struct TokenFacts {
  WordFacts facts;
  std::unordered_map<int, double> quality;  // word id -> quality
  std::string letters;  // initials it may stand for ("cpcc"), or ""
};

// The best alignment of a span with a name: word matches in order, with
// skipped (extra) command words and skipped (missing) name words.
struct Alignment {
  double weight{-1};
  int matched{0};
  int content{0};  // matched words that are neither function words nor numbers
  int exact{0};    // content words matched as spelled (not by meaning)
};

bool Better(const Alignment& a, const Alignment& b) {
  if (a.weight != b.weight) return a.weight > b.weight;
  return a.matched > b.matched;
}

class Matcher {
 public:
  Matcher(std::string_view text, std::span<const Token> tokens,
          std::span<const Landmark> landmarks)
      : text_(text), tokens_(tokens), vocab_(BuildVocabulary(landmarks)) {
    std::unordered_map<std::string, std::vector<int>> by_key;
    for (std::size_t w = 0; w < vocab_.words.size(); ++w) {
      for (const std::string& k : vocab_.words[w].keys) {
        by_key[k].push_back(static_cast<int>(w));
      }
    }
    facts_.reserve(tokens.size());
    for (const Token& t : tokens) {
      TokenFacts tf{FactsOf(t.word, t.possessive), {}, ""};
      for (std::size_t w = 0; w < vocab_.words.size(); ++w) {
        const double q = Quality(tf.facts, vocab_.words[w]);
        if (q > 0) tf.quality[static_cast<int>(w)] = q;
      }
      // Only a word that spells no name word is read as a misspelt one.
      const bool spelled =
          std::any_of(tf.quality.begin(), tf.quality.end(),
                      [](const auto& wq) { return wq.second >= 1.0; });
      for (std::size_t w = 0; w < vocab_.words.size() && !spelled; ++w) {
        const WordFacts& n = vocab_.words[w];
        if (Misspelling(tf.facts, n)) {
          tf.quality[static_cast<int>(w)] = kMisspellingQuality;
        } else if (Abbreviates(n, tf.facts, false) ||
                   Abbreviates(tf.facts, n, true)) {
          tf.quality[static_cast<int>(w)] = kTruncationQuality;
        }
      }
      const bool alpha = std::all_of(t.word.begin(), t.word.end(), [](char c) {
        return std::isalpha(static_cast<unsigned char>(c)) != 0;
      });
      if (alpha && !tf.facts.function &&
          ((t.all_caps && t.word.size() >= 2) ||
           (t.word.size() >= 3 && !tf.facts.sense.known))) {
        tf.letters = t.word;
      }
      facts_.push_back(std::move(tf));
    }
    // Joined neighbours ("gold leaf" -> goldleaf).
    joined_.resize(tokens.size());
    // (And an inflected verb's base with its particle: "takes off" ->
    // takeoff.)
    for (std::size_t i = 0; i + 1 < tokens.size(); ++i) {
      if (tokens[i + 1].break_before) continue;
      std::vector<std::string> firsts{tokens[i].word};
      for (const std::string& base : facts_[i].facts.sense.verb_bases) {
        firsts.push_back(base);
      }
      // (And a word's initial with the next word: "emergency stop" ->
      // estop, "electronic mail" -> email.)
      if (tokens[i].word.size() >= 3 && !facts_[i].facts.function &&
          !facts_[i].facts.number) {
        firsts.push_back(tokens[i].word.substr(0, 1));
      }
      for (const std::string& first : firsts) {
        WordFacts joined = FactsOf(first + tokens[i + 1].word, false);
        for (const std::string& k : joined.keys) {
          if (auto it = by_key.find(k); it != by_key.end()) {
            joined_[i].insert(it->second.begin(), it->second.end());
          }
        }
      }
    }
  }

  std::size_t num_landmarks() const { return vocab_.names.size(); }

  // Does token `i` match any word of landmark `l`?
  // Does token `i` with the token after it spell a word of landmark `l`?
  bool JoinsNext(std::size_t i, std::size_t l) const {
    for (const Name& name : vocab_.names[l]) {
      for (int w : name.words) {
        if (joined_[i].count(w) > 0) return true;
      }
    }
    return false;
  }

  bool Touches(std::size_t i, std::size_t l) const {
    for (const Name& name : vocab_.names[l]) {
      for (int w : name.words) {
        if (facts_[i].quality.count(w) > 0 || joined_[i].count(w) > 0) {
          return true;
        }
      }
      if (!facts_[i].letters.empty() && name.words.size() >= 2) return true;
    }
    return false;
  }

  struct Score {
    double score{0};
    double recall{0};
    int matched{0};
  };

  // Do tokens [a_first, a_end) and [b_first, b_end) match different words
  // of one of landmark `l`'s names (two pieces of the name, not the name
  // twice)?
  bool Complementary(std::size_t a_first, std::size_t a_end,
                     std::size_t b_first, std::size_t b_end,
                     std::size_t l) const {
    for (const Name& name : vocab_.names[l]) {
      auto words_of = [&](std::size_t first, std::size_t end) {
        std::set<int> out;
        for (std::size_t i = first; i < end; ++i) {
          for (int w : name.words) {
            if (facts_[i].quality.count(w) > 0) out.insert(w);
          }
        }
        return out;
      };
      const std::set<int> a = words_of(a_first, a_end);
      const std::set<int> b = words_of(b_first, b_end);
      if (a.empty() || b.empty()) continue;
      if (std::none_of(a.begin(), a.end(),
                       [&](int w) { return b.count(w) > 0; })) {
        return true;
      }
    }
    return false;
  }

  // The score of landmark `l` for tokens [first, end).
  Score ScoreSpan(std::size_t first, std::size_t end, std::size_t l) const {
    Score best;
    for (const Name& name : vocab_.names[l]) {
      Alignment a = Align(first, end, name);
      if (a.weight <= 0 || name.total <= 0) continue;
      const double recall = std::min(1.0, a.weight / name.total);
      const bool whole = recall > 1.0 - 1e-9;
      if (a.content == 0 && !whole) continue;
      const double length = static_cast<double>(end - first);
      // Meaning alone ("single" for "ace") grounds only a name's head.
      double score = a.exact == 0 && !whole
                         ? 0
                         : recall * (0.5 + 0.5 * a.matched / length);
      if (!whole && name.head >= 0) {
        const int head = name.words[static_cast<std::size_t>(name.head)];
        for (std::size_t i = first; i < end; ++i) {
          auto it = facts_[i].quality.find(head);
          if (it != facts_[i].quality.end() && length == 1) {
            score = std::max(score, kHeadScore * it->second);
          }
        }
      }
      if (score > best.score) best = {score, recall, a.matched};
    }
    return best;
  }

 private:
  Alignment Align(std::size_t first, std::size_t end, const Name& name) const {
    const std::size_t len = end - first, m = name.words.size();
    std::vector<Alignment> dp((len + 1) * (m + 1));
    auto at = [&](std::size_t a, std::size_t b) -> Alignment& {
      return dp[a * (m + 1) + b];
    };
    at(0, 0).weight = 0;
    auto relax = [&](std::size_t a, std::size_t b, Alignment cand) {
      if (a <= len && b <= m && Better(cand, at(a, b))) at(a, b) = cand;
    };
    for (std::size_t a = 0; a <= len; ++a) {
      for (std::size_t b = 0; b <= m; ++b) {
        const Alignment cur = at(a, b);
        if (cur.weight < 0) continue;
        if (b < m) relax(a, b + 1, cur);  // a name word the command omits
        if (a == len) continue;
        const std::size_t i = first + a;
        const TokenFacts& t = facts_[i];
        // An extra word; of function words only an "&" and an adverb
        // inside a clause ("the system eventually shuts down").
        if (!t.facts.function || text_[tokens_[i].span.begin] == '&' ||
            (a > 0 && b > 0 && b < m &&
             ClauseAdverbs().count(t.facts.word) > 0)) {
          relax(a + 1, b, cur);
        }
        const bool content = !t.facts.function && !t.facts.number;
        if (b < m) {
          // An article opens no name ("a room" is not room_a).
          const bool article_label = t.facts.function && a == 0 && m > 1 &&
                                     vocab_.words[name.words[b]].number;
          if (auto it = t.quality.find(name.words[b]);
              it != t.quality.end() && !article_label) {
            const int exact =
                content && it->second >= kMisspellingQuality ? 1 : 0;
            relax(a + 1, b + 1,
                  {cur.weight + name.weights[b] * it->second, cur.matched + 1,
                   cur.content + (content ? 1 : 0), cur.exact + exact});
          }
          // Two command words written as one name word.
          if (a + 1 < len && joined_[i].count(name.words[b]) > 0) {
            relax(a + 2, b + 1,
                  {cur.weight + name.weights[b], cur.matched + 2,
                   cur.content + 1, cur.exact + 1});
          }
          // One command word for two name words ("goldleaf" / gold leaf).
          if (b + 1 < m && content &&
              std::binary_search(t.facts.keys.begin(), t.facts.keys.end(),
                                 vocab_.words[name.words[b]].word +
                                     vocab_.words[name.words[b + 1]].word)) {
            relax(a + 1, b + 2,
                  {cur.weight + name.weights[b] + name.weights[b + 1],
                   cur.matched + 1, cur.content + 1, cur.exact + 1});
          }
          // Initials ("CPCC" for Central Piedmont Community College).
          if (!t.letters.empty()) {
            std::size_t pos = 0, k = b;
            double weight = 0;
            while (k < m && pos < t.letters.size()) {
              const WordFacts& w = vocab_.words[name.words[k]];
              if (w.word[0] == t.letters[pos]) {
                ++pos;
              } else if (!w.function) {
                break;
              }
              weight += name.weights[k];
              ++k;
            }
            if (pos == t.letters.size() && k - b >= 2) {
              relax(a + 1, k,
                    {cur.weight + kInitialsQuality * weight, cur.matched + 1,
                     cur.content + 1, cur.exact + 1});
            }
          }
        }
      }
    }
    Alignment best;
    for (std::size_t b = 0; b <= m; ++b) {
      if (Better(at(len, b), best)) best = at(len, b);
    }
    return best;
  }

  std::string_view text_;
  std::span<const Token> tokens_;
  Vocabulary vocab_;
  std::vector<TokenFacts> facts_;
  std::vector<std::unordered_set<int>> joined_;
};

std::string Quote(std::string_view text) {
  // (Appended: GCC 12 warns falsely, -Wrestrict, on an inlined "\"" + s.)
  std::string out = "\"";
  out.append(text);
  out.push_back('"');
  return out;
}

std::string ScoreText(double score) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.2f", score);
  return buffer;
}

double Rounded(double score) { return std::round(score * 1000.0) / 1000.0; }

Span SpanOf(std::span<const Token> tokens, std::size_t first, std::size_t end) {
  return {tokens[first].span.begin, tokens[end - 1].span.end};
}

std::string TextOf(std::string_view text, Span span) {
  return std::string(text.substr(span.begin, span.end - span.begin));
}

// The error for a mention that `candidates` (score, landmark) match about
// equally.
Error Ambiguous(std::string_view text, Span span,
                const std::vector<std::pair<double, std::size_t>>& candidates,
                std::span<const Landmark> landmarks) {
  std::string list;
  std::vector<Violation> violations;
  for (const auto& [score, l] : candidates) {
    if (!list.empty()) list += ", ";
    list += landmarks[l].id + " (" + ScoreText(score) + ")";
    violations.push_back(
        {"/text",
         "candidate " + landmarks[l].id + ", score " + ScoreText(score), span});
  }
  return Error{ErrorCode::kInvalidArgument,
               Quote(TextOf(text, span)) +
                   " matches several landmarks about equally: " + list +
                   "; name the landmark more fully",
               "translate.ambiguous_landmark", std::move(violations)};
}

// A word that may be (part of) a landmark's name where no landmark matched.
bool NameLike(const Token& t, const WordFacts& f) {
  if (f.function || f.number || IsGenericNoun(t.word)) return false;
  if (!internal::KeywordSpelling(t).empty()) return false;
  if (!std::isalpha(static_cast<unsigned char>(t.word[0]))) return false;
  return f.sense.place || !f.sense.known;
}

// Words after which a noun phrase is where the robot goes.
bool IsMotionCue(const std::string& w) {
  static const auto kCues = WordSet(
      "to at into onto visit reach enter through via past toward "
      "towards from avoid leave near inside around visiting reaching "
      "entering avoiding leaving");
  return kCues.count(w) > 0;
}

}  // namespace

std::vector<Token> Tokenize(std::string_view text) {
  std::vector<Token> tokens;
  bool pending_break = false, sentence_end = true, pending_colon = false;
  std::size_t i = 0;
  auto is_word_byte = [](unsigned char c) {
    return std::isalnum(c) != 0 || c >= 0x80 || c == '\'';
  };
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    // A dash (em or en) sets a clause apart, as a comma does.
    if (text.compare(i, 3, "\u2014") == 0 ||
        text.compare(i, 3, "\u2013") == 0) {
      pending_break = true;
      i += 3;
      continue;
    }
    // "&" is "and"; an arrow, "->" or "=>", "implies" ("req -> ack").
    const bool arrow =
        (c == '-' || c == '=') && i + 1 < text.size() && text[i + 1] == '>';
    if (c == '&' || arrow) {
      const std::size_t end = i + (arrow ? 2 : 1);
      tokens.push_back({arrow ? "implies" : "and",
                        {i, end},
                        false,
                        false,
                        false,
                        sentence_end,
                        pending_break});
      pending_break = sentence_end = pending_colon = false;
      i = end;
      continue;
    }
    if (!is_word_byte(c) || c == '\'') {
      if (c == '.') {
        // An abbreviation's full stop ("K.", "St.") keeps the name going.
        const bool abbreviation =
            !tokens.empty() && tokens.back().capitalised &&
            tokens.back().word.size() <= 3 && tokens.back().span.end == i;
        if (!abbreviation) pending_break = sentence_end = true;
      } else if (c == '!' || c == '?') {
        pending_break = sentence_end = true;
      } else if (c == ',' || c == ';' || c == ':' || c == '"') {
        // Names keep "-", "/", "@", "(...)": "Kneeland St @ Washington St".
        pending_break = true;
        pending_colon = pending_colon || c == ':';
      } else if (c == '(' || c == ')') {
        // An aside of three words or more is a clause of its own: "... (a
        // request need not ever be made)"; "Rsp(p)", "(North)" stay names.
        const std::size_t open = c == '(' ? i : text.rfind('(', i);
        const std::size_t close = c == ')' ? i : text.find(')', i);
        if (open != std::string_view::npos && close != std::string_view::npos &&
            open < close) {
          const std::string_view inside = text.substr(open, close - open);
          pending_break = pending_break ||
                          std::count(inside.begin(), inside.end(), ' ') >= 2;
        }
      }
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() &&
           is_word_byte(static_cast<unsigned char>(text[j]))) {
      ++j;
    }
    Token t;
    t.span = {i, j};
    std::string raw(text.substr(i, j - i));
    t.possessive =
        EndsWith(raw, "'s") || EndsWith(raw, "s'") || EndsWith(raw, "\u2019s");
    bool any_lower = false, any_alpha = false;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const char ch = raw[k];
      const auto u = static_cast<unsigned char>(ch);
      if (ch == '\'') continue;
      // A typographic apostrophe ("don\u2019t") is the plain one.
      if (raw.compare(k, 3, "\u2019") == 0) {
        k += 2;
        continue;
      }
      if (std::isalpha(u) != 0) {
        any_alpha = true;
        any_lower = any_lower || std::islower(u) != 0;
      }
      t.word += u < 0x80 ? static_cast<char>(std::tolower(u)) : ch;
    }
    // Trailing apostrophes ("Dunkin'") and lone quotes make no word.
    if (t.word.empty()) {
      i = j;
      continue;
    }
    // A contraction tokenised apart ("do n't", "ca n't") is one word, as
    // written together: "dont", "cant".
    if ((raw == "n't" || raw == "n\u2019t") && !tokens.empty() &&
        !pending_break) {
      tokens.back().word += "nt";
      tokens.back().span.end = j;
      i = j;
      continue;
    }
    t.capitalised = std::isupper(static_cast<unsigned char>(raw[0])) != 0;
    t.all_caps = any_alpha && !any_lower;
    t.sentence_start = sentence_end;
    t.break_before = pending_break;
    t.colon_before = pending_colon && !sentence_end;
    pending_break = sentence_end = pending_colon = false;
    tokens.push_back(std::move(t));
    i = j;
  }
  return tokens;
}

namespace {

// A full stop or "!" between two words that follow each other in a name
// is the name's own ("Creativo! Academy"): it ends no sentence there.
std::vector<Token> WithNamesUnbroken(std::span<const Token> tokens,
                                     std::span<const Landmark> landmarks) {
  std::vector<Token> out(tokens.begin(), tokens.end());
  for (std::size_t i = 1; i < out.size(); ++i) {
    if (!out[i].sentence_start) continue;
    const std::string pair = out[i - 1].word + " " + out[i].word;
    for (const Landmark& l : landmarks) {
      const bool inside = std::any_of(
          l.phrases.begin(), l.phrases.end(), [&](const std::string& p) {
            return (" " + p + " ").find(" " + pair + " ") != std::string::npos;
          });
      if (inside) {
        out[i].sentence_start = out[i].break_before = false;
        break;
      }
    }
  }
  return out;
}

// How a mention names several landmarks at once: "both kitchens", "all
// three rooms", "each of the kitchens", "the kitchens" (all of them), "any
// kitchen", "either kitchen" (one of them).
struct Collective {
  bool any{false};
};
std::optional<Collective> CollectiveAt(std::span<const Token> tokens,
                                       std::size_t first, std::size_t end,
                                       std::size_t landmarks) {
  const std::string& head = tokens[end - 1].word;
  const internal::WordSense sense = internal::LookUp(head);
  const bool plural = !sense.bases.empty() && head.back() == 's';
  std::string quantifier;
  std::size_t count = 0;
  for (std::size_t i = first; i-- > 0 && first - i <= 4;) {
    const std::string& w = tokens[i].word;
    if (tokens[i + 1].break_before) break;
    if (const std::string n = NumberValue(w); !n.empty()) {
      count = std::stoul(n);
    } else if (w == "all" || w == "both" || w == "each" || w == "every" ||
               w == "any" || w == "either") {
      quantifier = w;
    } else if (w != "the" && w != "of") {
      break;
    }
  }
  if (quantifier == "both" || quantifier == "either") count = 2;
  if (count != 0 && count != landmarks) return std::nullopt;
  if (quantifier.empty() && !plural) return std::nullopt;
  return Collective{quantifier == "any" || quantifier == "either"};
}

}  // namespace

Result<std::vector<Grounding>> GroundMentions(
    std::string_view text, std::span<const Token> command_tokens,
    std::span<const Landmark> landmarks, const GroundingOptions& options) {
  const std::vector<Token> unbroken =
      WithNamesUnbroken(command_tokens, landmarks);
  const std::span<const Token> tokens = unbroken;
  const Matcher matcher(text, tokens, landmarks);
  const std::size_t n = tokens.size();

  // Every span's landmarks with their scores.
  struct SpanScores {
    std::size_t first, end;
    std::vector<std::pair<double, std::size_t>> scores;  // best first
    std::vector<Matcher::Score> details;                 // same order
  };
  std::vector<SpanScores> spans;
  // "at a later step", "in a row", "a single visit": the article, not a
  // proposition `a` ("visit a later" is one).
  static const std::unordered_set<std::string> kUnit =
      WordSet("step state point time moment instant row");
  static const std::unordered_set<std::string> kAdjective =
      WordSet("later certain future subsequent single given");
  static const std::unordered_set<std::string> kClauseEnd =
      WordSet("and or then but");
  const auto article = [&](std::size_t k) {
    if (tokens[k].word != "a" || tokens[k].capitalised || k + 1 >= n) {
      return false;
    }
    if (kUnit.count(tokens[k + 1].word) > 0) return true;
    return kAdjective.count(tokens[k + 1].word) > 0 && k + 2 < n &&
           !tokens[k + 2].break_before &&
           kClauseEnd.count(tokens[k + 2].word) == 0;
  };
  for (std::size_t first = 0; first < n; ++first) {
    if (article(first)) continue;
    std::vector<std::size_t> touched;
    for (std::size_t l = 0; l < matcher.num_landmarks(); ++l) {
      if (matcher.Touches(first, l)) touched.push_back(l);
    }
    if (touched.empty()) continue;
    for (std::size_t end = first + 1;
         end <= n && end - first <= kMaxMentionWords; ++end) {
      if (end - 1 > first && tokens[end - 1].break_before) break;
      SpanScores s{first, end, {}, {}};
      std::vector<std::pair<Matcher::Score, std::size_t>> found;
      for (std::size_t l : touched) {
        // (The span may end on the second word of a joined pair: "takes
        // off" for takeoff.)
        if (!matcher.Touches(end - 1, l) &&
            !(end - 1 > first && matcher.JoinsNext(end - 2, l))) {
          continue;
        }
        Matcher::Score score = matcher.ScoreSpan(first, end, l);
        if (score.score > 0) found.push_back({score, l});
      }
      if (found.empty()) continue;
      std::stable_sort(found.begin(), found.end(),
                       [](const auto& x, const auto& y) {
                         return x.first.score > y.first.score;
                       });
      for (const auto& [score, l] : found) {
        s.scores.push_back({score.score, l});
        s.details.push_back(score);
      }
      spans.push_back(std::move(s));
    }
  }
  // Greedy: best score first, then the longer span, then the earlier.
  std::stable_sort(spans.begin(), spans.end(),
                   [](const SpanScores& x, const SpanScores& y) {
                     if (x.scores[0].first != y.scores[0].first) {
                       return x.scores[0].first > y.scores[0].first;
                     }
                     return x.end - x.first > y.end - y.first;
                   });
  std::vector<int> owner(n, -1);  // token -> index into `chosen`
  struct Chosen {
    std::size_t first, end, landmark;
    Matcher::Score score;
    std::size_t length;  // before taking in the rest of the name
    // Landmarks the mention matches about equally (best first), until a
    // neighbouring piece of one of their names decides; empty if none.
    std::vector<std::pair<double, std::size_t>> rivals{};
    bool definite{false};  // "the landmark": may refer back
    // A collective mention's landmarks ("both kitchens"), in id order.
    std::vector<std::size_t> group{};
    bool any{false};
  };
  std::vector<Chosen> chosen;
  // Whether an unambiguous mention ending by token `before` names `l`.
  auto named = [&](std::size_t l, std::size_t before) {
    return std::any_of(chosen.begin(), chosen.end(), [&](const Chosen& c) {
      return c.rivals.empty() && c.landmark == l && c.end <= before;
    });
  };
  for (const SpanScores& s : spans) {
    if (s.scores[0].first < kMinGroundingScore) break;
    bool free = true;
    for (std::size_t i = s.first; i < s.end && free; ++i) free = owner[i] < 0;
    if (!free) continue;
    if (options.strict) {
      // Rivals: every other landmark on the span, also without the
      // function words at its edges ("the room" may be room_a's "room").
      std::size_t core_first = s.first, core_end = s.end;
      while (core_first + 1 < core_end && IsFunction(tokens[core_first].word)) {
        ++core_first;
      }
      while (core_end - 1 > core_first &&
             IsFunction(tokens[core_end - 1].word)) {
        --core_end;
      }
      const double best = s.scores[0].first;
      std::vector<std::pair<double, std::size_t>> rivals{s.scores[0]};
      for (std::size_t l = 0; l < matcher.num_landmarks(); ++l) {
        if (l == s.scores[0].second) continue;
        const double score =
            std::max(matcher.ScoreSpan(s.first, s.end, l).score,
                     matcher.ScoreSpan(core_first, core_end, l).score);
        if (score >= kAmbiguityRatio * best) rivals.push_back({score, l});
      }
      // "every room", "all the rooms": a quantified category names no
      // one landmark.
      const bool quantified =
          core_first > 0 && core_end - core_first == 1 &&
          (tokens[core_first - 1].word == "every" ||
           tokens[core_first - 1].word == "each" ||
           tokens[core_first - 1].word == "all" ||
           tokens[core_first - 1].word == "any" ||
           (core_first > 1 && tokens[core_first - 1].word == "the" &&
            tokens[core_first - 2].word == "all"));
      if (rivals.size() > 1 && quantified) {
        // "every request ... granted" with "a request is made" and "the
        // request is granted": the quantified noun is the landmark no
        // other mention names.
        std::vector<std::pair<double, std::size_t>> unnamed;
        for (const auto& r : rivals) {
          if (!named(r.second, n)) unnamed.push_back(r);
        }
        if (unnamed.size() != 1 || unnamed.size() == rivals.size()) {
          if (unnamed.size() != rivals.size()) continue;  // listed apart
        } else {
          for (std::size_t i = s.first; i < s.end; ++i) {
            owner[i] = static_cast<int>(chosen.size());
          }
          const std::size_t l = unnamed.front().second;
          chosen.push_back({s.first, s.end, l,
                            matcher.ScoreSpan(s.first, s.end, l),
                            s.end - s.first});
          continue;
        }
      }
      // "visit both kitchens", "avoid all three rooms": every landmark the
      // mention matches about equally, none of them named on its own.
      if (rivals.size() > 1) {
        const bool listed =
            std::any_of(rivals.begin(), rivals.end(),
                        [&](const auto& r) { return named(r.second, n); });
        if (auto group =
                CollectiveAt(tokens, core_first, core_end, rivals.size());
            group && !listed) {
          for (std::size_t i = s.first; i < s.end; ++i) {
            owner[i] = static_cast<int>(chosen.size());
          }
          Chosen c{s.first, s.end, s.scores[0].second, s.details[0],
                   s.end - s.first};
          for (const auto& r : rivals) c.group.push_back(r.second);
          std::sort(c.group.begin(), c.group.end());
          c.any = group->any;
          chosen.push_back(std::move(c));
          continue;
        }
        if (quantified) continue;
      }
      // "go to landmark two, avoid b until you have been to the
      // landmark": a definite head noun may name the one landmark of its
      // kind mentioned before it (decided after the pieces are joined).
      const bool definite = core_first > 0 && core_end - core_first == 1 &&
                            (tokens[core_first - 1].word == "the" ||
                             tokens[core_first - 1].word == "that");
      if (rivals.size() > 1) {
        std::stable_sort(
            rivals.begin() + 1, rivals.end(),
            [](const auto& x, const auto& y) { return x.first > y.first; });
        for (std::size_t i = s.first; i < s.end; ++i) {
          owner[i] = static_cast<int>(chosen.size());
        }
        chosen.push_back({s.first, s.end, s.scores[0].second, s.details[0],
                          s.end - s.first, std::move(rivals), definite});
        continue;
      }
    }
    for (std::size_t i = s.first; i < s.end; ++i) {
      owner[i] = static_cast<int>(chosen.size());
    }
    chosen.push_back(
        {s.first, s.end, s.scores[0].second, s.details[0], s.end - s.first});
  }
  // A mention takes in the rest of its name: capitalised words around it
  // ("Ruth K. Marlow Theater"), a carrier noun and, after a partial name, a
  // place noun ("the green area").
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    Chosen& m = chosen[c];
    auto capital = [&](std::size_t i) {
      return tokens[i].capitalised && !tokens[i].sentence_start &&
             !IsFunction(tokens[i].word);
    };
    while (m.first > 0 && owner[m.first - 1] < 0 &&
           !tokens[m.first].break_before && capital(m.first - 1)) {
      owner[--m.first] = static_cast<int>(c);
    }
    // (And a signal's carrier: "the request signal", "the grant line".)
    static const std::unordered_set<std::string> kCarriers =
        WordSet("signal line flag bit wire pin");
    while (m.end < n && owner[m.end] < 0 && !tokens[m.end].break_before &&
           (capital(m.end) || kCarriers.count(tokens[m.end].word) > 0 ||
            (m.score.recall < 1.0 && !IsFunction(tokens[m.end].word) &&
             internal::LookUp(tokens[m.end].word).place))) {
      owner[m.end++] = static_cast<int>(c);
    }
  }
  if (options.strict) {
    // Words a speaker takes back ("fly to the library, actually scratch
    // that, go to the gym") name nothing to ground: up to the last
    // correction of their sentence.
    std::vector<std::string> words;
    for (const Token& t : tokens) words.push_back(t.word);
    std::size_t retracted = 0;
    for (std::size_t i = 1; i < n; ++i) {
      if (tokens[i].break_before &&
          internal::CorrectionMarkerAt(words, i) > 0) {
        retracted = i;
      }
    }
    // Landmark-like words no mention took.
    for (std::size_t i = 0; i < n; ++i) {
      if (owner[i] >= 0 || i < retracted) continue;
      const Token& t = tokens[i];
      const WordFacts f = FactsOf(t.word, t.possessive);
      const bool after_cue =
          i > 0 && !t.break_before && owner[i - 1] < 0 &&
          (tokens[i - 1].word == "the" || IsMotionCue(tokens[i - 1].word));
      const bool capital_name =
          t.capitalised && !f.function && t.word != "i" &&
          (!t.sentence_start ||
           (i + 1 < n && owner[i + 1] < 0 && !tokens[i + 1].break_before &&
            tokens[i + 1].capitalised && !IsFunction(tokens[i + 1].word)));
      if (!capital_name && !(after_cue && NameLike(t, f))) continue;
      std::size_t end = i + 1;
      while (end < n && owner[end] < 0 && !tokens[end].break_before &&
             !IsFunction(tokens[end].word) &&
             (tokens[end].capitalised ||
              NameLike(tokens[end], FactsOf(tokens[end].word, false)))) {
        ++end;
      }
      // A proper name right after a mention and "on" / "at" / "off" /
      // "along" is its address, part of the mention: "the construction
      // zone on Elm Street", "the gas station on Route 9".
      static const std::unordered_set<std::string> kAddress =
          WordSet("on at off along");
      if (capital_name && i >= 2 && !t.break_before &&
          !tokens[i - 1].break_before &&
          kAddress.count(tokens[i - 1].word) > 0 && owner[i - 2] >= 0) {
        const int c = owner[i - 2];
        while (end < n && owner[end] < 0 && !tokens[end].break_before &&
               FactsOf(tokens[end].word, false).number) {
          ++end;  // "Route 9"
        }
        for (std::size_t k = i - 1; k < end; ++k) owner[k] = c;
        chosen[static_cast<std::size_t>(c)].end = end;
        i = end - 1;
        continue;
      }
      // The object of a grounded verb is the verb's, no landmark: "the
      // sender keeps retransmitting the frame" for `retransmit`.
      if (!capital_name && i >= 2 && owner[i - 2] >= 0 &&
          tokens[i - 1].word == "the" && !tokens[i - 1].break_before &&
          !internal::LookUp(tokens[i - 2].word).verb_bases.empty() &&
          !internal::LookUp(tokens[i - 2].word).place) {
        i = end - 1;
        continue;
      }
      // The subject of a grounded predicate ("the door is locked" with a
      // proposition named "locked") names no landmark.
      static const std::unordered_set<std::string> kCopulas = WordSet(
          "is are was were be been will must can cannot should shall may "
          "might isnt arent wasnt werent wont");
      std::size_t verb = end;
      bool copula = false;
      while (verb < n && verb - end < 4 && owner[verb] < 0 &&
             !tokens[verb].break_before &&
             (kCopulas.count(tokens[verb].word) > 0 ||
              tokens[verb].word == "not" || tokens[verb].word == "never" ||
              tokens[verb].word == "always" || tokens[verb].word == "be")) {
        copula = copula || kCopulas.count(tokens[verb].word) > 0;
        ++verb;
      }
      // (So is the subject of a grounded verb: "the door opens" with a
      // proposition named "open".)
      // ("the door never opens": an adverb may stand between.)
      const bool grounded_verb =
          !copula && verb < n && owner[verb] >= 0 &&
          !internal::LookUp(tokens[verb].word).verb_bases.empty();
      if ((copula || grounded_verb) && verb < n && owner[verb] >= 0 &&
          !tokens[verb].break_before) {
        i = end - 1;
        continue;
      }
      const Span span = SpanOf(tokens, i, end);
      const std::string mention = TextOf(text, span);
      return MakeError(
          ErrorCode::kInvalidArgument, "translate.unmatched_landmark",
          Quote(mention) +
              " looks like a landmark but matches none of the command's "
              "landmarks; give it as a proposition or as one of a "
              "proposition's names",
          {Violation{"/text", "no landmark matches " + Quote(mention), span}});
    }
  }
  std::sort(chosen.begin(), chosen.end(),
            [](const Chosen& x, const Chosen& y) { return x.first < y.first; });
  // Two pieces of one landmark's name around a few words of grammar are
  // one mention when they match different words of it: "the door is never
  // open" for `door_open` ("room_a only after room_a" is two), "the message
  // will be received" for "the message is received" (the shared subject
  // alone matched "a message is sent" as well).
  // (Until no two join: "the kitchen door is closed" joins "door is
  // closed" first, then "kitchen".)
  for (std::size_t before = 0; before != chosen.size();) {
    before = chosen.size();
    std::vector<Chosen> merged;
    for (const Chosen& m : chosen) {
      if (!merged.empty() && m.first >= merged.back().end &&
          m.first - merged.back().end <= kMaxGrammarGap) {
        Chosen& last = merged.back();
        auto may_be = [](const Chosen& c, std::size_t l) {
          return c.landmark == l ||
                 std::any_of(c.rivals.begin(), c.rivals.end(),
                             [&](const auto& r) { return r.second == l; });
        };
        // The landmark both pieces may name; an ambiguous piece follows the
        // other. A whole name and a piece that together spell all of the
        // piece's name are it: "the brake is released" for `brake_released`
        // beside `brake` (not "every request will be granted" for "the
        // request is granted" beside "a request is made").
        std::size_t l = last.rivals.empty() ? last.landmark : m.landmark;
        // (A piece joined before spans grammar no alignment reads: its own
        // share.)
        auto share = [&](const Chosen& c, std::size_t landmark) {
          return c.landmark == landmark
                     ? c.score
                     : matcher.ScoreSpan(c.first, c.end, landmark);
        };
        const bool spelled_out =
            m.rivals.empty() && last.rivals.empty() &&
            last.score.recall > 0.999 &&
            matcher.Touches(last.end - 1, m.landmark) &&
            share(last, m.landmark).recall + share(m, m.landmark).recall >
                0.999;
        if (spelled_out) l = m.landmark;
        // (A partial piece that, with the next, spells all of the next
        // one's name is that name's: "an occlusion is detected" for
        // `occlusion_detected`, though "occlusion" alone leaned to
        // `occlusion_alarm`.)
        // (After an article only: "every request", "no process" are
        // decided by the quantifier rules.)
        const std::string& opener =
            last.first > 0 ? tokens[last.first - 1].word : tokens[0].word;
        const bool completes =
            !spelled_out && m.rivals.empty() && last.score.recall < 0.999 &&
            m.landmark != last.landmark &&
            (opener == "a" || opener == "an" || opener == "the") &&
            share(last, m.landmark).recall + share(m, m.landmark).recall >
                0.999;
        if (completes) l = m.landmark;
        // (Side by side, only a whole name that spells the next one out:
        // "the kitchen door is closed" for `kitchen_door_closed` beside
        // `kitchen`.)
        // (Or two pieces of one name side by side, in either order: "a
        // failed build" for `build_failed`.)
        const bool pieces = m.first == last.end && last.rivals.empty() &&
                            m.rivals.empty() && last.landmark == m.landmark &&
                            last.score.recall < 0.999 && m.score.recall < 0.999;
        bool grammar = (m.first > last.end || spelled_out || pieces) &&
                       (may_be(last, l) || spelled_out || completes) &&
                       may_be(m, l) &&
                       (last.rivals.empty() || m.rivals.empty()) &&
                       last.group.empty() && m.group.empty();
        // (Grammar, and at most one other word of the clause the name
        // spells: "the sensor reports an error" for `sensor_error`, "the
        // reset button has been pressed" for `reset_pressed`.)
        int other = 0;
        for (std::size_t i = last.end; i <= m.first && grammar; ++i) {
          const std::string& w = tokens[i].word;
          const bool joins =
              w == "and" || w == "or" || w == "then" || w == "but";
          if (i < m.first && !IsFunction(w)) ++other;
          grammar = !tokens[i].break_before && !joins && other <= 1 &&
                    (other == 0 || (m.first - last.end >= 2 &&
                                    last.rivals.empty() && m.rivals.empty()));
        }
        if (grammar &&
            matcher.Complementary(last.first, last.end, m.first, m.end, l)) {
          // Disjoint words of one name: their shares of it add up.
          const Matcher::Score a = share(last, l);
          const Matcher::Score b = share(m, l);
          last.landmark = l;
          last.rivals.clear();
          last.score.score = std::min(1.0, a.score + b.score);
          last.score.recall = std::min(1.0, a.recall + b.recall);
          last.end = m.end;
          last.length = last.end - last.first;  // the grammar costs nothing
          continue;
        }
      }
      merged.push_back(m);
    }
    chosen = std::move(merged);
  }
  // A grammar word that completes a mention's name right after a copula:
  // "the train is moving" for `train_moving` ("moving" is a command word,
  // no mention of its own; "never", "unless" or "the" complete nothing).
  static const std::unordered_set<std::string> kLinking = WordSet(
      "is are was were be been being has have had will gets get becomes "
      "become keeps stays remains must should shall can may might could "
      "would not never");
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    Chosen& m = chosen[c];
    // (Only a mention of every other word of its name: "process is at"
    // is not all of "process at l4".)
    if (!m.rivals.empty() || !m.group.empty() || m.score.recall <= 0.999) {
      continue;
    }
    const std::size_t limit = c + 1 < chosen.size() ? chosen[c + 1].first : n;
    for (std::size_t k = m.end;
         k < limit && k - m.end <= kMaxGrammarGap && !tokens[k].break_before &&
         IsFunction(tokens[k].word);
         ++k) {
      if (kLinking.count(tokens[k].word) > 0) continue;
      if (k > m.end && kLinking.count(tokens[k - 1].word) > 0 &&
          matcher.Complementary(m.first, m.end, k, k + 1, m.landmark)) {
        m.score = matcher.ScoreSpan(m.first, k + 1, m.landmark);
        m.end = k + 1;
        m.length = m.end - m.first;
      }
      break;
    }
  }
  // A noun that modifies the next mention's head ("the train doors are
  // never open", "the block signal has turned green") is that mention's
  // word, not a piece of another name it shares a word with: of a
  // landmark the command names more fully elsewhere ("a b c" lists three).
  auto elsewhere = [&](std::size_t c) {
    for (std::size_t o = 0; o < chosen.size(); ++o) {
      if (o != c && chosen[o].landmark == chosen[c].landmark &&
          chosen[o].end - chosen[o].first > 1) {
        return true;
      }
    }
    return false;
  };
  for (std::size_t c = 0; c + 1 < chosen.size(); ++c) {
    Chosen& modifier = chosen[c];
    Chosen& head = chosen[c + 1];
    if (modifier.end - modifier.first == 1 && head.first == modifier.end &&
        !tokens[head.first].break_before && modifier.rivals.empty() &&
        modifier.group.empty() && head.group.empty() &&
        modifier.landmark != head.landmark && head.score.recall > 0.999 &&
        !matcher.Touches(modifier.first, head.landmark) && elsewhere(c)) {
      head.first = modifier.first;
      chosen.erase(chosen.begin() + static_cast<std::ptrdiff_t>(c));
      --c;
    }
  }
  for (Chosen& m : chosen) {
    if (m.rivals.empty() || !m.definite) continue;
    std::vector<std::size_t> before;
    for (const auto& r : m.rivals) {
      if (named(r.second, m.first)) before.push_back(r.second);
    }
    if (before.size() != 1) continue;
    m.landmark = before.front();
    m.score = matcher.ScoreSpan(m.first, m.end, m.landmark);
    m.rivals.clear();
  }
  // A word every landmark of a coordinated subject shares is their common
  // predicate, no mention: "the pedestrian light and the car light are
  // never green" for `pedestrian_green` and `car_green`, "either the
  // primary or the backup server is active".
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const Chosen& m = chosen[c];
    if (m.rivals.empty() || !m.group.empty()) continue;
    std::set<std::size_t> wanted;
    for (const auto& r : m.rivals) wanted.insert(r.second);
    std::set<std::size_t> subjects;
    std::size_t gap_end = m.first;
    for (std::size_t k = c; k-- > 0;) {
      const Chosen& s = chosen[k];
      // (A few words between the subject and its predicate; between two
      // subjects a list word and at most one shared head noun.)
      int words = 0;
      bool joined = subjects.empty();
      for (std::size_t i = s.end; i < gap_end; ++i) {
        const std::string& w = tokens[i].word;
        joined = joined || w == "and" || w == "or" || w == "nor" || w == ",";
        if (!IsFunction(w) && w != "nor") ++words;
        if (tokens[i].break_before && w != ",") words = 99;
      }
      if (tokens[gap_end].break_before && gap_end != m.first) words = 99;
      const int limit = subjects.empty() ? 4 : 1;
      if (!s.rivals.empty() || !s.group.empty() || words > limit || !joined ||
          wanted.count(s.landmark) == 0 || subjects.count(s.landmark) > 0) {
        break;
      }
      subjects.insert(s.landmark);
      gap_end = s.first;
    }
    if (subjects != wanted) continue;
    for (std::size_t i = m.first; i < m.end; ++i) owner[i] = -1;
    chosen.erase(chosen.begin() + static_cast<std::ptrdiff_t>(c));
    --c;
  }
  // A mention still ambiguous: the one with the best score is the error.
  const Chosen* ambiguous = nullptr;
  for (const Chosen& m : chosen) {
    if (!m.rivals.empty() && (ambiguous == nullptr ||
                              m.rivals[0].first > ambiguous->rivals[0].first)) {
      ambiguous = &m;
    }
  }
  if (ambiguous != nullptr) {
    return Unexpected(
        Ambiguous(text, SpanOf(tokens, ambiguous->first, ambiguous->end),
                  ambiguous->rivals, landmarks));
  }
  std::vector<Grounding> out;
  for (const Chosen& m : chosen) {
    // Words taken in lower the precision part of the score.
    const auto precision = [&](std::size_t length) {
      return 0.5 +
             0.5 * std::min(1.0, m.score.matched / static_cast<double>(length));
    };
    const double score =
        m.score.score * precision(m.end - m.first) / precision(m.length);
    const std::string mention = TextOf(text, SpanOf(tokens, m.first, m.end));
    if (!m.group.empty()) {
      for (std::size_t l : m.group) {
        const double s = matcher.ScoreSpan(m.first, m.end, l).score;
        out.push_back({mention, landmarks[l].id, Rounded(std::min(s, 1.0)),
                       m.first, m.end, m.any});
      }
      continue;
    }
    out.push_back({mention, landmarks[m.landmark].id,
                   Rounded(std::min(score, 1.0)), m.first, m.end});
  }
  return out;
}

}  // namespace selp::translate
