#include "selp/automata/buchi.h"

#include <chrono>
#include <random>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "selp/ltl/nnf.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/ltl/trace_eval.h"

#include "support/random_formula.h"
#include "support/slow_build.h"
#include "support/test_data.h"

namespace selp::automata {
namespace {

using ltl::Formula;
using ltl::Op;

class BuchiTest : public ::testing::Test {
 protected:
  Formula Parse(const std::string& text) {
    auto f = ltl::ParseFormula(factory_, text);
    EXPECT_TRUE(f.has_value()) << text << ": " << f.error().ToString();
    return f ? *f : factory_.False();
  }

  // Checks an LTL verdict; for "different" also that the witness separates.
  void Expect(const std::string& a, const std::string& b, bool equivalent) {
    const Formula fa = Parse(a), fb = Parse(b);
    auto r = CheckLtlEquivalence(fa, fb);
    ASSERT_TRUE(r.has_value()) << r.error().ToString();
    EXPECT_EQ(r->equivalent, equivalent) << a << " vs " << b;
    if (!r->equivalent) {
      ASSERT_TRUE(r->witness.has_value());
      EXPECT_NE(EvaluateLasso(fa, *r->witness), EvaluateLasso(fb, *r->witness))
          << a << " vs " << b << ": " << LassoToString(*r->witness);
    } else {
      EXPECT_FALSE(r->witness.has_value());
    }
  }

  // The lasso-characteristic formula: true exactly on the word `lasso`
  // (over `atoms`): the first |u|+|v| letters, then period |v| forever.
  Formula Characteristic(const Lasso& lasso,
                         const std::vector<std::string>& atoms) {
    Trace word = lasso.prefix;
    word.insert(word.end(), lasso.cycle.begin(), lasso.cycle.end());
    auto xs = [&](Formula f, std::size_t n) {
      for (std::size_t i = 0; i < n; ++i) f = factory_.Next(f);
      return f;
    };
    std::vector<Formula> parts;
    for (std::size_t i = 0; i < word.size(); ++i) {
      for (const std::string& p : atoms) {
        const bool on =
            std::find(word[i].begin(), word[i].end(), p) != word[i].end();
        Formula lit = factory_.Atom(p);
        parts.push_back(xs(on ? lit : factory_.Not(lit), i));
      }
    }
    std::vector<Formula> periodic;
    for (const std::string& p : atoms) {
      periodic.push_back(factory_.Equiv(
          factory_.Atom(p), xs(factory_.Atom(p), lasso.cycle.size())));
    }
    parts.push_back(
        xs(factory_.Globally(factory_.And(periodic)), lasso.prefix.size()));
    return factory_.And(parts);
  }

  Lasso RandomLasso(std::mt19937_64& rng,
                    const std::vector<std::string>& atoms) {
    std::uniform_int_distribution<std::size_t> prefix(0, 3), cycle(1, 3);
    return {testing::RandomTrace(rng, atoms, prefix(rng)),
            testing::RandomTrace(rng, atoms, cycle(rng))};
  }

