#include "support/random_formula.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace selp::testing {
namespace {

using ltl::Formula;
using ltl::Op;

bool IsUnary(Op op) {
  return op == Op::kNot || op == Op::kNext || op == Op::kWeakNext ||
         op == Op::kFinally || op == Op::kGlobally;
}

bool IsLeaf(Op op) {
  return op == Op::kTrue || op == Op::kFalse || op == Op::kAtom;
}

class Generator {
 public:
  Generator(ltl::FormulaFactory& factory, std::mt19937_64& rng,
            const RandomFormulaOptions& options)
      : factory_(factory), rng_(rng), options_(options) {
    if (options.atoms.empty()) {
      throw std::invalid_argument("RandomFormula: no atoms");
    }
    for (Op op : options.ops) {
      if (IsLeaf(op)) continue;
      auto it = options.weights.find(op);
      const double w = it == options.weights.end() ? 1.0 : it->second;
      if (w <= 0) continue;
      (IsUnary(op) ? unary_ : binary_).push_back({op, w});
    }
  }

  Formula Make(std::size_t size, std::size_t depth) {
    if (size <= 1 || depth <= 1 || (unary_.empty() && binary_.empty())) {
      return Leaf();
    }
    // A node of size 2 must be unary; without binary operators every
    // internal node is unary.
    const bool allow_binary = size >= 3 && !binary_.empty();
    const bool allow_unary = !unary_.empty();
    if (!allow_binary && !allow_unary) return Leaf();
    std::vector<std::pair<Op, double>> choices;
    if (allow_unary)
      choices.insert(choices.end(), unary_.begin(), unary_.end());
    if (allow_binary) {
      choices.insert(choices.end(), binary_.begin(), binary_.end());
    }
    const Op op = Pick(choices);
    if (IsUnary(op)) {
      return factory_.Make(op, {Make(size - 1, depth - 1)});
    }
    // Split the remaining size-1 nodes between the two operands.
    std::uniform_int_distribution<std::size_t> split(1, size - 2);
    const std::size_t left = split(rng_);
    Formula a = Make(left, depth - 1);
    Formula b = Make(size - 1 - left, depth - 1);
    return factory_.Make(op, {a, b});
  }

 private:
  Formula Leaf() {
    const double total = 1.0 + std::max(0.0, options_.constant_weight);
    std::uniform_real_distribution<double> u(0.0, total);
    if (u(rng_) >= 1.0) {
      return factory_.Constant(std::bernoulli_distribution(0.5)(rng_));
    }
    std::uniform_int_distribution<std::size_t> pick(0,
                                                    options_.atoms.size() - 1);
    return factory_.Atom(options_.atoms[pick(rng_)]);
  }

  Op Pick(const std::vector<std::pair<Op, double>>& choices) {
    double total = 0;
    for (const auto& c : choices) total += c.second;
    std::uniform_real_distribution<double> u(0.0, total);
    double x = u(rng_);
    for (const auto& c : choices) {
      if (x < c.second) return c.first;
      x -= c.second;
    }
    return choices.back().first;
  }

  ltl::FormulaFactory& factory_;
  std::mt19937_64& rng_;
  const RandomFormulaOptions& options_;
  std::vector<std::pair<Op, double>> unary_;
  std::vector<std::pair<Op, double>> binary_;
};

}  // namespace

std::set<ltl::Op> AllOperators() {
  return {Op::kNot,       Op::kAnd,          Op::kOr,    Op::kXor,
          Op::kImplies,   Op::kEquiv,        Op::kNext,  Op::kWeakNext,
          Op::kFinally,   Op::kGlobally,     Op::kUntil, Op::kRelease,
          Op::kWeakUntil, Op::kStrongRelease};
}

ltl::Formula RandomFormula(ltl::FormulaFactory& factory, std::mt19937_64& rng,
                           const RandomFormulaOptions& options) {
  const std::size_t lo = std::max<std::size_t>(1, options.min_size);
  const std::size_t hi = std::max(lo, options.max_size);
  std::uniform_int_distribution<std::size_t> size(lo, hi);
  Generator generator(factory, rng, options);
  return generator.Make(size(rng), std::max<std::size_t>(1, options.max_depth));
}

ltl::NamedTrace RandomTrace(std::mt19937_64& rng,
                            const std::vector<std::string>& atoms,
                            std::size_t length, double p_true) {
  std::bernoulli_distribution coin(p_true);
  ltl::NamedTrace trace(length);
  for (auto& step : trace) {
    for (const std::string& atom : atoms) {
      if (coin(rng)) step.push_back(atom);
    }
  }
  return trace;
}

std::vector<ltl::NamedTrace> AllTraces(const std::vector<std::string>& atoms,
                                       std::size_t max_length) {
  const std::size_t letters = std::size_t{1} << atoms.size();
  std::vector<ltl::NamedTrace> traces;
  for (std::size_t length = 1; length <= max_length; ++length) {
    std::vector<std::size_t> word(length, 0);
    while (true) {
      ltl::NamedTrace trace(length);
      for (std::size_t i = 0; i < length; ++i) {
        for (std::size_t k = 0; k < atoms.size(); ++k) {
          if ((word[i] >> k) & 1) trace[i].push_back(atoms[k]);
        }
      }
      traces.push_back(std::move(trace));
      // Odometer increment, last position fastest.
      std::size_t i = length;
      while (i > 0 && ++word[i - 1] == letters) word[--i] = 0;
      if (i == 0) break;
    }
  }
  return traces;
}

}  // namespace selp::testing
