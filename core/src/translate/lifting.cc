#include "selp/translate/lifting.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "lexicon.h"

namespace selp::translate {
namespace {

std::vector<std::string> SplitSpaces(std::string_view phrase) {
  std::vector<std::string> words;
  std::istringstream in{std::string(phrase)};
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::string JoinWords(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    out += w;
  }
  return out;
}

// A name as the grounder reads it ("&" is "and").
std::string PhraseOf(std::string_view text) {
  std::vector<std::string> words;
  for (Token& t : Tokenize(text)) words.push_back(std::move(t.word));
  return JoinWords(words);
}

bool IsArticle(const std::string& w) {
  return w == "the" || w == "a" || w == "an";
}

bool IsCopula(const std::string& w) {
  static const std::set<std::string, std::less<>> kWords{
      "is", "are",  "was",   "were",  "be",    "been",
      "am", "isnt", "arent", "wasnt", "werent"};
  return kWords.count(w) > 0;
}

// An inflected verb that is no plural noun: "pressed", "rang", "sent" are
// verbs, "rooms" is a plural before it is a verb.
bool Inflected(const std::string& w) {
  const internal::WordSense sense = internal::LookUp(w);
  return !sense.verb_bases.empty() && sense.bases.empty();
}

// The words a mention that is a whole clause ("the door is open", "the
// alarm goes off", "a user can print") lifts to: the placeholder stated as
// true, keeping the clause's own negation and adverbs ("the door is never
// open" -> "a is never true"), so the reader reads a property of states, not
// a place to visit. Empty when the mention is no clause: no subject followed
// by a copula, an auxiliary or (after an article or pronoun) an inflected
// verb.
std::vector<std::string> ClauseWords(std::span<const Token> tokens,
                                     const Grounding& g,
                                     const std::string& placeholder) {
  // ("the gear need never be extended", "data may only be written")
  static const std::set<std::string, std::less<>> kKept{
      "not",   "never", "no",   "always", "eventually", "ever",
      "still", "also",  "need", "needs",  "neednt",     "only"};
  static const std::set<std::string, std::less<>> kAuxiliaries{
      "can",      "cannot",  "cant",  "will", "wont",   "would",  "wouldnt",
      "could",    "couldnt", "might", "must", "mustnt", "shall",  "should",
      "shouldnt", "may",     "do",    "dont", "does",   "doesnt", "did",
      "didnt",    "has",     "hasnt", "have", "havent", "had",    "hadnt"};
  static const std::set<std::string, std::less<>> kObjectOpeners{
      "a",     "an", "the",  "off", "on",   "up",   "down", "out", "above",
      "below", "to", "into", "for", "from", "with", "by",   "at",  "over"};
  static const std::set<std::string, std::less<>> kPronouns{
      "it", "we", "i", "he", "she", "they", "you"};
  auto word = [&](std::size_t i) -> const std::string& {
    return tokens[i].word;
  };
  // "the door stays closed", "the valve must remain closed": the value
  // kept ("a stays true"; "Extended Stay America" is a name).
  auto holds = [&](std::size_t i) {
    return word(i) == "stays" || word(i) == "remains" ||
           ((word(i) == "stay" || word(i) == "remain") && i > g.first &&
            kAuxiliaries.count(word(i - 1)) > 0);
  };
  auto content = [&](std::size_t i) {
    return !IsCopula(word(i)) && !IsArticle(word(i)) &&
           kKept.count(word(i)) == 0 && kAuxiliaries.count(word(i)) == 0;
  };
  const bool determined = IsArticle(word(g.first)) ||
                          kPronouns.count(word(g.first)) > 0 ||
                          (g.first > 0 && IsArticle(word(g.first - 1)));
  std::size_t predicate = g.end;
  for (std::size_t i = g.first + 1; i < g.end && predicate == g.end; ++i) {
    // (An adverb may stand between: "the system eventually shuts down".)
    std::size_t s = i - 1;
    while (s > g.first && kKept.count(word(s)) > 0) --s;
    const bool subject = content(s) || kPronouns.count(word(s)) > 0;
    if (!subject) continue;
    if (((IsCopula(word(i)) || holds(i)) && i + 1 < g.end &&
         content(g.end - 1)) ||
        (kAuxiliaries.count(word(i)) > 0 && i + 1 < g.end) ||
        (determined && !word(i).ends_with("ing") &&
         (Inflected(word(i)) ||
          // "makes a request", "goes off": a verb before its object
          (i + 1 < g.end && !internal::LookUp(word(i)).verb_bases.empty() &&
           kObjectOpeners.count(word(i + 1)) > 0)))) {
      predicate = s + 1;
    }
  }
  if (predicate == g.end) return {};
  // A requirement's "shall" stays ("the reactor shall be tripped" -> "b
  // shall be true"): it makes a condition a standing rule.
  const bool shall =
      std::any_of(tokens.begin() + static_cast<std::ptrdiff_t>(predicate),
                  tokens.begin() + static_cast<std::ptrdiff_t>(g.end),
                  [](const Token& t) { return t.word == "shall"; });
  std::vector<std::string> out{placeholder, "is"};
  if (shall) out = {placeholder, "shall", "be"};
  for (std::size_t i = predicate; i < g.end; ++i) {
    if (!holds(i)) continue;
    // ("the valve shall stay closed": "b shall stay true".)
    out = shall ? std::vector<std::string>{placeholder, "shall", "stay"}
                : std::vector<std::string>{placeholder, "stays"};
    break;
  }
  for (std::size_t i = predicate; i < g.end; ++i) {
    const std::string& w = word(i);
    if (w.ends_with("nt") && (IsCopula(w) || kAuxiliaries.count(w) > 0)) {
      out.emplace_back("not");
    }
    if (w == "cannot") out.emplace_back("not");
    if (kKept.count(w) > 0) out.push_back(w);
  }
  out.emplace_back("true");
  return out;
}

// "the door is closed", "the door opens" with propositions named "closed",
// "open": a subject no mention names before a predicate that is one.
struct Subject {
  std::size_t first;  // its article
  std::size_t chain;  // the copula and auxiliaries after it ("is never")
  bool copula;        // whether the chain has one: "is closed", not "opens"
};
std::optional<Subject> SubjectOfPredicate(std::span<const Token> tokens,
                                          std::size_t at, std::size_t after) {
  static const std::set<std::string, std::less<>> kChain{
      "will",  "would", "must",   "should", "shall", "can",   "may",
      "might", "not",   "never",  "always", "now",   "again", "eventually",
      "also",  "still", "cannot", "wont",   "be",    "been",  "being"};
  std::size_t k = at;
  bool copula = false;
  while (k > after && at - k < 5 &&
         (IsCopula(tokens[k - 1].word) || kChain.count(tokens[k - 1].word))) {
    copula = copula || IsCopula(tokens[k - 1].word) ||
             tokens[k - 1].word == "be" || tokens[k - 1].word == "been";
    --k;
  }
  // (A verb after a singular subject: "the door opens", "the alarm
  // sounds"; "opens" is also a plural noun.)
  // (An adverb may stand between: "the machine never dispenses a drink".)
  static const std::set<std::string, std::less<>> kAdverbs{
      "never", "always", "eventually", "also", "still", "now", "again"};
  const bool adverbs_only =
      std::all_of(tokens.begin() + static_cast<std::ptrdiff_t>(k),
                  tokens.begin() + static_cast<std::ptrdiff_t>(at),
                  [](const Token& t) { return kAdverbs.count(t.word) > 0; });
  const bool verb = !copula && adverbs_only && k > after + 1 &&
                    !internal::LookUp(tokens[at].word).verb_bases.empty() &&
                    internal::LookUp(tokens[k - 1].word).bases.empty() &&
                    !IsArticle(tokens[k - 1].word);
  if (!copula && !verb) return std::nullopt;
  // One or two words of a noun phrase after its article.
  for (std::size_t nouns = 1; nouns <= 2 && k >= after + nouns + 1; ++nouns) {
    const std::size_t article = k - nouns - 1;
    if (!IsArticle(tokens[article].word)) continue;
    bool plain = true;
    for (std::size_t i = article + 1; i <= at && plain; ++i) {
      plain = !tokens[i].break_before;
    }
    for (std::size_t i = article + 1; i < k && plain; ++i) {
      plain = !IsArticle(tokens[i].word) && !IsCopula(tokens[i].word);
    }
    // A subject opens its clause ("after the door opens", "from the moment
    // a transaction commits"); "go to the blue rooms" has an object.
    static const std::set<std::string, std::less<>> kOpening{
        "after",  "when",    "whenever", "if",     "while",   "until",
        "unless", "once",    "before",   "and",    "but",     "or",
        "that",   "then",    "as",       "since",  "because", "so",
        "till",   "whereas", "moment",   "instant"};
    const bool opens = article == 0 || tokens[article].break_before ||
                       kOpening.count(tokens[article - 1].word) > 0;
    if (plain && opens) return Subject{article, k, copula};
  }
  return std::nullopt;
}

// Whether a "(" opens right before token `t` (spaces between).
bool OpensParenthesis(std::string_view text, const Token& t) {
  std::size_t at = t.span.begin;
  while (at > 0 && text[at - 1] == ' ') --at;
  return at > 0 && text[at - 1] == '(';
}

// "... shall be tripped (i.e., shut down) on the next cycle": an aside in
// parentheses that restates ("i.e.", "e.g.", "that is", "namely") is no
// part of the command.
std::vector<Token> WithoutAsides(std::string_view text,
                                 std::vector<Token> tokens) {
  auto opens = [&](std::size_t k) { return OpensParenthesis(text, tokens[k]); };
  auto word = [&](std::size_t k) -> std::string_view {
    return k < tokens.size() ? std::string_view(tokens[k].word) : "";
  };
  std::vector<Token> out;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const bool aside = opens(k) && ((word(k) == "i" && word(k + 1) == "e") ||
                                    (word(k) == "e" && word(k + 1) == "g") ||
                                    word(k) == "ie" || word(k) == "eg" ||
                                    word(k) == "namely" ||
                                    (word(k) == "that" && word(k + 1) == "is"));
    if (!aside) {
      out.push_back(std::move(tokens[k]));
      continue;
    }
    const std::size_t close = text.find(')', tokens[k].span.begin);
    if (close == std::string_view::npos) {
      out.push_back(std::move(tokens[k]));
      continue;
    }
    while (k + 1 < tokens.size() && tokens[k + 1].span.begin < close) ++k;
    // (The parenthesis breaks nothing once its aside is gone.)
    if (k + 1 < tokens.size()) {
      const std::string_view gap =
          text.substr(close + 1, tokens[k + 1].span.begin - close - 1);
      if (gap.find_first_of(",;:.!?") == std::string_view::npos) {
        tokens[k + 1].break_before = false;
      }
    }
  }
  return out;
}

// "... or it produces output infinitely often (halt, output)": a list of
// the propositions' ids in parentheses is a legend, no part of the command.
std::vector<Token> WithoutLegend(std::string_view text,
                                 std::vector<Token> tokens,
                                 std::span<const Landmark> landmarks) {
  std::set<std::string, std::less<>> ids;
  for (const Landmark& l : landmarks) ids.insert(l.id);
  std::vector<std::string> words;
  for (const Token& t : tokens) words.push_back(t.word);
  std::vector<Token> out;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const std::size_t close = OpensParenthesis(text, tokens[k])
                                  ? text.find(')', tokens[k].span.begin)
                                  : std::string_view::npos;
    std::size_t end = k;
    int named = 0;
    while (close != std::string_view::npos && end < tokens.size() &&
           tokens[end].span.begin < close &&
           (ids.count(tokens[end].word) > 0 || tokens[end].word == "and")) {
      named += ids.count(tokens[end].word) > 0 ? 1 : 0;
      ++end;
    }
    // (Each id named outside it too: "(cs1, cs2, cs3)" may be the only
    // mention.)
    auto named_outside = [&](const std::string& id) {
      for (std::size_t o = 0; o < words.size(); ++o) {
        if ((o < k || o >= end) && words[o].starts_with(id)) return true;
      }
      return false;
    };
    bool legend = close != std::string_view::npos && named >= 2 &&
                  (end == tokens.size() || tokens[end].span.begin > close);
    for (std::size_t i = k; legend && i < end; ++i) {
      legend = tokens[i].word == "and" || named_outside(tokens[i].word);
    }
    if (!legend) {
      out.push_back(std::move(tokens[k]));
      continue;
    }
    k = end - 1;
  }
  return out;
}