  ltl::FormulaFactory factory_;
};

// --- The lasso evaluator -------------------------------------------------

TEST_F(BuchiTest, LassoEvaluatorFollowsTheDefinition) {
  const Lasso a_then_b{{{"a"}}, {{"b"}}};  // a; cycle{b}
  EXPECT_TRUE(EvaluateLasso(Parse("a & X G b"), a_then_b));
  EXPECT_TRUE(EvaluateLasso(Parse("a U b"), a_then_b));
  EXPECT_FALSE(EvaluateLasso(Parse("F a & G F a"), a_then_b));
  EXPECT_TRUE(EvaluateLasso(Parse("F G b"), a_then_b));
  EXPECT_TRUE(EvaluateLasso(Parse("X X X X X b"), a_then_b));
  EXPECT_TRUE(EvaluateLasso(Parse("N b"), a_then_b));  // N = X here
  const Lasso alternate{{}, {{"a"}, {}}};              // cycle{a; {}}
  EXPECT_TRUE(EvaluateLasso(Parse("G F a & G F !a"), alternate));
  EXPECT_FALSE(EvaluateLasso(Parse("F G a"), alternate));
  EXPECT_TRUE(EvaluateLasso(Parse("G(a -> X !a)"), alternate));
  EXPECT_TRUE(EvaluateLasso(Parse("G(!a -> X a)"), alternate));
  EXPECT_FALSE(EvaluateLasso(Parse("a W 0"), alternate));
  EXPECT_TRUE(EvaluateLasso(Parse("!a R (a | X a)"), alternate));
  EXPECT_FALSE(EvaluateLasso(Parse("0 R (a | X X a)"), alternate));
  EXPECT_TRUE(EvaluateLasso(Parse("a M a"), alternate));
  EXPECT_FALSE(EvaluateLasso(Parse("b M 1"), alternate));
  EXPECT_TRUE(EvaluateLasso(Parse("b W 1"), alternate));
  EXPECT_ANY_THROW(EvaluateLasso(Parse("a"), Lasso{{{"a"}}, {}}));
}

TEST_F(BuchiTest, LassoToStringIsReadable) {
  EXPECT_EQ(LassoToString({{{"a"}, {}}, {{"a", "b"}, {"c"}}}),
            "{a}; {}; cycle{{a, b}; {c}}");
}

// --- Normal form and co-safety -------------------------------------------

TEST_F(BuchiTest, NegationNormalFormPushesNegationsToAtoms) {
  auto nnf = [&](const std::string& text, bool negate = false) {
    return ltl::ToString(
        ltl::LtlNegationNormalForm(factory_, Parse(text), negate));
  };
  EXPECT_EQ(nnf("!(a U b)"), nnf("!a R !b"));
  EXPECT_EQ(nnf("!(a W b)"), nnf("!a M !b"));
  EXPECT_EQ(nnf("!(a M b)"), nnf("!a W !b"));
  EXPECT_EQ(nnf("!X a"), nnf("X !a"));
  EXPECT_EQ(nnf("N a"), nnf("X a"));
  EXPECT_EQ(nnf("!G F a"), nnf("F G !a"));
  EXPECT_EQ(nnf("a -> b", true), nnf("a & !b"));
  EXPECT_EQ(nnf("X 1"), "1");
}

TEST_F(BuchiTest, SyntacticCoSafety) {
  for (const char* yes :
       {"F a", "a U b", "a M b", "X a & F(b | c)", "!G a", "!(a R b)",
        "!(a W b)", "a", "1", "!(a -> G b)", "F(a & X(b U c))", "a -> F b",
        "G a -> F b", "a xor b", "N F a"}) {
    EXPECT_TRUE(ltl::IsSyntacticallyCoSafe(Parse(yes))) << yes;
  }
  for (const char* no :
       {"G a", "a W b", "a R b", "!F a", "!(a U b)", "F a xor F b", "F a <-> b",
        "F a -> b", "!(a M b)", "F(a & G b)"}) {
    EXPECT_FALSE(ltl::IsSyntacticallyCoSafe(Parse(no))) << no;
  }
}

// --- Satisfiability and equivalence ---------------------------------------

TEST_F(BuchiTest, SatisfiabilityWithCheckedWitness) {
  for (const char* sat :
       {"a", "G F a & G F !a", "F G a & G(a -> X !b)", "(a U b) & G !a", "1",
        "G(a -> X b) & G(b -> X !a) & F a", "X X X X a & G(a -> X !a)"}) {
    const Formula f = Parse(sat);
    auto r = LtlSatisfiable(f);
    ASSERT_TRUE(r.has_value()) << r.error().ToString();
    ASSERT_TRUE(r->has_value()) << sat;
    EXPECT_FALSE((*r)->cycle.empty());
    EXPECT_TRUE(EvaluateLasso(f, **r)) << sat << ": " << LassoToString(**r);
  }
  for (const char* unsat :
       {"a & !a", "G a & F !a", "G F a & F G !a", "0", "(a U b) & G !b",
        "G(a -> X a) & a & F G !a", "X a & X !a",
        "G(a | b) & F G !a & G F !b & G(b -> a)"}) {
    auto r = LtlSatisfiable(Parse(unsat));
    ASSERT_TRUE(r.has_value()) << r.error().ToString();
    EXPECT_FALSE(r->has_value()) << unsat << ": " << LassoToString(r->value());
  }
}

TEST_F(BuchiTest, KnownIdentities) {
  Expect("F a", "1 U a", true);
  Expect("G a", "!F !a", true);
  Expect("a W b", "(a U b) | G a", true);
  Expect("a R b", "(a M b) | G b", true);
  Expect("a M b", "b U (a & b)", true);
  Expect("a R b", "!(!a U !b)", true);
  Expect("!X a", "X !a", true);  // self-dual on infinite words
  Expect("N a", "X a", true);
  Expect("X 1", "1", true);
  Expect("G F a", "F G a", false);  // equal in LTLf, not in LTL
  Expect("G F a & G F b", "G(F a & F b)", true);
  Expect("F G a & F G b", "F G(a & b)", true);
  Expect("G(a -> F b)", "!F(a & G !b)", true);
  Expect("G a", "a & X G a", true);
  Expect("F a", "a | X F a", true);
  Expect("X(a U b)", "X a U X b", true);
  Expect("G X a", "X G a", true);
  Expect("F(a & X b)", "F(a & F b)", false);
  Expect("((a & c) U b) W c", "b U c", false);  // docs/ltl.md §6: Spot's bug
}

TEST_F(BuchiTest, WitnessesAreShort) {
  auto r = CheckLtlEquivalence(Parse("G a"), Parse("a"));
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->witness.has_value());
  // {a}; cycle{{}}: two steps in all.
  EXPECT_LE(r->witness->prefix.size() + r->witness->cycle.size(), 2u)
      << LassoToString(*r->witness);
  auto s = LtlSatisfiable(Parse("F a"));
  ASSERT_TRUE(s.has_value() && s->has_value());
  EXPECT_LE((*s)->prefix.size() + (*s)->cycle.size(), 2u) << LassoToString(**s);
}

// --- The automaton itself ------------------------------------------------

TEST_F(BuchiTest, AutomatonShapeAndHoa) {
  auto a = LtlToBuchi(Parse("F a & G F b"));
  ASSERT_TRUE(a.has_value()) << a.error().ToString();
  EXPECT_EQ(a->props(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(a->num_marks(), 2u);
  EXPECT_EQ(a->num_states(), 2u) << BuchiToHoa(*a);
  const std::string hoa = BuchiToHoa(*a, "F a & G F b");
  EXPECT_EQ(hoa.rfind("HOA: v1\nname: \"F a & G F b\"\n", 0), 0u) << hoa;
  EXPECT_NE(hoa.find("AP: 2 \"a\" \"b\"\n"), std::string::npos) << hoa;
  EXPECT_NE(hoa.find("acc-name: generalized-Buchi 2\n"), std::string::npos);
  EXPECT_NE(hoa.find("Acceptance: 2 Inf(0)&Inf(1)\n"), std::string::npos);
  EXPECT_NE(hoa.find("--BODY--\nState: 0 "), std::string::npos);
  EXPECT_EQ(hoa.substr(hoa.size() - 8), "--END--\n");

  auto g = LtlToBuchi(Parse("G a"));
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->num_marks(), 0u);
  EXPECT_NE(BuchiToHoa(*g).find("Acceptance: 0 t\n"), std::string::npos);
  EXPECT_NE(BuchiToHoa(*g).find("[0] 0\n"), std::string::npos)
      << BuchiToHoa(*g);

  auto u = LtlToBuchi(Parse("a U b"));
  ASSERT_TRUE(u.has_value());
  EXPECT_EQ(u->num_marks(), 1u);
  const std::string uh = BuchiToHoa(*u);
  EXPECT_NE(uh.find("acc-name: Buchi\nAcceptance: 1 Inf(0)\n"),
            std::string::npos)
      << uh;
  EXPECT_NE(uh.find("[0] 0\n"), std::string::npos) << uh;

  auto lasso = FindAcceptingLasso(*u);
  ASSERT_TRUE(lasso.has_value() && lasso->has_value());
  EXPECT_TRUE(EvaluateLasso(Parse("a U b"), **lasso));
  auto none = LtlToBuchi(Parse("a & !a & F b"));
  ASSERT_TRUE(none.has_value());
  auto empty = FindAcceptingLasso(*none);
  ASSERT_TRUE(empty.has_value());
  EXPECT_FALSE(empty->has_value());
}

TEST_F(BuchiTest, AutomatonAcceptsExactlyTheModels) {
  // Property test: three independent ways of asking "does the lasso
  // satisfy f" must agree: the evaluator, the product of the complete
  // automaton with the word, and satisfiability of f & char(lasso).
  const std::vector<std::string> atoms{"a", "b", "c"};
  std::mt19937_64 rng(20240909);
  testing::RandomFormulaOptions options;
  options.atoms = atoms;
  options.max_size = 14;
  int accepted = 0, checks = 0;
  for (int i = 0; i < 300; ++i) {
    const Formula f = testing::RandomFormula(factory_, rng, options);
    auto automaton = LtlToBuchi(f);
    ASSERT_TRUE(automaton.has_value()) << automaton.error().ToString();
    for (int k = 0; k < 4; ++k) {
      const Lasso lasso = RandomLasso(rng, atoms);
      const bool expected = EvaluateLasso(f, lasso);
      auto product = BuchiAcceptsLasso(*automaton, lasso);
      ASSERT_TRUE(product.has_value()) << product.error().ToString();
      EXPECT_EQ(*product, expected)
          << ltl::ToString(f) << " on " << LassoToString(lasso) << "\n"
          << BuchiToHoa(*automaton);
      auto sat = LtlSatisfiable(factory_.And(f, Characteristic(lasso, atoms)));
      ASSERT_TRUE(sat.has_value()) << sat.error().ToString();
      EXPECT_EQ(sat->has_value(), expected)
          << ltl::ToString(f) << " on " << LassoToString(lasso);
      if (sat->has_value()) {
        EXPECT_TRUE(EvaluateLasso(f, **sat));
      }
      accepted += expected;
      ++checks;
    }
  }
  // Both outcomes are well represented.
  EXPECT_GT(accepted, checks / 5);
  EXPECT_LT(accepted, checks * 4 / 5);
}

TEST_F(BuchiTest, RandomSatisfiabilityAndEquivalenceWitnesses) {
  const std::vector<std::string> atoms{"a", "b", "c"};
  std::mt19937_64 rng(7);
  testing::RandomFormulaOptions options;
  options.atoms = atoms;
  options.max_size = 12;
  int unsat = 0, equivalent = 0;
  for (int i = 0; i < 300; ++i) {
    const Formula f = testing::RandomFormula(factory_, rng, options);
    const Formula g = testing::RandomFormula(factory_, rng, options);
    auto s = LtlSatisfiable(f);
    ASSERT_TRUE(s.has_value()) << s.error().ToString();
    if (s->has_value()) {
      EXPECT_TRUE(EvaluateLasso(f, **s))
          << ltl::ToString(f) << ": " << LassoToString(**s);
    } else {
      ++unsat;
      // Then !f is valid: it holds on any lasso, and is satisfiable.
      for (int k = 0; k < 5; ++k) {
        EXPECT_FALSE(EvaluateLasso(f, RandomLasso(rng, atoms)))
            << ltl::ToString(f);
      }
    }
    // Random pairs are rarely equivalent; pair f with a rewriting of
    // itself too, which always is.
    for (Formula h :
         {g, ltl::LtlNegationNormalForm(factory_, f, false),
          factory_.Not(ltl::LtlNegationNormalForm(factory_, f, true))}) {
      auto r = CheckLtlEquivalence(f, h);
      ASSERT_TRUE(r.has_value()) << r.error().ToString();
      if (r->equivalent) {
        ++equivalent;
        for (int k = 0; k < 5; ++k) {
          const Lasso lasso = RandomLasso(rng, atoms);
          EXPECT_EQ(EvaluateLasso(f, lasso), EvaluateLasso(h, lasso))
              << ltl::ToString(f) << " vs " << ltl::ToString(h) << " on "
              << LassoToString(lasso);
        }
      } else {
        EXPECT_TRUE(r->witness.has_value());
        EXPECT_NE(EvaluateLasso(f, *r->witness), EvaluateLasso(h, *r->witness));
      }
    }
  }
  EXPECT_GT(unsat, 0);
  EXPECT_GE(equivalent, 600);
}

// --- Budgets and depth ----------------------------------------------------

TEST_F(BuchiTest, BudgetsAreHonoured) {
  // F p1 & ... & F p12 needs 2^12 states.
  std::string text = "F p0";
  for (int i = 1; i < 12; ++i) text += " & F p" + std::to_string(i);
  const Formula f = Parse(text);
  Budget small;
  small.max_states = 100;
  auto r = LtlToBuchi(f, small);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().reason, "automata.budget_exceeded");
  // Unsatisfiable, but only known after exploring every state.
  auto n = LtlSatisfiable(factory_.And(f, Parse("G !p0")), small);
  ASSERT_FALSE(n.has_value());
  EXPECT_EQ(n.error().reason, "automata.budget_exceeded");

  Budget expired;
  expired.stop = StopToken::WithTimeout(std::chrono::nanoseconds(0));
  auto d = LtlToBuchi(f, expired);
  ASSERT_FALSE(d.has_value());
  EXPECT_EQ(d.error().reason, "automata.deadline_exceeded");
  EXPECT_EQ(d.error().code, ErrorCode::kDeadlineExceeded);
}

TEST_F(BuchiTest, TooManyPropositions) {
  std::string text = "p0";
  for (int i = 1; i < 70; ++i) text += " | p" + std::to_string(i);
  auto r = LtlSatisfiable(Parse(text));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().reason, "automata.budget_exceeded");
}

