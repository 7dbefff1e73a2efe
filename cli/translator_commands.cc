#include "translator_commands.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "selp/eval/translation_eval.h"

namespace selp::cli {
namespace {

using nlohmann::json;

struct TranslatorFlags {
  std::vector<std::string> train;
  std::vector<std::string> test;
  std::string names;
  std::string weights;
  std::string out;
  std::uint64_t seed{1};
  int epochs{60};
  int samples{20};
  int max_misses{50};
  std::string semantics{"ltlf"};
  bool untrained{false};
  bool both_ways{false};
  bool json_output{false};
};

// Reads and concatenates corpora; prints the error and returns nothing on
// failure.
std::optional<std::vector<eval::TranslationRow>> ReadCorpora(
    const std::vector<std::string>& paths, const std::string& names_path) {
  json names;
  if (!names_path.empty()) {
    std::ifstream in(names_path);
    names = json::parse(in, nullptr, false);
    if (!in || names.is_discarded() || !names.is_object()) {
      std::cerr << "selp: " << names_path
                << ": not a JSON object of env -> [{id, names}]\n";
      return std::nullopt;
    }
  }
  std::vector<eval::TranslationRow> rows;
  for (const std::string& path : paths) {
    auto r =
        eval::ReadTranslationRows(path, names_path.empty() ? nullptr : &names);
    if (!r) {
      std::cerr << "selp: " << r.error().message << "\n";
      return std::nullopt;
    }
    rows.insert(rows.end(), r->begin(), r->end());
  }
  return rows;
}

std::string Describe(const std::vector<std::string>& paths) {
  std::string out;
  for (const std::string& p : paths) {
    out += (out.empty() ? "" : " + ") + p.substr(p.find_last_of('/') + 1);
  }
  return out;
}

translate::TranslatorTrainingOptions TrainingOptions(const TranslatorFlags& f) {
  translate::TranslatorTrainingOptions o;
  o.seed = f.seed;
  o.epochs = f.epochs;
  return o;
}

int RunTrain(const TranslatorFlags& flags) {
  auto rows = ReadCorpora(flags.train, flags.names);
  if (!rows) return 2;
  std::vector<translate::TranslatorExample> examples;
  for (const eval::TranslationRow& r : *rows) {
    if (auto ex = eval::ToExample(r)) examples.push_back(std::move(*ex));
  }
  auto report =
      translate::TrainTranslatorScorer(examples, TrainingOptions(flags));
  if (!report) {
    std::cerr << "selp: " << report.error().ToString() << "\n";
    return 2;
  }
  std::ostringstream desc;
  desc << "trained: selp train translator --seed " << flags.seed << " --epochs "
       << flags.epochs << " on " << Describe(flags.train) << " ("
       << report->examples << " commands, " << report->reachable
       << " with a correct candidate)";
  report->weights.description = desc.str();
  std::cerr << desc.str() << "; best-ranked correct: untrained "
            << report->top1_untrained << ", trained " << report->top1_trained
            << "\n";
  const std::string text = translate::TranslatorWeightsToJson(report->weights);
  if (flags.out.empty()) {
    std::cout << text;
  } else {
    std::ofstream(flags.out) << text;
  }
  return 0;
}

// One direction: weights from --weights, --untrained, training on `train`
// (excluding the test's commands) or the shipped ones; then the test.
std::optional<json> RunOne(const TranslatorFlags& flags,
                           const std::vector<std::string>& train_paths,
                           const std::vector<std::string>& test_paths) {
  auto test = ReadCorpora(test_paths, flags.names);
  if (!test) return std::nullopt;
  json split = {{"test", Describe(test_paths)}};
  translate::TranslatorWeights weights;
  const translate::TranslatorWeights* use = nullptr;
  if (flags.untrained) {
    weights = translate::TranslatorWeights::Untrained();
    use = &weights;
    split["weights"] = "untrained";
  } else if (!flags.weights.empty()) {
    std::ifstream in(flags.weights);
    std::stringstream text;
    text << in.rdbuf();
    auto parsed = translate::ParseTranslatorWeights(text.str());
    if (!in || !parsed) {
      std::cerr << "selp: " << flags.weights << ": not a weights file\n";
      return std::nullopt;
    }
    weights = std::move(*parsed);
    use = &weights;
    split["weights"] = flags.weights;
  } else if (!train_paths.empty()) {
    auto train = ReadCorpora(train_paths, flags.names);
    if (!train) return std::nullopt;
    auto trained = eval::TrainExcluding(*train, *test, TrainingOptions(flags));
    if (!trained) {
      std::cerr << "selp: " << trained.error().ToString() << "\n";
      return std::nullopt;
    }
    weights = std::move(trained->report.weights);
    use = &weights;
    split["train"] = Describe(train_paths);
    split["train_commands"] = trained->report.examples;
    split["dropped_overlap"] = trained->dropped_overlap;
    split["weights"] = "trained on the train corpus";
  } else {
    split["weights"] = "shipped";
  }
  eval::TranslationEvalOptions options;
  options.samples = flags.samples;
  options.max_misses = flags.max_misses;
  options.semantics = flags.semantics == "ltl" ? voting::Semantics::kLtl
                                               : voting::Semantics::kLtlf;
  options.weights = use;
  split["report"] = eval::EvaluateTranslation(*test, options);
  return split;
}

int RunEvalTranslate(const TranslatorFlags& flags) {
  if (flags.test.empty()) {
    std::cerr << "selp: eval translate needs --test FILE.jsonl\n";
    return 2;
  }
  if (flags.both_ways && flags.train.empty()) {
    std::cerr << "selp: --both-ways needs --train\n";
    return 2;
  }
  json splits = json::array();
  auto one = RunOne(flags, flags.train, flags.test);
  if (!one) return 2;
  splits.push_back(std::move(*one));
  if (flags.both_ways) {
    auto back = RunOne(flags, flags.test, flags.train);
    if (!back) return 2;
    splits.push_back(std::move(*back));
  }
  if (flags.json_output) {
    std::cout << (splits.size() == 1 ? splits[0] : splits).dump(1) << "\n";
    return 0;
  }
  for (const json& s : splits) {
    std::cout << "test " << s["test"].get<std::string>();
    if (s.contains("train")) {
      std::cout << ", trained on " << s["train"].get<std::string>() << " ("
                << s["train_commands"] << " commands, " << s["dropped_overlap"]
                << " shared with the test dropped)";
    } else {
      std::cout << ", weights " << s["weights"].get<std::string>();
    }
    std::cout << "\n" << eval::TranslationReportText(s["report"]);
  }
  return 0;
}

}  // namespace

void AddTranslatorCommands(CLI::App& train, CLI::App& eval, int& exit_code) {
  auto flags = std::make_shared<TranslatorFlags>();
  auto* t = train.add_subcommand(
      "translator",
      "Fit the embedded translator's scorer on {utterance, ltl, props} "
      "corpora (prints the weights file)");
  t->add_option("--train", flags->train, "JSONL corpora")->required();
  t->add_option("--names", flags->names,
                "JSON object env -> [{id, names}] joined to rows by 'env'");
  t->add_option("--seed", flags->seed, "seeds the example order")
      ->default_val(1);
  t->add_option("--epochs", flags->epochs, "passes over the examples")
      ->default_val(60);
  t->add_option("--out", flags->out,
                "write the weights here (e.g. data/translator_weights.json)");
  t->callback([flags, &exit_code] { exit_code = RunTrain(*flags); });

  auto* e = eval.add_subcommand(
      "translate",
      "Translation accuracy with and without voting, by pattern and failure "
      "class; --train A --test B trains the scorer on A (minus B's commands) "
      "and measures on B");
  e->add_option("--test", flags->test, "JSONL corpora to measure on");
  e->add_option("--train", flags->train,
                "JSONL corpora to train the scorer on first (default: the "
                "shipped weights)");
  e->add_flag("--both-ways", flags->both_ways,
              "also train on --test and measure on --train");
  e->add_option("--names", flags->names,
                "JSON object env -> [{id, names}] joined to rows by 'env'");
  e->add_option("--weights", flags->weights, "a weights file to evaluate");
  e->add_flag("--untrained", flags->untrained,
              "the readers' own scores, no learned scorer");
  e->add_option("--samples", flags->samples, "samples voted over")
      ->default_val(20);
  e->add_option("--max-misses", flags->max_misses,
                "how many missed commands the report lists")
      ->default_val(50)
      ->check(CLI::NonNegativeNumber);
  e->add_option("--semantics", flags->semantics,
                "the equivalence a translation is judged and voted by: ltlf "
                "(finite traces) or ltl (infinite traces, for corpora "
                "written in classic LTL)")
      ->default_val("ltlf")
      ->check(CLI::IsMember({"ltlf", "ltl"}));
  e->add_option("--seed", flags->seed, "training seed")->default_val(1);
  e->add_option("--epochs", flags->epochs, "training passes")->default_val(60);
  e->add_flag("--json", flags->json_output, "print the report as JSON");
  e->callback([flags, &exit_code] { exit_code = RunEvalTranslate(*flags); });
}

}  // namespace selp::cli