// "REQ-12: the pump shall …", "Lab note, property P3: …": a short label
// before the command's first colon names the requirement, no landmark.
std::vector<Token> WithoutLabel(std::string_view text,
                                std::vector<Token> tokens) {
  constexpr std::size_t kMaxLabelWords = 5;
  for (std::size_t k = 0; k < tokens.size() && k < kMaxLabelWords; ++k) {
    if (tokens[k].sentence_start && k > 0) break;
    const std::size_t after = text.find_first_not_of(' ', tokens[k].span.end);
    if (after == std::string_view::npos || text[after] != ':') continue;
    if (k + 1 >= tokens.size()) break;
    tokens.erase(tokens.begin(),
                 tokens.begin() + static_cast<std::ptrdiff_t>(k) + 1);
    tokens.front().sentence_start = true;
    tokens.front().break_before = false;
    break;
  }
  return tokens;
}

// "the door is closed" with a proposition named "door open", "the autopilot
// is disengaged" for "autopilot engaged": a word no name has whose antonym
// (WordNet's, the word without its "dis-", "un-", "in-", "non-", or a
// negative pronoun's positive one) a name has is that word, denied.
std::vector<Token> WithAntonymsDenied(std::vector<Token> tokens,
                                      std::span<const Landmark> landmarks) {
  static constexpr std::string_view kAdjectiveEndings[] = {
      "ed", "ive", "able", "ible", "ent", "ant", "al", "ful", "ing"};
  std::set<std::string, std::less<>> named;
  for (const Landmark& l : landmarks) {
    for (const std::string& phrase : l.phrases) {
      for (std::string& w : SplitSpaces(phrase)) named.insert(std::move(w));
    }
  }
  std::vector<Token> out;
  for (Token& t : tokens) {
    std::string antonym;
    const internal::WordSense sense =
        t.word.size() >= 4 && named.count(t.word) == 0
            ? internal::LookUp(t.word)
            : internal::WordSense{};
    for (const std::string& a : sense.antonyms) {
      if (named.count(a) > 0) antonym = a;
    }
    // (A negative pronoun denies its positive one: "when nobody is home"
    // for "someone home".)
    static const std::map<std::string, std::vector<std::string>, std::less<>>
        kNegativePronouns = {
            {"nobody", {"somebody", "someone", "anybody", "anyone"}},
            {"noone", {"somebody", "someone", "anybody", "anyone"}},
            {"nothing", {"something", "anything"}},
            {"nowhere", {"somewhere", "anywhere"}}};
    if (auto it = kNegativePronouns.find(t.word);
        it != kNegativePronouns.end()) {
      for (const std::string& p : it->second) {
        if (named.count(p) > 0) antonym = p;
      }
    }
    // (A prefixed adjective or participle: "inside" is no "not side".)
    const bool known = sense.known || !sense.verb_bases.empty();
    const bool adjective =
        std::any_of(std::begin(kAdjectiveEndings), std::end(kAdjectiveEndings),
                    [&](std::string_view e) { return t.word.ends_with(e); });
    for (std::string_view prefix : {"dis", "un", "in", "non"}) {
      const std::string rest =
          t.word.substr(std::min(t.word.size(), prefix.size()));
      if (antonym.empty() && known && adjective && t.word.starts_with(prefix) &&
          rest.size() >= 4 && named.count(rest) > 0) {
        antonym = rest;
      }
    }
    if (antonym.empty()) {
      out.push_back(std::move(t));
      continue;
    }
    Token denial = t;
    denial.word = "not";
    t.word = antonym;
    t.break_before = t.sentence_start = false;
    t.capitalised = t.all_caps = false;
    out.push_back(std::move(denial));
    out.push_back(std::move(t));
  }
  return out;
}

