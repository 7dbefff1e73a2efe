/// @file
/// Seeded generator of planning tasks for any registered domain
/// (selp/domain/domain.h) — DroneNav- and TabletopManip-like for the
/// built-in ones: random layouts from the domain (a 3-4 storey atrium with
/// 12 rooms; 16 blocks on 4 racks with 4 boxes, docs/simulation.md), a main
/// task (visit / move a set of items), 1-5 constraints from the mission
/// pattern families the domain lists, and the ground-truth LTLf. Train and test
/// layouts come from disjoint seeds. The English renderings vary (several
/// phrasings per pattern) and are drawn from a random stream of their own, so
/// they never change a task's structure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "selp/domain/environment.h"

namespace selp::plan {

enum class Split { kTrain, kTest };

struct GeneratedConstraint {
  std::string pattern;  // e.g. "ordered_visit", "global_avoidance"
  std::string formula;  // ground-truth LTLf (project convention)
  std::string text;     // one English rendering
  /// Which of the pattern's phrasings `text` is (0-based).
  int phrasing{0};
};

struct GeneratedTask {
  std::string id;
  std::string layout_id;
  domain::Environment env;
  std::vector<std::string> goals;  // rooms to visit / blocks to move
  std::string main_formula;        // F g1 & F g2 & ...
  std::string main_text;
  /// Which of the main task's phrasings `main_text` is (0-based).
  int main_phrasing{0};
  std::vector<GeneratedConstraint> constraints;
  /// main_formula and all constraints, conjoined.
  std::string formula;
};

struct TaskOptions {
  domain::DomainKind domain{domain::DomainKind::kDrone};
  Split split{Split::kTest};
  std::uint64_t seed{0};
  /// Tasks share layouts: `layouts` distinct layouts (the paper: 500 tasks
  /// over 100 layouts).
  int layouts{100};
  int min_constraints{1};
  int max_constraints{5};
};

/// Task number `index` of the stream defined by `options` (deterministic;
/// satisfiable by construction is not guaranteed — planners report
/// planning.unsatisfiable, and the dataset generator filters).
GeneratedTask GenerateTask(const TaskOptions& options, int index);

/// A random layout (layout number `layout` of `split`).
/// @throws std::logic_error if `domain` is not registered.
domain::Environment GenerateLayout(domain::DomainKind domain, Split split,
                                   std::uint64_t seed, int layout);

}  // namespace selp::plan
