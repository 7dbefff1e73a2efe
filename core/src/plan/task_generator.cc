#include "selp/plan/task_generator.h"

#include <algorithm>
#include <random>
#include <stdexcept>

#include "selp/domain/domain.h"

namespace selp::plan {
namespace {

// Different seed spaces for the two splits, so layouts never coincide, and
// for the domains (Domain::seed_tag).
std::uint64_t LayoutSeed(Split split, std::uint64_t seed, int layout,
                         const domain::Domain& domain) {
  std::uint64_t h = seed * 0x9e3779b97f4a7c15ULL + layout;
  h ^= (split == Split::kTrain ? 0x5151ULL : 0xa3a3ULL) << 40;
  h ^= domain.seed_tag() << 56;
  h ^= h >> 31;
  return h * 0xbf58476d1ce4e5b9ULL;
}

// The mission pattern families: a constraint's formula over goals a, b
// and item c.
std::string PatternFormula(const std::string& pattern, const std::string& a,
                           const std::string& b, const std::string& c) {
  if (pattern == "ordered_visit") return "!" + b + " U " + a;
  if (pattern == "response") return "G(" + a + " -> F " + b + ")";
  if (pattern == "sequenced_visit") return "F(" + a + " & F " + b + ")";
  if (pattern == "global_avoidance") return "G !" + c;
  if (pattern == "future_avoidance") return "!" + c + " U " + a;
  if (pattern == "no_immediate") return "G(" + a + " -> N !" + b + ")";
  if (pattern == "visit_once") return "G(" + a + " -> N G !" + a + ")";
  // A domain listing a family the generator does not know is a bug.
  throw std::logic_error("selp: unknown constraint pattern '" + pattern + "'");
}

// One constraint over goals (a, b) or a non-goal item c: its pattern and
// formula from `rng` (the structure stream), its English from `phrasing`.
GeneratedConstraint MakeConstraint(std::mt19937_64& rng,
                                   std::mt19937_64& phrasing,
                                   const domain::Domain& domain,
                                   const std::vector<std::string>& goals,
                                   const std::vector<std::string>& others) {
  std::vector<std::string> g = goals;
  std::shuffle(g.begin(), g.end(), rng);
  const std::string& a = g[0];
  const std::string& b = g[1];
  const std::string c = others.empty() ? g[1] : others[rng() % others.size()];
  GeneratedConstraint out;
  const std::vector<std::string>& patterns = domain.constraint_patterns();
  out.pattern = patterns[rng() % patterns.size()];
  out.formula = PatternFormula(out.pattern, a, b, c);
  const int n = std::max(1, domain.NumPhrasings(out.pattern));
  out.phrasing = static_cast<int>(phrasing() % static_cast<unsigned>(n));
  out.text = domain.PhraseConstraint(out.pattern, {a, b, c}, out.phrasing);
  return out;
}

}  // namespace

domain::Environment GenerateLayout(domain::DomainKind kind, Split split,
                                   std::uint64_t seed, int layout) {
  const domain::Domain& domain = domain::DomainOf(kind);
  std::mt19937_64 rng(LayoutSeed(split, seed, layout, domain));
  domain::Environment env = domain.GenerateLayout(rng);
  env.kind = domain.kind();
  return env;
}

GeneratedTask GenerateTask(const TaskOptions& options, int index) {
  const int layout = index % std::max(1, options.layouts);
  GeneratedTask task;
  task.env =
      GenerateLayout(options.domain, options.split, options.seed, layout);
  const domain::Domain& domain = domain::DomainOf(options.domain);
  task.layout_id = std::string(domain.name()) +
                   (options.split == Split::kTrain ? "-train-" : "-test-") +
                   std::to_string(layout);
  task.id = task.layout_id + "-task-" + std::to_string(index);
  std::mt19937_64 rng(
      LayoutSeed(options.split, options.seed + 7919, index, domain));
  std::vector<std::string> items = task.env.ActionIds();
  std::shuffle(items.begin(), items.end(), rng);
  const int goals =
      std::min(static_cast<int>(items.size()),
               domain.min_goals() +
                   static_cast<int>(rng() % static_cast<unsigned>(std::max(
                                                1, domain.goal_choices()))));
  task.goals.assign(items.begin(), items.begin() + goals);
  const std::vector<std::string> others(items.begin() + goals, items.end());
  for (std::size_t i = 0; i < task.goals.size(); ++i) {
    task.main_formula += (i ? " & F " : "F ") + task.goals[i];
  }
  // The phrasings come from their own stream: `rng` must draw exactly what
  // it drew before phrasings existed (the planner weights are trained on
  // these tasks).
  std::mt19937_64 phrasing(
      LayoutSeed(options.split, options.seed + 104729, index, domain) ^
      0x7068726173650000ULL);
  task.main_phrasing =
      static_cast<int>(phrasing() % static_cast<unsigned>(std::max(
                                        1, domain.NumMainPhrasings())));
  task.main_text = domain.PhraseMainTask(task.goals, task.main_phrasing);
  const int span = options.max_constraints - options.min_constraints + 1;
  const int count =
      options.min_constraints + static_cast<int>(rng() % std::max(1, span));
  task.formula = task.main_formula;
  for (int i = 0; i < count; ++i) {
    GeneratedConstraint c =
        MakeConstraint(rng, phrasing, domain, task.goals, others);
    task.formula += " & (" + c.formula + ")";
    task.constraints.push_back(std::move(c));
  }
  return task;
}

}  // namespace selp::plan