Result<LiftedCommand> LiftWith(std::string_view text,
                               std::span<const Landmark> landmarks,
                               const GroundingOptions& options) {
  const std::vector<Token> tokens = WithAntonymsDenied(
      WithoutLegend(text,
                    WithoutAsides(text, WithoutLabel(text, Tokenize(text))),
                    landmarks),
      landmarks);
  auto groundings = GroundMentions(text, tokens, landmarks, options);
  if (!groundings) return Unexpected(groundings.error());
  LiftedCommand lifted;
  std::map<std::string, std::string> placeholder_of;
  std::vector<std::string> out;
  std::vector<std::size_t> placeholder_at;  // where `out` has a placeholder
  std::size_t next = 0;
  // Punctuation between words stays as a comma on the word before it, a
  // colon as a colon, a full stop as a stop: the reader splits clauses at
  // commas ("whenever a, b ..."; "go to a, then b") and statements at stops
  // ("go to a. avoid b").
  auto mark_break = [&](std::size_t k) {
    if (!tokens[k].break_before || out.empty()) return;
    const char mark = tokens[k].sentence_start ? '.'
                      : tokens[k].colon_before ? ':'
                                               : ',';
    if (out.back().back() == ',' || out.back().back() == '.' ||
        out.back().back() == ':') {
      if (mark == '.') out.back().back() = '.';
    } else {
      out.back() += mark;
    }
  };
  // A misspelt keyword outside the mentions in its spelling.
  auto spelled = [&](std::size_t k) {
    std::string keyword = internal::KeywordSpelling(tokens[k]);
    return keyword.empty() ? tokens[k].word : keyword;
  };
  auto push = [&](std::size_t k, std::string word) {
    mark_break(k);
    out.push_back(std::move(word));
  };
  auto placeholder = [&](const std::string& prop) {
    auto it = placeholder_of.find(prop);
    if (it == placeholder_of.end()) {
      std::string name = PlaceholderName(lifted.mapping.size());
      it = placeholder_of.emplace(prop, name).first;
      lifted.mapping.emplace_back(name, prop);
    }
    return it->second;
  };
  const std::vector<Grounding>& all = *groundings;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Grounding& g = all[i];
    for (; next < g.first; ++next) push(next, spelled(next));
    // An article right before the mention (not a placeholder "a").
    const std::size_t previous_end =
        lifted.groundings.empty() ? 0 : lifted.groundings.back().end;
    std::size_t from = g.first;
    if (g.first > 0 && IsArticle(tokens[g.first - 1].word) &&
        previous_end < g.first) {
      out.pop_back();
      --from;
    }
    mark_break(g.first);
    // A collective mention lists its landmarks: "visit both kitchens" ->
    // "visit both a and b", "enter any kitchen" -> "enter a or b".
    std::size_t group_end = i + 1;
    while (group_end < all.size() && all[group_end].first == g.first) {
      ++group_end;
    }
    if (group_end > i + 1) {
      static const std::set<std::string, std::less<>> kQuantifier = {
          "all",   "each", "every", "any", "the",   "of",   "two",
          "three", "four", "five",  "six", "seven", "eight"};
      while (from > previous_end && !out.empty() &&
             kQuantifier.count(tokens[from - 1].word) > 0 &&
             out.back() == tokens[from - 1].word) {
        out.pop_back();
        --from;
      }
      for (std::size_t k = i; k < group_end; ++k) {
        if (k > i) out.emplace_back(g.any ? "or" : "and");
        placeholder_at.push_back(out.size());
        out.push_back(placeholder(all[k].prop));
        lifted.groundings.push_back(all[k]);
      }
      next = g.end;
      i = group_end - 1;
      continue;
    }
    const std::string name = placeholder(g.prop);
    // "A requested floor will be served", "A disabled port stays disabled
    // until …": a participle naming its subject's state opens a rule for
    // every such subject ("whenever a holds, b …").
    const bool opening =
        from < g.first &&
        (tokens[from].word == "a" || tokens[from].word == "an") &&
        (from == 0 || tokens[from].sentence_start);
    if (opening && g.end == g.first + 1 &&
        tokens[g.first].word.ends_with("ed") && i + 1 < all.size() &&
        all[i + 1].first == g.end) {
      out.emplace_back("whenever");
      placeholder_at.push_back(out.size());
      out.push_back(name);
      out.emplace_back("holds,");
      next = g.end;
      lifted.groundings.push_back(g);
      continue;
    }
    std::vector<std::string> clause = ClauseWords(tokens, g, name);
    // "the door is closed" -> "b is true", "the door opens" -> "a holds".
    if (const auto subject = SubjectOfPredicate(tokens, g.first, previous_end);
        clause.empty() && subject &&
        (g.end - g.first <= 2 || !subject->copula)) {
      out.resize(out.size() - (g.first - subject->first));
      clause.push_back(name);
      for (std::size_t k = subject->chain; k < g.first; ++k) {
        clause.push_back(tokens[k].word);
      }
      clause.emplace_back(subject->copula ? "true" : "holds");
    }
    placeholder_at.push_back(out.size());
    if (clause.empty()) clause.push_back(name);
    out.insert(out.end(), clause.begin(), clause.end());
    next = g.end;
    lifted.groundings.push_back(g);
  }
  for (; next < tokens.size(); ++next) push(next, spelled(next));
  // A word spelled like a placeholder is not one: the article in "three
  // steps in a row" would read as the landmark lifted to "a".
  std::set<std::string, std::less<>> mentions;
  for (const auto& [placeholder, id] : lifted.mapping) {
    mentions.insert(placeholder);
  }
  std::size_t g = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    std::string word = out[k];
    std::string mark;
    if (!word.empty() && (word.back() == ',' || word.back() == '.')) {
      mark = word.substr(word.size() - 1);
      word.pop_back();
    }
    if (mentions.count(word) == 0) continue;
    if (g < placeholder_at.size() && placeholder_at[g] == k) {
      ++g;
      continue;
    }
    out[k] = (word == "a" ? "an" : "letter_" + word) + mark;
  }
  lifted.text = JoinWords(out);
  return lifted;
}

}  // namespace

