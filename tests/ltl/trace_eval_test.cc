#include "selp/ltl/trace_eval.h"

#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "selp/ltl/formula.h"

#include "support/mona_oracle.h"
#include "support/random_formula.h"

namespace selp::ltl {
namespace {

using testing::AllTraces;
using testing::RandomFormula;
using testing::RandomFormulaOptions;
using testing::RandomTrace;

// Builds formulas tersely; `X` is the strong next, `N` the weak next.
class LtlfTraceEvalTest : public ::testing::Test {
 protected:
  FormulaFactory ff;  // first: the members below are made by it
  Formula a = ff.Atom("a");
  Formula b = ff.Atom("b");
  Formula c = ff.Atom("c");
  Formula t = ff.True();
  Formula f = ff.False();

  Formula Not(Formula x) { return ff.Not(x); }
  Formula And(Formula x, Formula y) { return ff.And(x, y); }
  Formula Or(Formula x, Formula y) { return ff.Or(x, y); }
  Formula X(Formula x) { return ff.Next(x); }
  Formula N(Formula x) { return ff.WeakNext(x); }
  Formula F(Formula x) { return ff.Finally(x); }
  Formula G(Formula x) { return ff.Globally(x); }
  Formula U(Formula x, Formula y) { return ff.Until(x, y); }
  Formula R(Formula x, Formula y) { return ff.Release(x, y); }
  Formula W(Formula x, Formula y) { return ff.WeakUntil(x, y); }
  Formula M(Formula x, Formula y) { return ff.StrongRelease(x, y); }

  // Traces are written as strings of letters, one per step: "a", "ab",
  // "-" for the empty letter, separated by spaces: T("a - ab").
  static NamedTrace T(const std::string& text) {
    NamedTrace trace;
    std::string word;
    std::istringstream in(text);
    while (in >> word) {
      std::vector<std::string> step;
      if (word != "-") {
        for (char ch : word) step.emplace_back(1, ch);
      }
      trace.push_back(step);
    }
    return trace;
  }

  // Every trace over {a, b} up to length 4.
  const std::vector<NamedTrace>& Small() {
    static const std::vector<NamedTrace> traces = AllTraces({"a", "b"}, 4);
    return traces;
  }

  // The first small trace on which x and y differ, or "" if none.
  std::string Difference(Formula x, Formula y) {
    for (const NamedTrace& trace : Small()) {
      if (HoldsLtlf(x, trace) != HoldsLtlf(y, trace)) return Print(trace);
    }
    return "";
  }

