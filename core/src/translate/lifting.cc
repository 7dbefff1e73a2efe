#include "selp/translate/lifting.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>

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

std::string PhraseOf(std::string_view text) {
  return JoinWords(NormalizeWords(text));
}

bool WordMatches(const std::string& text_word, const std::string& word,
                 bool last) {
  if (text_word == word) return true;
  // No plural for very short words ("a" must not match "as").
  if (!last || word.size() < 3) return false;
  return text_word == word + "s" || text_word == word + "es";
}

bool IsArticle(const std::string& w) {
  return w == "the" || w == "a" || w == "an";
}

struct Phrase {
  std::vector<std::string> words;
  std::size_t landmark{0};
};

// Length of the longest phrase matching at `pos` (0: none).
std::size_t MatchAt(const std::vector<std::string>& words, std::size_t pos,
                    const std::vector<Phrase>& phrases, std::size_t* landmark) {
  for (const Phrase& p : phrases) {  // sorted longest first
    if (pos + p.words.size() > words.size()) continue;
    bool ok = true;
    for (std::size_t k = 0; k < p.words.size() && ok; ++k) {
      ok = WordMatches(words[pos + k], p.words[k], k + 1 == p.words.size());
    }
    if (ok) {
      *landmark = p.landmark;
      return p.words.size();
    }
  }
  return 0;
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
  return "p" + std::to_string(i);
}

std::vector<Landmark> LandmarksFromProps(std::span<const std::string> props) {
  std::vector<Landmark> out;
  for (const std::string& p : props) out.push_back({p, {PhraseOf(p)}});
  return out;
}

std::vector<Landmark> LandmarksFromEnvironment(const domain::Environment& env) {
  std::vector<Landmark> out;
  auto add = [&](const std::string& id,
                 const std::vector<std::string>& aliases) {
    Landmark l{id, {PhraseOf(id)}};
    for (const std::string& a : aliases) {
      std::string phrase = PhraseOf(a);
      if (!phrase.empty()) l.phrases.push_back(phrase);
    }
    out.push_back(std::move(l));
  };
  for (const domain::Room& r : env.rooms) add(r.id, r.aliases);
  std::map<std::string, int> colour_count;
  for (const domain::Block& b : env.blocks) {
    if (!b.color.empty()) ++colour_count[PhraseOf(b.color)];
  }
  for (const domain::Block& b : env.blocks) {
    add(b.id, b.aliases);
    std::string colour = PhraseOf(b.color);
    if (!colour.empty() && colour_count[colour] == 1) {
      out.back().phrases.push_back(colour + " block");
      out.back().phrases.push_back(colour + " cube");
    }
  }
  for (const domain::Box& b : env.boxes) add(b.id, b.aliases);
  return out;
}

LiftedCommand Lift(std::string_view text, std::span<const Landmark> landmarks) {
  std::vector<Phrase> phrases;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    for (const std::string& p : landmarks[i].phrases) {
      std::vector<std::string> words = SplitSpaces(p);
      if (!words.empty()) phrases.push_back({std::move(words), i});
    }
  }
  std::stable_sort(phrases.begin(), phrases.end(),
                   [](const Phrase& x, const Phrase& y) {
                     return x.words.size() > y.words.size();
                   });
  std::vector<std::string> words = NormalizeWords(text);
  std::vector<std::string> out;
  LiftedCommand lifted;
  std::map<std::size_t, std::string> placeholder_of;
  auto emit = [&](std::size_t landmark) {
    auto it = placeholder_of.find(landmark);
    if (it == placeholder_of.end()) {
      std::string name = PlaceholderName(lifted.mapping.size());
      it = placeholder_of.emplace(landmark, name).first;
      lifted.mapping.emplace_back(name, landmarks[landmark].id);
    }
    out.push_back(it->second);
  };
  for (std::size_t pos = 0; pos < words.size();) {
    std::size_t landmark = 0;
    if (std::size_t n = MatchAt(words, pos, phrases, &landmark); n > 0) {
      emit(landmark);
      pos += n;
      continue;
    }
    if (IsArticle(words[pos])) {
      if (std::size_t n = MatchAt(words, pos + 1, phrases, &landmark); n > 0) {
        emit(landmark);
        pos += n + 1;
        continue;
      }
    }
    out.push_back(words[pos]);
    ++pos;
  }
  lifted.text = JoinWords(out);
  return lifted;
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
