#include "dataset_command.h"

#include <fstream>
#include <iostream>
#include <memory>

#include "selp/domain/domain.h"
#include "selp/eval/dataset.h"

#include "jsonl.h"

namespace selp::cli {

void AddDatasetCommand(CLI::App& app, int& exit_code) {
  struct Flags {
    std::string domain{"drone"};
    std::string split{"test"};
    eval::DatasetOptions options;
    std::string out;
  };
  auto flags = std::make_shared<Flags>();
  auto* dataset = app.add_subcommand("dataset", "Evaluation datasets");
  dataset->require_subcommand(1);
  auto* generate = dataset->add_subcommand(
      "generate",
      "Generate a JSONL dataset: one /plan request plus ground truth per "
      "line (satisfiable tasks only)");
  generate->add_option("--domain", flags->domain, "drone or tabletop")
      ->check(CLI::IsMember(domain::DomainNames()))
      ->default_val("drone");
  generate->add_option("--tasks", flags->options.tasks, "number of tasks")
      ->default_val(500);
  generate->add_option("--seed", flags->options.seed, "generator seed")
      ->default_val(0);
  generate
      ->add_option("--split", flags->split, "train or test (disjoint layouts)")
      ->check(CLI::IsMember({"train", "test"}))
      ->default_val("test");
  generate
      ->add_option("--layouts", flags->options.layouts,
                   "distinct layouts the tasks share")
      ->default_val(100);
  generate
      ->add_option("--min-constraints", flags->options.min_constraints,
                   "fewest constraints per task")
      ->default_val(1);
  generate
      ->add_option("--max-constraints", flags->options.max_constraints,
                   "most constraints per task")
      ->default_val(5);
  generate->add_option("--out", flags->out,
                       "write the JSONL here (default: stdout)");
  generate->callback([flags, &exit_code] {
    flags->options.domain =
        domain::DomainOf(domain::DomainKind(flags->domain)).kind();
    flags->options.split =
        flags->split == "train" ? plan::Split::kTrain : plan::Split::kTest;
    auto rows = eval::GenerateDataset(flags->options);
    if (!rows) {
      std::cerr << "selp: " << rows.error().message << "\n";
      exit_code = 2;
      return;
    }
    std::ofstream file;
    if (!flags->out.empty()) {
      file.open(flags->out, std::ios::binary);
      if (!file) {
        std::cerr << "selp: cannot write " << flags->out << "\n";
        exit_code = 2;
        return;
      }
    }
    std::ostream& out = flags->out.empty() ? std::cout : file;
    for (const nlohmann::json& row : *rows) out << DumpJson(row) << "\n";
    out.flush();
    if (!out) {
      std::cerr << "selp: writing the dataset failed\n";
      exit_code = 2;
      return;
    }
    exit_code = 0;
  });
}

}  // namespace selp::cli
