#include "selp/translate/model_translator.h"

#include <algorithm>
#include <cctype>

namespace selp::translate {
namespace {

// Worked examples for the few-shot prompt, one per common mission pattern,
// over the placeholders the lifting step produces.
constexpr std::pair<std::string_view, std::string_view> kExamples[] = {
    {"go to a", "F a"},
    {"visit a and b in any order", "F a & F b"},
    {"go to a and then to b", "F (a & F b)"},
    {"visit a but never pass through b", "F a & G !b"},
    {"do not enter b until you have been to a", "!b U a"},
    {"whenever you reach a, go to b afterwards", "G (a -> F b)"},
    {"avoid c", "G !c"},
    {"visit a, b and c in this order", "F (a & F (b & F c))"},
    {"keep visiting a and b", "G F a & G F b"},
};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) {
    s.remove_prefix(1);
  }
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    lines.push_back(text.substr(0, end));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return lines;
}

// "3. foo", "3) foo", "- foo", "* foo" -> "foo"; other lines -> "".
std::string_view ListItem(std::string_view line) {
  line = Trim(line);
  if (!line.empty() && (line[0] == '-' || line[0] == '*')) {
    return Trim(line.substr(1));
  }
  std::size_t digits = 0;
  while (digits < line.size() &&
         std::isdigit(static_cast<unsigned char>(line[digits]))) {
    ++digits;
  }
  if (digits == 0 || digits >= line.size() ||
      (line[digits] != '.' && line[digits] != ')')) {
    return {};
  }
  return Trim(line.substr(digits + 1));
}

bool HasWord(std::string_view text, std::string_view word) {
  for (std::size_t at = text.find(word); at != std::string_view::npos;
       at = text.find(word, at + 1)) {
    const auto is_word = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    };
    const bool starts = at == 0 || !is_word(text[at - 1]);
    const std::size_t end = at + word.size();
    if (starts && (end == text.size() || !is_word(text[end]))) return true;
  }
  return false;
}

std::string PlaceholderList(std::span<const std::string> placeholders) {
  std::string out;
  for (const std::string& p : placeholders)
    out += (out.empty() ? "" : ", ") + p;
  return out;
}

}  // namespace

std::string ParaphrasePrompt(std::string_view lifted_text, int count) {
  std::string prompt =
      "A robot receives mission commands in English. The letters a, b, c, "
      "... in a command are placeholders for places or objects.\n"
      "First explain in one sentence what the command requires and in which "
      "order. Then rewrite the command in " +
      std::to_string(count) +
      " different ways that mean exactly the same, one per line, numbered "
      "1. to " +
      std::to_string(count) +
      ". Keep every placeholder letter exactly as it is.\n\n"
      "Command: ";
  prompt += lifted_text;
  prompt += "\nExplanation:";
  return prompt;
}

Paraphrases ParseParaphrases(std::string_view completion, int count,
                             std::span<const std::string> placeholders) {
  Paraphrases out;
  for (std::string_view line : Lines(completion)) {
    const std::string_view item = ListItem(line);
    if (item.empty()) {
      if (out.texts.empty() && out.explanation.empty()) {
        out.explanation = std::string(Trim(line));
      }
      continue;
    }
    if (static_cast<int>(out.texts.size()) >= count) break;
    const bool names_a_placeholder =
        std::any_of(placeholders.begin(), placeholders.end(),
                    [&](const std::string& p) { return HasWord(item, p); });
    if (!names_a_placeholder) continue;
    if (std::find(out.texts.begin(), out.texts.end(), item) !=
        out.texts.end()) {
      continue;
    }
    out.texts.emplace_back(item);
  }
  return out;
}

std::string TranslationPrompt(std::string_view lifted_text,
                              std::span<const std::string> placeholders) {
  std::string prompt =
      "Translate robot mission commands into linear temporal logic over "
      "finite traces, in Spot syntax: F eventually, G always, X next, U "
      "until, ! not, & and, | or, -> implies. The letters in a command are "
      "propositions; use no others.\n\n";
  for (const auto& [command, formula] : kExamples) {
    prompt += "Command: ";
    prompt += command;
    prompt += "\nLTL: ";
    prompt += formula;
    prompt += "\n\n";
  }
  prompt += "Propositions: " + PlaceholderList(placeholders) + "\nCommand: ";
  prompt += lifted_text;
  prompt += "\nLTL:";
  return prompt;
}

std::string CleanTranslation(std::string_view completion) {
  std::string_view line;
  for (std::string_view l : Lines(completion)) {
    if (!Trim(l).empty()) {
      line = Trim(l);
      break;
    }
  }
  for (std::string_view label : {"LTL:", "ltl:", "Formula:"}) {
    if (line.substr(0, label.size()) == label) {
      line = Trim(line.substr(label.size()));
    }
  }
  while (!line.empty() && (line.front() == '`' || line.front() == '"')) {
    line.remove_prefix(1);
  }
  while (!line.empty() &&
         (line.back() == '`' || line.back() == '"' || line.back() == '.')) {
    line.remove_suffix(1);
  }
  return std::string(Trim(line));
}

Result<ModelTranslation> TranslateWithModel(
    plan::ModelBackend& backend, std::string_view lifted_text,
    std::span<const std::string> placeholders,
    const ModelTranslateOptions& options) {
  if (!backend.capabilities().sample) {
    return MakeError(
        ErrorCode::kInvalidArgument, "backend.unsupported",
        "backend '" + backend.name() +
            "' cannot sample text, so it cannot translate",
        {Violation{"/backend", "cannot sample text", std::nullopt}});
  }
  ModelTranslation out;
  out.texts.emplace_back(lifted_text);
  plan::CallOptions call;
  call.temperature = options.temperature;
  call.seed = options.seed;
  call.stop = options.stop;
  if (options.paraphrases > 1) {
    const int wanted = options.paraphrases - 1;
    call.max_tokens = 64 + 48 * wanted;
    auto answer =
        backend.Sample(ParaphrasePrompt(lifted_text, wanted), 1, call);
    ++out.model_calls;
    if (!answer) return Unexpected(answer.error());
    if (!answer->empty()) {
      Paraphrases parsed =
          ParseParaphrases(answer->front(), wanted, placeholders);
      out.explanation = std::move(parsed.explanation);
      for (std::string& t : parsed.texts) out.texts.push_back(std::move(t));
    }
  }
  call.max_tokens = 96;
  call.stop_strings = {"\n"};
  for (std::size_t k = 0; k < out.texts.size(); ++k) {
    call.seed = options.seed + 0x9e3779b97f4a7c15ULL * (k + 1);
    auto samples = backend.Sample(TranslationPrompt(out.texts[k], placeholders),
                                  options.samples, call);
    ++out.model_calls;
    if (!samples) return Unexpected(samples.error());
    for (const std::string& s : *samples) {
      out.candidates.push_back(CleanTranslation(s));
    }
  }
  return out;
}

}  // namespace selp::translate
