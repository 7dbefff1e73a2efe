/// @file
/// Translation corpora and their evaluation (`selp eval translate`, `selp
/// train translator`, docs/translate.md): JSONL rows `{utterance, ltl,
/// props}` (props as ids or `{id, names}` objects; optional `pattern`,
/// `class`, `env`, `id`), turned into lifted training pairs for the
/// translator scorer, and translated through /translate's service to
/// measure accuracy with and without voting, by pattern and by failure
/// class.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/translate/translator_scorer.h"
#include "selp/voting/equivalence_vote.h"

namespace selp::eval {

struct TranslationRow {
  std::string id;
  std::string utterance;
  std::string ltl;
  /// As in the file: ids or {id, names} objects.
  nlohmann::json props;
  std::string pattern;
  std::string failure_class;
  /// The utterance lifted over the props (placeholders a, b, ...).
  std::string lifted_text;
  /// How much the row counts in training (`weight`, default 1).
  double weight{1};
};

/// Reads a corpus. `names` (optional, may be null): an object mapping a
/// row's `env` to [{id, names}], whose names join the row's props (the
/// OSM dev set's osm_envs_dev.json). Rows missing a field are an error
/// naming the line.
[[nodiscard]] Result<std::vector<TranslationRow>> ReadTranslationRows(
    const std::string& path, const nlohmann::json* names);

/// The row as a lifted training pair; nothing when the ground truth names
/// a proposition that the utterance does not mention.
std::optional<translate::TranslatorExample> ToExample(
    const TranslationRow& row);

/// The failure class of a command (routes, avoidance_scope, general_spec,
/// long_command or mission_pattern), from its lifted words.
std::string FailureClassOf(const std::string& lifted_text);

/// Trains on `train`, leaving out every row whose lifted text is also a
/// lifted text of `test` (training and evaluation never share a command).
struct CrossTraining {
  translate::TranslatorTrainingReport report;
  int dropped_overlap{0};
};
[[nodiscard]] Result<CrossTraining> TrainExcluding(
    const std::vector<TranslationRow>& train,
    const std::vector<TranslationRow>& test,
    const translate::TranslatorTrainingOptions& options);

struct TranslationEvalOptions {
  int samples{20};
  /// How many missed commands the report lists (in corpus order).
  int max_misses{50};
  /// Scorer weights (the shipped ones when null).
  const translate::TranslatorWeights* weights{nullptr};
  /// The equivalence a translation is judged (and voted) by: LTLf, or LTL
  /// over infinite traces for corpora written in classic LTL.
  voting::Semantics semantics{voting::Semantics::kLtlf};
};

/// Accuracy of the voted formula (`samples` samples), of one sample and of
/// the best-ranked candidate, each equivalent to the ground truth under
/// `options.semantics`;
/// overall, by pattern and by failure class; plus time per command.
nlohmann::json EvaluateTranslation(const std::vector<TranslationRow>& rows,
                                   const TranslationEvalOptions& options);

/// The report as a text table.
std::string TranslationReportText(const nlohmann::json& report);

}  // namespace selp::eval
