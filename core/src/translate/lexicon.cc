#include "lexicon.h"

#include <wn.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <unordered_map>

namespace selp::translate::internal {
namespace {

// Senses of a word that count for synonymy: WordNet lists senses by
// frequency, and the rare ones join unrelated words ("down" is a sense of
// "blue").
constexpr int kSynonymSenses = 2;
// How far up the first noun sense the place test climbs.
constexpr int kPlaceDepth = 12;
// Bounds the cache against commands full of distinct made-up words.
constexpr std::size_t kMaxCached = 200000;

struct Lexicon {
  std::mutex mutex;
  bool available{false};
  std::vector<long> place_roots;
  std::unordered_map<std::string, WordSense> cache;

  Lexicon() {
    available = wninit() == 0;
    if (!available) return;
    for (const char* root : {"location", "structure", "facility"}) {
      std::vector<long> first = Senses(root, NOUN, 1);
      place_roots.insert(place_roots.end(), first.begin(), first.end());
    }
  }

  // The synset offsets of the first `n` senses of `word` as `pos`.
  static std::vector<long> Senses(const std::string& word, int pos, int n) {
    std::string buffer = word;
    std::vector<long> out;
    if (IndexPtr index = index_lookup(buffer.data(), pos)) {
      for (int i = 0; i < index->off_cnt && i < n; ++i) {
        out.push_back(static_cast<long>(index->offset[i]));
      }
      free_index(index);
    }
    return out;
  }

  // The words a synset's pointers of `type` (to `to_pos`, or any part of
  // speech when -1) lead to, from the source words `from` accepts (a
  // 1-based word number; 0 for the whole synset).
  template <class From>
  static std::vector<std::string> Pointed(int pos, long offset, int type,
                                          int to_pos, From from) {
    std::vector<std::string> out;
    std::string empty;
    SynsetPtr synset = read_synset(pos, offset, empty.data());
    if (synset == nullptr) return out;
    for (int i = 0; i < synset->ptrcount; ++i) {
      if (synset->ptrtyp[i] != type ||
          (to_pos >= 0 && synset->ppos[i] != to_pos) ||
          !from(synset, synset->pfrm[i]) || synset->pto[i] <= 0) {
        continue;
      }
      SynsetPtr other =
          read_synset(synset->ppos[i], synset->ptroff[i], empty.data());
      if (other == nullptr) continue;
      if (synset->pto[i] <= other->wcount) {
        out.emplace_back(other->words[synset->pto[i] - 1]);
      }
      free_synset(other);
    }
    free_synset(synset);
    return out;
  }

  // The verbs a noun synset's `word` is derived from (or gives). The
  // pointer's source word is `word` or a spelling of it ("acknowledgement"
  // and WordNet's "acknowledgment").
  static std::vector<std::string> DerivedVerbs(long offset,
                                               const std::string& word) {
    return Pointed(
        NOUN, offset, DERIVATION, VERB, [&](SynsetPtr synset, int from) {
          if (from <= 0 || from > synset->wcount) return from == 0;
          const std::string w = synset->words[from - 1];
          const std::size_t d = w.size() > word.size() ? w.size() - word.size()
                                                       : word.size() - w.size();
          return w == word ||
                 (d <= 1 && w.size() >= 6 && w.compare(0, 6, word, 0, 6) == 0);
        });
  }

  // The direct antonyms of `word` in an adjective synset.
  static std::vector<std::string> Antonyms(long offset,
                                           const std::string& word) {
    return Pointed(ADJ, offset, ANTPTR, -1, [&](SynsetPtr synset, int from) {
      return from > 0 && from <= synset->wcount &&
             word == synset->words[from - 1];
    });
  }

  // The hypernyms (and instance hypernyms) of a noun synset.
  static std::vector<long> Parents(long offset) {
    std::vector<long> out;
    std::string empty;
    SynsetPtr synset = read_synset(NOUN, offset, empty.data());
    if (synset == nullptr) return out;
    for (int i = 0; i < synset->ptrcount; ++i) {
      const int type = synset->ptrtyp[i];
      if ((type == HYPERPTR || type == INSTANCE) && synset->ppos[i] == NOUN) {
        out.push_back(synset->ptroff[i]);
      }
    }
    free_synset(synset);
    return out;
  }