std::vector<std::string> NormalizeWords(std::string_view text) {
  std::string cleaned;
  cleaned.reserve(text.size());
  for (char c : text) {
    auto u = static_cast<unsigned char>(c);
    if (c == '\'') continue;
    if (std::isalnum(u) != 0) {
      cleaned += static_cast<char>(std::tolower(u));
    } else if (u >= 0x80) {
      cleaned += c;  // keep UTF-8 bytes inside words
    } else {
      cleaned += ' ';
    }
  }
  return SplitSpaces(cleaned);
}

std::vector<std::string> LiftedCommand::placeholders() const {
  std::vector<std::string> out;
  out.reserve(mapping.size());
  for (const auto& [placeholder, id] : mapping) out.push_back(placeholder);
  return out;
}

std::string PlaceholderName(std::size_t i) {
  static constexpr std::string_view kLetters = "abcdhjklmnopqrstuvwxyz";
  if (i < kLetters.size()) return std::string(1, kLetters[i]);
  // (Appended: GCC 12 warns falsely, -Wrestrict, on an inlined "p" + s.)
  std::string out = "p";
  out += std::to_string(i);
  return out;
}

Landmark MakeLandmark(const std::string& id,
                      std::span<const std::string> names) {
  Landmark l{id, {PhraseOf(id)}};
  for (const std::string& name : names) {
    std::string phrase = PhraseOf(name);
    if (!phrase.empty() && std::find(l.phrases.begin(), l.phrases.end(),
                                     phrase) == l.phrases.end()) {
      l.phrases.push_back(std::move(phrase));
    }
  }
  return l;
}