TEST_F(BuchiTest, SixteenPropositionsStaySymbolic) {
  // Labels are cubes: no 2^16 letters per state.
  const std::string text =
      "(!p1 U p0) & G(p2 -> F p3) & G(p4 -> X p5) & F(p6 & F(p7 & F p8)) & "
      "G !p9 & (p10 W p11) & G(p12 -> !p13) & F G p14 & G F p15";
  auto a = LtlToBuchi(Parse(text));
  ASSERT_TRUE(a.has_value()) << a.error().ToString();
  EXPECT_EQ(a->props().size(), 16u);
  EXPECT_LT(a->num_states(), 500u);
  std::cout << a->num_states() << " states, " << a->num_edges() << " edges\n";
  Expect(text, text + " & G(p4 -> X p5)", true);
  Expect(text, text + " & F p3", false);
  // Equivalent after reordering and rewriting: both products are explored
  // in full (0.6 s optimised; too slow for sanitizer builds).
  if (testing::kSlowBuild) return;
  Expect(text,
         "(!p1 U p0) & G(p2 -> F p3) & G(p4 -> X p5) & "
         "F(p6 & F(p7 & F p8)) & G !p9 & (p10 W p11) & "
         "G(!p12 | !p13) & G F p15 & F G p14",
         true);
}

