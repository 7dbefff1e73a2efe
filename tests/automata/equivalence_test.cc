#include "selp/automata/equivalence.h"

#include <random>

#include <gtest/gtest.h>

#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/ltl/trace_eval.h"

#include "support/random_formula.h"
#include "support/test_data.h"

namespace selp::automata {
namespace {

using ltl::Formula;

class EquivalenceTest : public ::testing::Test {
 protected:
  Formula Parse(const std::string& text) {
    auto f = ltl::ParseFormula(factory_, text);
    EXPECT_TRUE(f.has_value()) << text << ": " << f.error().ToString();
    return f ? *f : factory_.False();
  }
  // Checks a verdict; for "different" also that the witness separates.
  void Expect(Formula a, Formula b, bool equivalent) {
    auto result = CheckLtlfEquivalence(a, b);
    ASSERT_TRUE(result.has_value()) << result.error().ToString();
    ASSERT_EQ(result->equivalent, equivalent)
        << ltl::ToString(a) << " vs " << ltl::ToString(b);
    if (!equivalent) {
      ASSERT_TRUE(result->witness.has_value());
      ASSERT_FALSE(result->witness->empty());
      EXPECT_NE(ltl::HoldsLtlf(a, *result->witness),
                ltl::HoldsLtlf(b, *result->witness))
          << ltl::ToString(a) << " vs " << ltl::ToString(b);
    } else {
      EXPECT_FALSE(result->witness.has_value());
    }
    auto ka = CanonicalKey(a), kb = CanonicalKey(b);
    ASSERT_TRUE(ka.has_value() && kb.has_value());
    EXPECT_EQ(*ka == *kb, equivalent)
        << ltl::ToString(a) << " vs " << ltl::ToString(b);
  }
  ltl::FormulaFactory factory_;
};

TEST_F(EquivalenceTest, LtlfIdentities) {
  Expect(Parse("G a"), Parse("a & N G a"), true);
  Expect(Parse("G a"), Parse("a & X G a"), false);
  Expect(Parse("F a"), Parse("a | X F a"), true);
  Expect(Parse("F a"), Parse("a | N F a"), false);
  Expect(Parse("G F a"), Parse("F G a"), true);
  Expect(Parse("G F a"), Parse("F(a & N 0)"), true);
  Expect(Parse("G X a"), Parse("0"), true);
  Expect(Parse("F N 0"), Parse("1"), true);
  Expect(Parse("N 1"), Parse("1"), true);
  Expect(Parse("X 1"), Parse("1"), false);
  Expect(Parse("a W b"), Parse("(a U b) | G a"), true);
  Expect(Parse("a M b"), Parse("b U (a & b)"), true);
  Expect(Parse("a R b"), Parse("!(!a U !b)"), true);
}

TEST_F(EquivalenceTest, ShortestWitness) {
  auto r = CheckLtlfEquivalence(Parse("F(a & X b)"), Parse("F(a & F b)"));
  ASSERT_TRUE(r.has_value());
  ASSERT_FALSE(r->equivalent);
  // {a, b} at one step satisfies F(a & F b) only: length 1 is shortest.
  ASSERT_EQ(r->witness->size(), 1u);
}

TEST_F(EquivalenceTest, KeysIgnorePropositionsTheLanguageDoesNotUse) {
  auto k1 = CanonicalKey(Parse("F a"));
  auto k2 = CanonicalKey(Parse("F a & (b | !b)"));
  auto k3 = CanonicalKey(Parse("F(a & (c -> c)) | G(b & !b)"));
  ASSERT_TRUE(k1 && k2 && k3);
  EXPECT_EQ(*k1, *k2);
  EXPECT_EQ(*k1, *k3);
  EXPECT_NE(*k1, *CanonicalKey(Parse("F b")));
}

TEST_F(EquivalenceTest, RecordedLtlfPairs) {
  const auto rows =
      testing::ReadJsonl(testing::DataDir() / "ltl" / "ltlf_equiv_pairs.jsonl");
  ASSERT_EQ(rows.size(), 374u);
  int agree = 0;
  for (const auto& row : rows) {
    const Formula a = Parse(row["a"]), b = Parse(row["b"]);
    Expect(a, b, row["equivalent"].get<bool>());
    if (!HasFailure()) ++agree;
  }
  EXPECT_EQ(agree, 374);
}

// Rewrites that preserve the LTLf language, applied at random positions.
Formula Rewrite(ltl::FormulaFactory& ff, Formula f, std::mt19937_64& rng) {
  using ltl::Op;
  std::vector<Formula> kids;
  for (Formula c : f.children()) kids.push_back(Rewrite(ff, c, rng));
  Formula g = f.num_children() == 0 ? f : ff.Make(f.op(), kids);
  if (rng() % 3 != 0) return g;
  switch (g.op()) {
    case Op::kFinally:  // F a = a | X F a
      return ff.Or(g.child(0), ff.Next(ff.Finally(g.child(0))));
    case Op::kGlobally:  // G a = a & N G a
      return ff.And(g.child(0), ff.WeakNext(ff.Globally(g.child(0))));
    case Op::kAnd:  // De Morgan
      return ff.Not(ff.Or(ff.Not(g.child(0)),
                          ff.Not(ff.And(std::vector<Formula>(
                              g.children().begin() + 1, g.children().end())))));
    case Op::kNext:  // X a = !N !a
      return ff.Not(ff.WeakNext(ff.Not(g.child(0))));
    case Op::kUntil:  // a U b = b | (a & X(a U b))
      return ff.Or(g.child(1), ff.And(g.child(0), ff.Next(g)));
    case Op::kWeakUntil:  // a W b = (a U b) | G a
      return ff.Or(ff.Until(g.child(0), g.child(1)), ff.Globally(g.child(0)));
    case Op::kRelease:  // a R b = !(!a U !b)
      return ff.Not(ff.Until(ff.Not(g.child(0)), ff.Not(g.child(1))));
    case Op::kImplies:
      return ff.Or(ff.Not(g.child(0)), g.child(1));
    default:
      return g;
  }
}

TEST_F(EquivalenceTest, RewrittenFormulasGetIdenticalKeys) {
  std::mt19937_64 rng(42);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "b", "c"};
  options.max_size = 14;
  int rewritten = 0;
  for (int i = 0; i < 500; ++i) {
    const Formula f = testing::RandomFormula(factory_, rng, options);
    const Formula g = Rewrite(factory_, f, rng);
    if (f != g) ++rewritten;
    auto kf = CanonicalKey(f), kg = CanonicalKey(g);
    ASSERT_TRUE(kf && kg);
    ASSERT_EQ(*kf, *kg) << ltl::ToString(f) << " vs " << ltl::ToString(g);
  }
  EXPECT_GT(rewritten, 200);  // the test is not vacuous
}

TEST_F(EquivalenceTest, RandomPairsAgreeWithTheEvaluator) {
  // Different random formulas: a verdict of "equivalent" is checked on all
  // short traces; "different" by its witness (in Expect).
  std::mt19937_64 rng(3);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "b"};
  options.max_size = 8;
  const auto traces = testing::AllTraces(options.atoms, 4);
  for (int i = 0; i < 400; ++i) {
    const Formula a = testing::RandomFormula(factory_, rng, options);
    const Formula b = testing::RandomFormula(factory_, rng, options);
    auto r = CheckLtlfEquivalence(a, b);
    ASSERT_TRUE(r.has_value());
    Expect(a, b, r->equivalent);
    if (r->equivalent) {
      for (const auto& t : traces) {
        ASSERT_EQ(ltl::HoldsLtlf(a, t), ltl::HoldsLtlf(b, t));
      }
    }
  }
}

}  // namespace
}  // namespace selp::automata
