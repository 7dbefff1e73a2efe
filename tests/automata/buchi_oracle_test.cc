// The Büchi construction against independent LTL tools (docs/ltl.md §6):
// lbt (GPVW tableau, X supported) and spin (`spin -f` never claims, no X in
// Debian's build), each with its own emptiness check in tests/support.
#include <random>

#include <gtest/gtest.h>

#include "selp/automata/buchi.h"
#include "selp/ltl/nnf.h"
#include "selp/ltl/printer.h"

#include "support/ltl_oracles.h"
#include "support/random_formula.h"
#include "support/slow_build.h"

namespace selp::automata {
namespace {

using ltl::Formula;
using ltl::Op;

// Each external call costs a fork of the test process, which is slow under
// sanitizers: slow builds compare fewer formulas (the optimised build
// compares at least 100 per test).
int Count(int count) { return testing::kSlowBuild ? count / 4 : count; }
int AtLeast() { return testing::kSlowBuild ? 25 : 100; }

class BuchiOracleTest : public ::testing::Test {
 protected:
  testing::RandomFormulaOptions Options(bool with_next, std::size_t size,
                                        std::vector<std::string> atoms) {
    testing::RandomFormulaOptions options;
    options.atoms = std::move(atoms);
    options.max_size = size;
    if (!with_next) {
      options.ops.erase(Op::kNext);
      options.ops.erase(Op::kWeakNext);
    }
    return options;
  }

  // Satisfiability of `count` random formulas, ours vs the oracle. Random
  // formulas are nearly always satisfiable; conjunctions of three small
  // ones over two atoms are a mix.
  void CompareSatisfiability(bool spin, int count, std::uint64_t seed) {
    count = Count(count);
    std::mt19937_64 rng(seed);
    const auto options = Options(!spin, 7, {"a", "b"});
    int checked = 0, sat = 0;
    for (int i = 0; i < count; ++i) {
      const Formula f =
          factory_.And({testing::RandomFormula(factory_, rng, options),
                        testing::RandomFormula(factory_, rng, options),
                        testing::RandomFormula(factory_, rng, options)});
      auto ours = LtlSatisfiable(f);
      ASSERT_TRUE(ours.has_value()) << ours.error().ToString();
      if (ours->has_value()) {
        EXPECT_TRUE(EvaluateLasso(f, **ours)) << ltl::ToString(f);
      }
      auto theirs =
          spin ? testing::SpinSatisfiable(f) : testing::LbtSatisfiable(f);
      if (!theirs) continue;
      ++checked;
      sat += *theirs;
      EXPECT_EQ(ours->has_value(), *theirs)
          << ltl::ToString(f) << " ("
          << (spin ? testing::ForSpin(f) : testing::ForLbt(f)) << ")";
    }
    std::cout << (spin ? "spin" : "lbt") << ": " << checked << " of " << count
              << " satisfiability verdicts compared (" << sat
              << " satisfiable)\n";
    EXPECT_GE(checked, AtLeast());
    // A mix of verdicts (in the full run: about 80% satisfiable).
    EXPECT_GT(sat, testing::kSlowBuild ? 0 : checked / 5);
    EXPECT_LT(sat, testing::kSlowBuild ? checked : checked * 9 / 10);
  }

  // Equivalence of random pairs: small formulas over two atoms (so that
  // some pairs are equivalent), plus each formula against a rewriting.
  void CompareEquivalence(bool spin, int count, std::uint64_t seed) {
    count = Count(count);
    std::mt19937_64 rng(seed);
    const auto options = Options(!spin, 6, {"a", "b"});
    int checked = 0, equivalent = 0;
    for (int i = 0; i < count; ++i) {
      Formula f = testing::RandomFormula(factory_, rng, options);
      Formula g = testing::RandomFormula(factory_, rng, options);
      // Equivalent by construction: the normal form, and absorption
      // (g & (f | g) = g).
      if (i % 3 == 0) g = ltl::LtlNegationNormalForm(factory_, f);
      if (i % 3 == 1) f = factory_.And(g, factory_.Or(f, g));
      auto ours = CheckLtlEquivalence(f, g);
      ASSERT_TRUE(ours.has_value()) << ours.error().ToString();
      auto theirs =
          spin ? testing::SpinEquivalent(f, g) : testing::LbtEquivalent(f, g);
      if (!theirs) continue;
      ++checked;
      equivalent += *theirs;
      EXPECT_EQ(ours->equivalent, *theirs)
          << ltl::ToString(f) << " vs " << ltl::ToString(g);
    }
    std::cout << (spin ? "spin" : "lbt") << ": " << checked << " of " << count
              << " equivalence verdicts compared (" << equivalent
              << " equivalent)\n";
    EXPECT_GE(checked, AtLeast());
    EXPECT_GT(equivalent, 0);
    EXPECT_LT(equivalent, checked);
  }

  ltl::FormulaFactory factory_;
};

TEST_F(BuchiOracleTest, SatisfiabilityAgreesWithLbt) {
  if (!testing::HaveLbt()) GTEST_SKIP() << "lbt is not installed";
  CompareSatisfiability(false, 150, 11);
}

TEST_F(BuchiOracleTest, EquivalenceAgreesWithLbt) {
  if (!testing::HaveLbt()) GTEST_SKIP() << "lbt is not installed";
  CompareEquivalence(false, 150, 12);
}

TEST_F(BuchiOracleTest, SatisfiabilityAgreesWithSpin) {
  if (!testing::HaveSpin()) GTEST_SKIP() << "spin is not installed";
  CompareSatisfiability(true, 130, 13);
}

TEST_F(BuchiOracleTest, EquivalenceAgreesWithSpin) {
  if (!testing::HaveSpin()) GTEST_SKIP() << "spin is not installed";
  CompareEquivalence(true, 130, 14);
}

// Spot's --equivalent-to false positive (docs/ltl.md §6): all three disagree
// with it.
TEST_F(BuchiOracleTest, SpotIsomorphismBugPair) {
  if (!testing::HaveLbt()) GTEST_SKIP() << "lbt is not installed";
  const Formula a = factory_.WeakUntil(
      factory_.Until(factory_.And(factory_.Atom("a"), factory_.Atom("c")),
                     factory_.Atom("b")),
      factory_.Atom("c"));
  const Formula b = factory_.Until(factory_.Atom("b"), factory_.Atom("c"));
  auto ours = CheckLtlEquivalence(a, b);
  ASSERT_TRUE(ours.has_value());
  EXPECT_FALSE(ours->equivalent);
  EXPECT_EQ(testing::LbtEquivalent(a, b), std::optional<bool>(false));
  if (testing::HaveSpin()) {
    EXPECT_EQ(testing::SpinEquivalent(a, b), std::optional<bool>(false));
  }
}

}  // namespace
}  // namespace selp::automata