TEST_F(BuchiTest, DeepFormulasDoNotRecurse) {
  const int depth = 10000;
  Formula x = factory_.Atom("a");
  for (int i = 0; i < depth; ++i) x = factory_.Next(x);
  auto s = LtlSatisfiable(
      factory_.And(x, factory_.Globally(factory_.Not(factory_.Atom("b")))));
  ASSERT_TRUE(s.has_value()) << s.error().ToString();
  ASSERT_TRUE(s->has_value());
  // (The evaluator would take depth x length steps: read the word instead.)
  const Lasso& w = **s;
  const std::size_t k = depth;
  const auto& step = k < w.prefix.size()
                         ? w.prefix[k]
                         : w.cycle[(k - w.prefix.size()) % w.cycle.size()];
  EXPECT_NE(std::find(step.begin(), step.end(), "a"), step.end());
  // X^n a & X^n !a: unsatisfiable, n states deep.
  auto u = LtlSatisfiable(
      factory_.And(x, ltl::LtlNegationNormalForm(factory_, x, true)));
  ASSERT_TRUE(u.has_value()) << u.error().ToString();
  EXPECT_FALSE(u->has_value());

  // Nested until, right-nested: a U (b U (a U ...)), with a small budget.
  Formula nest = factory_.Atom("c");
  for (int i = 0; i < depth; ++i) {
    nest = factory_.Until(factory_.Atom(i % 2 ? "a" : "b"), nest);
  }
  Budget budget;
  budget.max_states = 2000;
  auto n = LtlSatisfiable(nest, budget);
  if (n.has_value()) {
    ASSERT_TRUE(n->has_value());
    EXPECT_TRUE(EvaluateLasso(nest, **n));
  } else {
    EXPECT_EQ(n.error().reason, "automata.budget_exceeded");
  }
  // Left-nested: ((c U a) U b) U a ...
  Formula left = factory_.Atom("c");
  for (int i = 0; i < depth; ++i) {
    left = factory_.Until(left, factory_.Atom(i % 2 ? "a" : "b"));
  }
  auto l = LtlSatisfiable(left, budget);
  if (l.has_value()) {
    ASSERT_TRUE(l->has_value());
    EXPECT_TRUE(EvaluateLasso(left, **l));
  } else {
    EXPECT_EQ(l.error().reason, "automata.budget_exceeded");
  }
}