  static std::string Print(const NamedTrace& trace) {
    std::string out;
    for (const auto& step : trace) {
      if (!out.empty()) out += ' ';
      if (step.empty()) out += '-';
      for (const std::string& p : step) out += p;
    }
    return out;
  }
};

TEST_F(LtlfTraceEvalTest, AtomsAndBooleanOperators) {
  EXPECT_TRUE(HoldsLtlf(a, T("a")));
  EXPECT_FALSE(HoldsLtlf(a, T("b a")));
  EXPECT_TRUE(HoldsLtlf(t, T("-")));
  EXPECT_FALSE(HoldsLtlf(f, T("ab")));
  EXPECT_TRUE(HoldsLtlf(Not(b), T("a")));
  EXPECT_TRUE(HoldsLtlf(And(a, b), T("ab")));
  EXPECT_FALSE(HoldsLtlf(And(a, b), T("a b")));
  EXPECT_TRUE(HoldsLtlf(Or(a, b), T("b")));
  EXPECT_TRUE(HoldsLtlf(ff.Xor(a, b), T("a")));
  EXPECT_FALSE(HoldsLtlf(ff.Xor(a, b), T("ab")));
  EXPECT_TRUE(HoldsLtlf(ff.Implies(a, b), T("b")));
  EXPECT_FALSE(HoldsLtlf(ff.Implies(a, b), T("a")));
  EXPECT_TRUE(HoldsLtlf(ff.Equiv(a, b), T("-")));
  EXPECT_FALSE(HoldsLtlf(ff.Equiv(a, b), T("b")));
  EXPECT_TRUE(HoldsLtlf(ff.And({a, b, c}), T("abc")));
  EXPECT_FALSE(HoldsLtlf(ff.And({a, b, c}), T("ab")));
  EXPECT_TRUE(HoldsLtlf(ff.Or({a, b, c}), T("c")));
}

TEST_F(LtlfTraceEvalTest, StrongAndWeakNext) {
  EXPECT_FALSE(HoldsLtlf(X(t), T("a")));  // no next step
  EXPECT_TRUE(HoldsLtlf(X(t), T("a -")));
  EXPECT_TRUE(HoldsLtlf(N(f), T("a")));  // "last"
  EXPECT_FALSE(HoldsLtlf(N(f), T("a -")));
  EXPECT_TRUE(HoldsLtlf(X(a), T("- a")));
  EXPECT_FALSE(HoldsLtlf(X(a), T("a -")));
  EXPECT_TRUE(HoldsLtlf(N(a), T("-")));
  EXPECT_TRUE(HoldsLtlf(N(a), T("- a")));
  EXPECT_FALSE(HoldsLtlf(N(a), T("- b")));
  EXPECT_TRUE(HoldsLtlf(X(X(b)), T("- - b")));
  EXPECT_FALSE(HoldsLtlf(X(X(b)), T("- b")));
  EXPECT_TRUE(HoldsLtlf(N(N(b)), T("- b")));
}

TEST_F(LtlfTraceEvalTest, TemporalOperators) {
  EXPECT_TRUE(HoldsLtlf(F(a), T("- - a")));
  EXPECT_FALSE(HoldsLtlf(F(a), T("- b -")));
  EXPECT_TRUE(HoldsLtlf(G(a), T("a ab a")));
  EXPECT_FALSE(HoldsLtlf(G(a), T("a ab -")));
  EXPECT_TRUE(HoldsLtlf(U(a, b), T("a a b")));
  EXPECT_TRUE(HoldsLtlf(U(a, b), T("b")));
  EXPECT_FALSE(HoldsLtlf(U(a, b), T("a a a")));  // b never comes
  EXPECT_FALSE(HoldsLtlf(U(a, b), T("a - b")));
  EXPECT_TRUE(HoldsLtlf(W(a, b), T("a a a")));
  EXPECT_FALSE(HoldsLtlf(W(a, b), T("a - b")));
  EXPECT_TRUE(HoldsLtlf(R(a, b), T("b b b")));  // b to the end
  EXPECT_TRUE(HoldsLtlf(R(a, b), T("b ab -")));
  EXPECT_FALSE(HoldsLtlf(R(a, b), T("b a")));
  EXPECT_FALSE(HoldsLtlf(M(a, b), T("b b b")));  // a & b never
  EXPECT_TRUE(HoldsLtlf(M(a, b), T("b ab -")));
  EXPECT_FALSE(HoldsLtlf(M(a, b), T("a")));
  // "a holds at the last step".
  EXPECT_TRUE(HoldsLtlf(G(F(a)), T("- a")));
  EXPECT_FALSE(HoldsLtlf(G(F(a)), T("a -")));
  EXPECT_TRUE(HoldsLtlf(F(G(a)), T("- a")));
}

// docs/ltl.md §2: identities that hold (or do not) on finite non-empty traces.
TEST_F(LtlfTraceEvalTest, FiniteTraceIdentities) {
  EXPECT_EQ(Difference(G(a), And(a, N(G(a)))), "");
  EXPECT_EQ(Difference(G(a), And(a, X(G(a)))), "a");
  EXPECT_EQ(Difference(F(a), Or(a, X(F(a)))), "");
  EXPECT_EQ(Difference(F(a), Or(a, N(F(a)))), "-");
  EXPECT_EQ(Difference(G(X(t)), f), "");  // the last step has no next
  EXPECT_EQ(Difference(F(N(f)), t), "");  // there is a last step
  EXPECT_EQ(Difference(N(t), t), "");
  EXPECT_EQ(Difference(X(t), t), "-");
  EXPECT_EQ(Difference(G(F(a)), F(G(a))), "");
  EXPECT_EQ(Difference(G(F(a)), F(And(a, N(f)))), "");
  EXPECT_EQ(Difference(N(a), Not(X(Not(a)))), "");
  EXPECT_EQ(Difference(R(a, b), Not(U(Not(a), Not(b)))), "");
  EXPECT_EQ(Difference(W(a, b), Or(U(a, b), G(a))), "");
  EXPECT_EQ(Difference(M(a, b), U(b, And(a, b))), "");
  EXPECT_EQ(Difference(U(a, b), Or(b, And(a, X(U(a, b))))), "");
  EXPECT_EQ(Difference(R(a, b), And(b, Or(a, N(R(a, b))))), "");
}

TEST_F(LtlfTraceEvalTest, RejectsEmptyTrace) {
  EXPECT_THROW(HoldsLtlf(a, NamedTrace{}), std::exception);
}

TEST_F(LtlfTraceEvalTest, DeepFormulaNeedsNoRecursion) {
  // N N ... N (a U (b U ... )), 200000 levels in all.
  Formula g = a;
  for (int i = 0; i < 100000; ++i) g = U(i % 2 ? a : b, g);
  for (int i = 0; i < 100000; ++i) g = N(g);
  EXPECT_TRUE(HoldsLtlf(g, T("a b")));
  EXPECT_FALSE(HoldsLtlf(X(g), T("a")));
}

// ---------------------------------------------------------------------------
// The MONA oracle itself (support/mona_oracle.h), then agreement of the
// evaluator with it on random formulas.

TEST_F(LtlfTraceEvalTest, MonaSizesMatchOraclesTable) {
  if (!testing::HaveMona()) GTEST_SKIP() << "mona is not installed";
  struct Case {
    Formula formula;
    std::size_t states;
  };
  // Minimal sizes from MONA (docs/ltl.md §6).
  const std::vector<Case> cases = {
      {F(And(a, F(b))), 3},
      {F(And(a, F(And(b, F(c))))), 4},
      {G(ff.Implies(a, F(b))), 3},
      {G(ff.Implies(a, X(b))), 4},
      {G(ff.Implies(a, N(b))), 4},
      {U(Not(b), a), 3},
      {And(G(Not(c)), F(a)), 3},
      {ff.And({F(a), F(b), F(c)}), 8},
      {And(U(a, b), F(c)), 5},
      {G(ff.Implies(a, X(U(Not(a), b)))), 4},
      {F(And(a, X(X(b)))), 5},
      {G(F(a)), 2},
      {t, 2},  // initial (empty trace rejected) + accepting loop
      {f, 1},  // the sink
      {X(t), 3},
  };
  for (const Case& c : cases) {
    auto dfa = testing::MonaLtlfDfa(c.formula);
    ASSERT_TRUE(dfa.has_value()) << testing::MonaProgram(c.formula);
    EXPECT_EQ(dfa->states, c.states) << testing::MonaProgram(c.formula);
  }
}

TEST_F(LtlfTraceEvalTest, MonaVerdicts) {
  if (!testing::HaveMona()) GTEST_SKIP() << "mona is not installed";
  EXPECT_EQ(testing::MonaEquivalent(G(a), And(a, N(G(a)))), true);
  EXPECT_EQ(testing::MonaEquivalent(G(a), And(a, X(G(a)))), false);
  EXPECT_EQ(testing::MonaEquivalent(F(a), Or(a, X(F(a)))), true);
  // True on the empty trace for MONA, which is no LTLf trace.
  EXPECT_EQ(testing::MonaEquivalent(F(N(f)), t), true);
  EXPECT_EQ(testing::MonaEquivalent(G(X(t)), f), true);
  EXPECT_EQ(testing::MonaEquivalent(X(t), t), false);
  EXPECT_EQ(testing::MonaEquivalent(G(F(a)), F(G(a))), true);
  EXPECT_EQ(testing::MonaEquivalent(a, b), false);
  EXPECT_EQ(testing::MonaSatisfiable(X(t)), true);
  EXPECT_EQ(testing::MonaSatisfiable(G(X(t))), false);
  EXPECT_EQ(testing::MonaSatisfiable(And(a, Not(a))), false);
  EXPECT_EQ(testing::MonaSatisfiable(N(f)), true);
  EXPECT_EQ(testing::MonaSatisfiable(t), true);
  EXPECT_EQ(testing::MonaSatisfiable(f), false);
}

TEST_F(LtlfTraceEvalTest, MonaOneHotSizes) {
  if (!testing::HaveMona()) GTEST_SKIP() << "mona is not installed";
  const Formula response = G(ff.Implies(a, F(b)));
  // Full alphabet: start, "no request pending" (accepting), "pending".
  EXPECT_EQ(testing::MonaLtlfDfa(response).value().states, 3u);
  // One-hot {a, b}: the start behaves like "pending".
  auto ab = testing::MonaLtlfDfaOneHot(response, {"a", "b"});
  ASSERT_TRUE(ab.has_value());
  EXPECT_EQ(ab->states, 2u);
  EXPECT_TRUE(ab->Accepts(T("a b")));
  EXPECT_FALSE(ab->Accepts(T("b a")));
  EXPECT_FALSE(ab->Accepts(T("ab")));  // not a one-hot letter
  // One-hot {a, b, c}: c alone is accepting from the start, not after a.
  EXPECT_EQ(
      testing::MonaLtlfDfaOneHot(response, {"a", "b", "c"}).value().states, 3u);
  // One-hot {a}: b is always false, so one request can never be served.
  EXPECT_EQ(testing::MonaLtlfDfaOneHot(response, {"a"}).value().states, 1u);
}

TEST_F(LtlfTraceEvalTest, AgreesWithMonaOnRandomFormulas) {
  if (!testing::HaveMona()) GTEST_SKIP() << "mona is not installed";
  const std::vector<std::string> atoms = {"a", "b", "c"};
  std::mt19937_64 rng(20240611);
  RandomFormulaOptions options;
  options.atoms = atoms;
  options.max_size = 15;
  const std::vector<NamedTrace> exhaustive = AllTraces(atoms, 3);
  int formulas = 0, traces_checked = 0, accepted = 0, unavailable = 0;
  for (int i = 0; i < 200; ++i) {
    const Formula g = RandomFormula(ff, rng, options);
    auto dfa = testing::MonaLtlfDfa(g);
    if (!dfa) {
      ++unavailable;
      ADD_FAILURE() << "mona failed on\n" << testing::MonaProgram(g);
      continue;
    }
    ++formulas;
    std::vector<NamedTrace> traces = exhaustive;
    for (int k = 0; k < 100; ++k) {
      traces.push_back(RandomTrace(rng, atoms, 4 + k % 5));
    }
    for (const NamedTrace& trace : traces) {
      const bool holds = HoldsLtlf(g, trace);
      ++traces_checked;
      accepted += holds;
      ASSERT_EQ(holds, dfa->Accepts(trace)) << "trace " << Print(trace) << "\n"
                                            << testing::MonaProgram(g);
    }
  }
  EXPECT_EQ(unavailable, 0);
  RecordProperty("formulas", formulas);
  RecordProperty("traces_checked", traces_checked);
  std::cout << "[ oracle   ] " << formulas << " formulas, " << traces_checked
            << " (formula, trace) checks, " << accepted << " accepted\n";
}

}  // namespace
}  // namespace selp::ltl