std::vector<Landmark> LandmarksFromProps(std::span<const std::string> props) {
  std::vector<Landmark> out;
  for (const std::string& p : props) out.push_back(MakeLandmark(p));
  return out;
}

std::vector<Landmark> LandmarksFromEnvironment(const domain::Environment& env) {
  std::vector<Landmark> out;
  auto add = [&](const std::string& id, const std::vector<std::string>& aliases,
                 const std::vector<std::string>& names) {
    std::vector<std::string> all = aliases;
    all.insert(all.end(), names.begin(), names.end());
    out.push_back(MakeLandmark(id, all));
  };
  for (const domain::Room& r : env.rooms) add(r.id, r.aliases, r.names);
  std::map<std::string, int> colour_count;
  for (const domain::Block& b : env.blocks) {
    if (!b.color.empty()) ++colour_count[PhraseOf(b.color)];
  }
  for (const domain::Block& b : env.blocks) {
    add(b.id, b.aliases, b.names);
    std::string colour = PhraseOf(b.color);
    if (!colour.empty() && colour_count[colour] == 1) {
      out.back().phrases.push_back(colour + " block");
      out.back().phrases.push_back(colour + " cube");
    }
  }
  for (const domain::Box& b : env.boxes) add(b.id, b.aliases, b.names);
  for (const domain::Entity& e : env.entities) add(e.id, e.aliases, e.names);
  return out;
}

Result<LiftedCommand> LiftGrounded(std::string_view text,
                                   std::span<const Landmark> landmarks) {
  return LiftWith(text, landmarks, {.strict = true});
}

LiftedCommand Lift(std::string_view text, std::span<const Landmark> landmarks) {
  // The lenient grounder has no error to return.
  return *LiftWith(text, landmarks, {.strict = false});
}

ltl::Formula Ground(
    ltl::FormulaFactory& factory, ltl::Formula lifted,
    std::span<const std::pair<std::string, std::string>> mapping) {
  if (lifted.op() == ltl::Op::kAtom) {
    for (const auto& [placeholder, id] : mapping) {
      if (placeholder == lifted.name()) return factory.Atom(id);
    }
    return lifted;
  }
  if (lifted.num_children() == 0) return lifted;
  std::vector<ltl::Formula> children;
  children.reserve(lifted.num_children());
  for (ltl::Formula c : lifted.children()) {
    children.push_back(Ground(factory, c, mapping));
  }
  return factory.Make(lifted.op(), std::move(children));
}

}  // namespace selp::translate