// --- Recorded data (tests/data): Spot's verdicts
// ----------------------------------------

class BuchiDataTest : public BuchiTest {
 protected:
  // Checks every `ltl` row of a pair file against its recorded verdict.
  void CheckPairFile(const std::string& name, std::size_t expected_rows) {
    const auto rows = testing::ReadJsonl(testing::DataDir() / "ltl" / name);
    ASSERT_EQ(rows.size(), expected_rows);
    int checked = 0, agree = 0;
    for (const auto& row : rows) {
      if (row.value("fragment", "") != "ltl") continue;
      const std::string a = row["a"], b = row["b"];
      const Formula fa = Parse(a), fb = Parse(b);
      auto r = CheckLtlEquivalence(fa, fb);
      ASSERT_TRUE(r.has_value())
          << a << " vs " << b << ": " << r.error().ToString();
      ++checked;
      const bool expected = row["equivalent"];
      if (r->equivalent == expected) {
        ++agree;
      } else {
        ADD_FAILURE() << name << ": " << a << " vs " << b << ": recorded "
                      << expected << ", got " << r->equivalent
                      << (r->witness ? " witness " + LassoToString(*r->witness)
                                     : std::string());
      }
      if (r->witness) {
        EXPECT_NE(EvaluateLasso(fa, *r->witness),
                  EvaluateLasso(fb, *r->witness))
            << a << " vs " << b;
      }
    }
    std::cout << name << ": " << agree << " / " << checked
              << " ltl rows agree\n";
  }
};