  WordSense Compute(const std::string& word) {
    WordSense sense;
    if (!available || word.empty() || word.size() > 64) return sense;
    std::string buffer = word;
    for (char* base = morphstr(buffer.data(), NOUN); base != nullptr;
         base = morphstr(nullptr, NOUN)) {
      if (word != base) sense.bases.emplace_back(base);
    }
    std::vector<long> nouns = Senses(word, NOUN, kSynonymSenses);
    std::string noun = word;
    if (nouns.empty() && !sense.bases.empty()) {
      noun = sense.bases.front();
      nouns = Senses(noun, NOUN, kSynonymSenses);
    }
    // An agent or instrument ("receiver", "sender", "printer", "operator",
    // "employee") does what its verb names; it is no event of it.
    auto agent = [&](const std::string& v) {
      const std::string stem = v.ends_with('e') ? v.substr(0, v.size() - 1) : v;
      for (const char* suffix : {"er", "or", "ee"}) {
        if (noun == v + suffix || noun == stem + suffix) return true;
      }
      return false;
    };
    for (long n : nouns) {
      for (std::string& v : DerivedVerbs(n, noun)) {
        if (v != word && !agent(v) &&
            std::find(sense.derived_verbs.begin(), sense.derived_verbs.end(),
                      v) == sense.derived_verbs.end()) {
          sense.derived_verbs.push_back(std::move(v));
        }
      }
    }
    std::vector<long> adjectives = Senses(word, ADJ, kSynonymSenses);
    sense.synsets = nouns;
    for (long a : adjectives) {
      sense.synsets.push_back(-a);  // own namespace
      for (std::string& o : Antonyms(a, word)) {
        sense.antonyms.push_back(std::move(o));
      }
    }
    std::vector<std::string> verb_bases;
    for (char* base = morphstr(buffer.data(), VERB); base != nullptr;
         base = morphstr(nullptr, VERB)) {
      if (word != base) verb_bases.emplace_back(base);
    }
    // A doubled final consonant WordNet's exception lists miss:
    // "retransmitting", "omitted".
    for (const std::string suffix : {"ing", "ed"}) {
      if (!verb_bases.empty() || !word.ends_with(suffix)) continue;
      const std::string stem = word.substr(0, word.size() - suffix.size());
      if (stem.size() >= 4 && stem.back() == stem[stem.size() - 2] &&
          std::string_view("aeiouy").find(stem.back()) ==
              std::string_view::npos) {
        verb_bases.push_back(stem.substr(0, stem.size() - 1));
      }
    }
    for (const std::string& base : verb_bases) {
      if (!Senses(base, VERB, 1).empty()) sense.verb_bases.push_back(base);
    }
    sense.known = !nouns.empty() || !adjectives.empty() ||
                  !Senses(word, VERB, 1).empty() ||
                  !Senses(word, ADV, 1).empty();
    if (nouns.empty()) return sense;
    std::vector<long> level = Parents(nouns.front());
    sense.hypernyms = level;
    for (long p : level) {
      for (long q : Parents(p)) sense.hypernyms.push_back(q);
    }
    // Breadth-first up the first sense for the place test.
    std::vector<long> frontier{nouns.front()};
    for (int depth = 0; depth < kPlaceDepth && !frontier.empty(); ++depth) {
      std::vector<long> next;
      for (long s : frontier) {
        if (std::find(place_roots.begin(), place_roots.end(), s) !=
            place_roots.end()) {
          sense.place = true;
          return sense;
        }
        for (long p : Parents(s)) next.push_back(p);
      }
      frontier = std::move(next);
    }
    return sense;
  }
};

Lexicon& Instance() {
  static Lexicon lexicon;
  return lexicon;
}

}  // namespace

WordSense LookUp(const std::string& word) {
  Lexicon& lexicon = Instance();
  std::lock_guard lock(lexicon.mutex);
  auto it = lexicon.cache.find(word);
  if (it != lexicon.cache.end()) return it->second;
  if (lexicon.cache.size() >= kMaxCached) lexicon.cache.clear();
  return lexicon.cache.emplace(word, lexicon.Compute(word)).first->second;
}

bool LexiconAvailable() {
  Lexicon& lexicon = Instance();
  std::lock_guard lock(lexicon.mutex);
  return lexicon.available;
}

bool WithinEdits(const std::string& a, const std::string& b, int limit) {
  const std::size_t n = a.size(), m = b.size();
  if ((n > m ? n - m : m - n) > static_cast<std::size_t>(limit)) return false;
  std::vector<int> cells((n + 1) * (m + 1));
  auto d = [&](std::size_t i, std::size_t j) -> int& {
    return cells[i * (m + 1) + j];
  };
  for (std::size_t i = 0; i <= n; ++i) d(i, 0) = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d(0, j) = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d(i, j) =
          std::min({d(i - 1, j) + 1, d(i, j - 1) + 1, d(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d(i, j) = std::min(d(i, j), d(i - 2, j - 2) + 1);
      }
    }
  }
  return d(n, m) <= limit;
}

namespace {

// `a` is `b` with two neighbouring letters swapped ("teh", "the").
bool Transposed(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  std::size_t i = 0;
  while (i < a.size() && a[i] == b[i]) ++i;
  return i + 1 < a.size() && a[i] == b[i + 1] && a[i + 1] == b[i] &&
         a.compare(i + 2, std::string::npos, b, i + 2) == 0;
}

}  // namespace

std::string KeywordSpelling(const Token& t) {
  // The words of property and mission English the readers key on, long
  // enough that one edit does not reach another word.
  static const std::vector<std::string> kKeywords = {
      "always",   "eventually",  "globally",       "finally",     "until",
      "unless",   "whenever",    "infinitely",     "often",       "holds",
      "true",     "false",       "case",           "state",       "states",
      "step",     "steps",       "next",           "never",       "before",
      "after",    "afterwards",  "then",           "forever",     "within",
      "least",    "most",        "exactly",        "times",       "happens",
      "occurs",   "immediately", "following",      "previous",    "between",
      "releases", "together",    "simultaneously", "consecutive", "thereafter",
      "sometime", "sooner",      "later",          "implies",     "only",
      "must",     "visit",       "avoid",          "reach",       "enter",
      "leave",    "stay",        "remain",         "remains",     "return",
      "first",    "second",      "third",          "moment",      "point",
      "future",   "again"};
  // Short grammar words, typed with two letters swapped ("teh", "adn",
  // "tehn"): no other edit of a short word is safe.
  static const std::vector<std::string> kShort = {
      "the", "and", "then", "when", "with", "into", "from", "that", "there"};
  const std::string& w = t.word;
  // Contractions written together that no other word spells ("it's",
  // "we're", "I'll" do: "its", "were", "ill").
  static const std::map<std::string, std::string, std::less<>> kContracted = {
      {"youre", "you are"},    {"theyre", "they are"}, {"im", "i am"},
      {"ive", "i have"},       {"youve", "you have"},  {"weve", "we have"},
      {"theyve", "they have"}, {"youll", "you will"},  {"itll", "it will"},
      {"theyll", "they will"}, {"thats", "that is"},   {"theres", "there is"}};
  if (auto it = kContracted.find(w); it != kContracted.end()) {
    return it->second;
  }
  if ((t.capitalised && !t.sentence_start) ||
      !std::all_of(w.begin(), w.end(),
                   [](char c) { return c >= 'a' && c <= 'z'; })) {
    return "";
  }
  if (w.size() <= 5) {
    for (const std::string& k : kShort) {
      if (Transposed(w, k) && !LookUp(w).known) return k;
    }
  }
  // (Four-letter words are too often a grammar word WordNet lacks: "than"
  // is no "then".)
  if (w.size() < 5) return "";
  // (A word the dictionary knows is spelled: most are, and the lookup is
  // cached where the edit distances are not.)
  if (LookUp(w).known) return "";
  std::string found;
  for (const std::string& k : kKeywords) {
    if (k == w) return "";
    if (!WithinEdits(w, k, k.size() >= 9 ? 2 : 1)) continue;
    if (!found.empty()) return "";
    found = k;
  }
  return found;
}

std::size_t CorrectionMarkerAt(std::span<const std::string> words,
                               std::size_t k) {
  static const std::vector<std::vector<std::string>> kMarkers = {
      {"no", "wait"},    {"no", "sorry"}, {"wait", "no"}, {"scratch", "that"},
      {"never", "mind"}, {"sorry"},       {"i", "meant"}, {"i", "mean"},
      {"or", "rather"},  {"actually"},    {"correction"}};
  for (const std::vector<std::string>& m : kMarkers) {
    if (k + m.size() <= words.size() &&
        std::equal(m.begin(), m.end(), words.begin() + k)) {
      return m.size();
    }
  }
  return 0;
}

}  // namespace selp::translate::internal
