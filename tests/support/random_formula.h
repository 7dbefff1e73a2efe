// Seeded random LTL/LTLf formulas and traces for property tests (in the
// manner of Spot's randltl: a target size is drawn, then split among the
// operands). Deterministic for a given engine state and options.
#pragma once

#include <cstddef>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "selp/ltl/formula.h"
#include "selp/ltl/trace_eval.h"

namespace selp::testing {

/// Every operator except the leaves (constants and atoms).
std::set<ltl::Op> AllOperators();

struct RandomFormulaOptions {
  /// Proposition names the leaves are drawn from (non-empty).
  std::vector<std::string> atoms{"a", "b", "c"};
  /// Bounds on the number of nodes of the generated syntax tree (before the
  /// factory's trivial simplifications, which can only shrink it).
  std::size_t min_size{1};
  std::size_t max_size{15};
  /// Bound on the height of the syntax tree (leaves have height 1).
  std::size_t max_depth{8};
  /// Operators internal nodes are drawn from. kAnd/kOr are made binary;
  /// kTrue/kFalse/kAtom here are ignored (see constant_weight).
  std::set<ltl::Op> ops{AllOperators()};
  /// Relative weights of the operators (missing: 1.0).
  std::map<ltl::Op, double> weights{};
  /// Relative weight of a constant leaf (true or false, evenly) against an
  /// atom leaf (weight 1 shared by all atoms).
  double constant_weight{0.05};
};

/// A random formula built in `factory` with `rng`.
ltl::Formula RandomFormula(ltl::FormulaFactory& factory, std::mt19937_64& rng,
                           const RandomFormulaOptions& options);

/// A random trace of `length` steps; each atom is true at each step with
/// probability `p_true`.
ltl::NamedTrace RandomTrace(std::mt19937_64& rng,
                            const std::vector<std::string>& atoms,
                            std::size_t length, double p_true = 0.5);

/// Every trace over `atoms` of length 1..max_length (in length order, then
/// letters counting up with bit i = atoms[i]). (2^|atoms|)^max_length grows
/// fast: keep both small.
std::vector<ltl::NamedTrace> AllTraces(const std::vector<std::string>& atoms,
                                       std::size_t max_length);

}  // namespace selp::testing