TEST_F(BuchiDataTest, SpotEquivalencePairs) {
  CheckPairFile("spot_equiv_pairs.jsonl", 717);
}

TEST_F(BuchiDataTest, SpotDerivedPairs) {
  CheckPairFile("spot_equiv_pairs_derived.jsonl", 452);
}

// Lang2LTL's recorded verdicts (Spot's, as published with the dataset) on
// model outputs vs ground truth, lifted to atoms a, b, c, ... The whole file
// (5412 rows with a verdict) takes about 1.5 s in an optimised build; slow
// (sanitizer) builds check a deterministic sample.
// A disagreement is accepted only when it is provably not ours:
//  - Spot said "equivalent" and our lasso, checked by the independent
//    evaluator, satisfies exactly one side (Spot's known false positives of
//    the isomorphism shortcut, docs/ltl.md §6);
//  - Spot is recorded as "not equivalent" for two formulas that are the
//    same formula after Spot's own trivial identities (`F 1 = 1`,
//    `a & 1 = a`), which spot.are_equivalent cannot answer with false: the
//    recorded verdict was not computed on these formulas.
TEST_F(BuchiDataTest, Lang2LtlRecordedVerdicts) {
  const auto rows = testing::ReadJsonl(testing::DataDir() / "nl2ltl" /
                                       "lang2ltl_lifted_verdicts.jsonl");
  // Slow builds check every 8th row with a verdict.
  const int stride = testing::kSlowBuild ? 8 : 1;
  int rows_with_verdict = 0;
  int checked = 0, agree = 0, spot_false_positive = 0, not_spot = 0;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& row : rows) {
    const std::string verdict = row["verdict_orig"];
    if (verdict != "True" && verdict != "False") continue;
    if (rows_with_verdict++ % stride != 0) continue;
    const std::string a = row["pred"], b = row["truth"];
    const Formula fa = Parse(a), fb = Parse(b);
    auto r = CheckLtlEquivalence(fa, fb);
    ASSERT_TRUE(r.has_value())
        << a << " vs " << b << ": " << r.error().ToString();
    ++checked;
    const bool spot = verdict == "True";
    if (r->equivalent == spot) {
      ++agree;
      continue;
    }
    const bool separated = r->witness && EvaluateLasso(fa, *r->witness) !=
                                             EvaluateLasso(fb, *r->witness);
    if (spot && separated) {
      ++spot_false_positive;
      std::cout << "Spot said equivalent, the lasso "
                << LassoToString(*r->witness) << " satisfies only "
                << (EvaluateLasso(fa, *r->witness) ? "pred" : "truth") << ": "
                << a << " vs " << b << "\n";
    } else if (!spot && fa == fb) {
      ++not_spot;
      std::cout << "recorded as different, but identical after trivial "
                   "identities ("
                << ltl::ToString(fa) << "): " << a << " vs " << b << "\n";
    } else {
      ADD_FAILURE() << "Spot says " << verdict << ", got " << r->equivalent
                    << ": " << a << " vs " << b;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  std::cout << "lang2ltl_lifted_verdicts.jsonl: " << agree << " / " << checked
            << " agree with Spot, " << spot_false_positive
            << " Spot false positives refuted by a checked lasso, " << not_spot
            << " recorded verdicts contradicting Spot's trivial "
            << "identities; " << seconds << " s\n";
  EXPECT_EQ(rows_with_verdict, 5412);
  EXPECT_EQ(checked, (5412 + stride - 1) / stride);
}

}  // namespace
}  // namespace selp::automata
