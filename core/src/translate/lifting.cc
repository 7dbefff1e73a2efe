#include "selp/translate/lifting.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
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

// A name as the grounder reads it ("&" is "and").
std::string PhraseOf(std::string_view text) {
  std::vector<std::string> words;
  for (Token& t : Tokenize(text)) words.push_back(std::move(t.word));
  return JoinWords(words);
}

bool IsArticle(const std::string& w) {
  return w == "the" || w == "a" || w == "an";
}

Result<LiftedCommand> LiftWith(std::string_view text,
                               std::span<const Landmark> landmarks,
                               const GroundingOptions& options) {
  const std::vector<Token> tokens = Tokenize(text);
  auto groundings = GroundMentions(text, tokens, landmarks, options);
  if (!groundings) return Unexpected(groundings.error());
  LiftedCommand lifted;
  std::map<std::string, std::string> placeholder_of;
  std::vector<std::string> out;
  std::vector<std::size_t> placeholder_at;  // where `out` has a placeholder
  std::size_t next = 0;
  // Punctuation between words stays as a comma on the word before it: the
  // reader splits clauses there ("whenever a, b ..."; "go to a, then b").
  auto push = [&](std::size_t k, std::string word) {
    if (tokens[k].break_before && !out.empty() && out.back().back() != ',') {
      out.back() += ',';
    }
    out.push_back(std::move(word));
  };
  for (const Grounding& g : *groundings) {
    for (; next < g.first; ++next) push(next, tokens[next].word);
    // An article right before the mention (not a placeholder "a").
    if (g.first > 0 && IsArticle(tokens[g.first - 1].word) &&
        (lifted.groundings.empty() || lifted.groundings.back().end < g.first)) {
      out.pop_back();
    }
    if (tokens[g.first].break_before && !out.empty() &&
        out.back().back() != ',') {
      out.back() += ',';
    }
    auto it = placeholder_of.find(g.prop);
    if (it == placeholder_of.end()) {
      std::string name = PlaceholderName(lifted.mapping.size());
      it = placeholder_of.emplace(g.prop, name).first;
      lifted.mapping.emplace_back(name, g.prop);
    }
    placeholder_at.push_back(out.size());
    out.push_back(it->second);
    next = g.end;
    lifted.groundings.push_back(g);
  }
  for (; next < tokens.size(); ++next) push(next, tokens[next].word);
  // A word spelled like a placeholder is not one: the article in "three
  // steps in a row" would read as the landmark lifted to "a".
  std::set<std::string, std::less<>> mentions;
  for (const auto& [placeholder, id] : lifted.mapping) {
    mentions.insert(placeholder);
  }
  std::size_t g = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    std::string word = out[k];
    const bool comma = !word.empty() && word.back() == ',';
    if (comma) word.pop_back();
    if (mentions.count(word) == 0) continue;
    if (g < placeholder_at.size() && placeholder_at[g] == k) {
      ++g;
      continue;
    }
    out[k] = (word == "a" ? "an" : "letter_" + word) + (comma ? "," : "");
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
  return "p" + std::to_string(i);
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
