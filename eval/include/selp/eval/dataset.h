/// @file
/// Evaluation datasets (docs/eval.md): generating them from the
/// seeded task generator and reading them back. A dataset is JSONL; each
/// row is a /plan request body (`env`, `task`, `constraints`, `formula`,
/// `main_formula`, `seed`) plus ground-truth fields (`id`, `layout_id`,
/// `domain`, `num_constraints`, `ground_truth`), which PlanRequestOf()
/// strips. Depends on core (task generator, planning problem) only.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/domain/environment.h"
#include "selp/plan/task_generator.h"

namespace selp::eval {

struct DatasetOptions {
  domain::DomainKind domain{domain::DomainKind::kDrone};
  plan::Split split{plan::Split::kTest};
  int tasks{500};
  std::uint64_t seed{0};
  /// Distinct layouts the tasks are spread over (the paper: 500 tasks over
  /// 100 layouts).
  int layouts{100};
  int min_constraints{1};
  int max_constraints{5};

  [[nodiscard]] Result<void> Validate() const;
};

/// The first `options.tasks` satisfiable tasks of the generator's stream
/// (a task whose specification no plan of its layout can satisfy is
/// skipped, deterministically), as dataset rows.
/// @throws nothing; budget errors of the satisfiability check are returned.
[[nodiscard]] Result<std::vector<nlohmann::json>> GenerateDataset(
    const DatasetOptions& options);

/// One ground-truth constraint of a row.
struct TruthConstraint {
  std::string pattern;
  std::string formula;
  std::string text;
};

/// A dataset row, validated.
struct DatasetRow {
  int index{0};  // 0-based position among the rows
  int line{0};   // 1-based line in the file
  std::string id;
  int num_constraints{0};
  std::uint64_t seed{0};
  nlohmann::json env;
  std::string task;  // natural language (empty if the row has none)
  std::vector<std::string> constraints;
  std::string formula;       // ground truth, conjoined
  std::string main_formula;  // ground truth of the main task
  std::vector<TruthConstraint> truth;
  /// The row as read.
  nlohmann::json raw;
};

/// Reads JSONL rows from `in` (blank lines skipped). Every problem is an
/// error whose message starts with "<name>:<line>:"; reason
/// eval.dataset_invalid. With `need_text`, rows must carry the natural
/// language (`task`, `constraints`) and the ground truth of each
/// constraint.
[[nodiscard]] Result<std::vector<DatasetRow>> ReadDataset(
    std::istream& in, const std::string& name, bool need_text);

/// {rows, fingerprint}: identifies a dataset in reports (shards of one
/// dataset merge only with each other). The fingerprint hashes every row's
/// id and ground-truth formula.
nlohmann::json DatasetInfo(const std::vector<DatasetRow>& rows);

/// The /plan request part of a row: only the members /plan accepts.
nlohmann::json PlanRequestOf(const nlohmann::json& row);

}  // namespace selp::eval
