/// @file
/// Translation through a text-generating model backend (SELP's pipeline):
/// the lifted command is first explained and paraphrased by the
/// model (the explanation -> paraphrase stage), then each of the texts —
/// the command and its paraphrases — is translated `samples` times with a
/// few-shot prompt. The samples go to equivalence voting (by the caller);
/// unparsable ones are the caller's syntax errors, never a failure here.
/// Depends on plan/model_backend.h (the interface) and common/.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "selp/common/error.h"
#include "selp/plan/model_backend.h"

namespace selp::translate {

struct ModelTranslateOptions {
  /// Texts to translate: the command itself plus paraphrases - 1 model
  /// paraphrases (1: no paraphrase stage).
  int paraphrases{1};
  /// Translations sampled per text.
  int samples{20};
  double temperature{0.7};
  std::uint64_t seed{0};
  StopToken stop{};
};

struct ModelTranslation {
  /// The lifted command, then the paraphrases the model wrote (fewer than
  /// asked for when it wrote fewer usable lines).
  std::vector<std::string> texts;
  /// The model's explanation of the command (empty without paraphrasing).
  std::string explanation;
  /// Every sampled translation, cleaned (see CleanTranslation), in the
  /// order of `texts`.
  std::vector<std::string> candidates;
  int model_calls{0};
};

/// The explanation -> paraphrase prompt for `lifted_text`, asking for
/// `count` paraphrases.
std::string ParaphrasePrompt(std::string_view lifted_text, int count);

/// The model's answer to ParaphrasePrompt split into its explanation and at
/// most `count` paraphrases (numbered or bulleted lines; blank lines, lines
/// without any of `placeholders` and repeats dropped).
struct Paraphrases {
  std::string explanation;
  std::vector<std::string> texts;
};
Paraphrases ParseParaphrases(std::string_view completion, int count,
                             std::span<const std::string> placeholders);

/// The few-shot translation prompt for `lifted_text`; its completion is one
/// formula in Spot syntax over `placeholders`.
std::string TranslationPrompt(std::string_view lifted_text,
                              std::span<const std::string> placeholders);

/// One sampled completion reduced to the formula it proposes: the first
/// non-blank line, without a leading "LTL:" label, code quotes and a final
/// full stop. The result may still be unparsable.
std::string CleanTranslation(std::string_view completion);

/// Runs the pipeline on `backend`. Errors: the backend's own
/// (backend.unavailable, backend.timeout, backend.bad_response, ...), and
/// backend.unsupported (kInvalidArgument) when it cannot sample text.
/// Thread safety: as safe as `backend`.
[[nodiscard]] Result<ModelTranslation> TranslateWithModel(
    plan::ModelBackend& backend, std::string_view lifted_text,
    std::span<const std::string> placeholders,
    const ModelTranslateOptions& options);

}  // namespace selp::translate
