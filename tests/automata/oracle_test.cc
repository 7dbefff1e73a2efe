// The project's LTLf automata against two independent oracles: MONA
// (support/mona_oracle.h) for minimal DFA sizes and equivalence verdicts,
// and the direct evaluator (selp/ltl/trace_eval.h) for memberships and
// witnesses. Random formulas use fixed seeds.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "selp/automata/alphabet.h"
#include "selp/automata/dfa.h"
#include "selp/automata/equivalence.h"
#include "selp/automata/ltlf_to_dfa.h"
#include "selp/ltl/formula.h"
#include "selp/ltl/trace_eval.h"

#include "support/mona_oracle.h"
#include "support/random_formula.h"

namespace selp::automata {
namespace {

using ltl::Formula;
using ltl::FormulaFactory;
using ltl::NamedTrace;
using ltl::Op;

std::string Describe(Formula f) {
  // The printer is written elsewhere; the MONA program names every node.
  return testing::MonaProgram(f);
}

std::string Print(const NamedTrace& trace) {
  std::string out;
  for (const auto& step : trace) {
    out += out.empty() ? "" : " ";
    out += "{";
    for (std::size_t i = 0; i < step.size(); ++i) {
      out += (i ? "," : "") + step[i];
    }
    out += "}";
  }
  return out;
}

std::vector<std::string> Atoms(std::size_t n) {
  const std::vector<std::string> all = {"a", "b", "c", "d"};
  return {all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n)};
}

// 2-4 atoms, up to 15 nodes, every operator.
Formula Random(FormulaFactory& ff, std::mt19937_64& rng,
               std::vector<std::string>* atoms_out = nullptr) {
  std::uniform_int_distribution<std::size_t> num_atoms(2, 4);
  testing::RandomFormulaOptions options;
  options.atoms = Atoms(num_atoms(rng));
  options.min_size = 3;
  options.max_size = 15;
  if (atoms_out) *atoms_out = options.atoms;
  return testing::RandomFormula(ff, rng, options);
}

// The letter index of `step` in `alphabet` (names outside it ignored).
std::optional<std::size_t> LetterIndex(const Alphabet& alphabet,
                                       const std::vector<std::string>& step) {
  Letter mask = 0;
  for (const std::string& name : step) {
    const int i = alphabet.PropIndex(name);
    if (i >= 0) mask |= Letter{1} << i;
  }
  const auto& letters = alphabet.letters();
  auto it = std::find(letters.begin(), letters.end(), mask);
  if (it == letters.end()) return std::nullopt;
  return static_cast<std::size_t>(it - letters.begin());
}

// Rebuilds `f` with every occurrence of node `from` replaced by `to`.
Formula Substitute(FormulaFactory& ff, Formula f, Formula from, Formula to) {
  std::unordered_map<const ltl::FormulaNode*, Formula> done;
  Formula result;
  ltl::ForEachNode(f, [&](Formula g) {
    Formula made;
    if (g == from) {
      made = to;
    } else if (g.num_children() == 0) {
      made = g;
    } else {
      std::vector<Formula> kids;
      for (Formula c : g.children()) kids.push_back(done.at(c.node()));
      made = ff.Make(g.op(), std::move(kids));
    }
    done.emplace(g.node(), made);
    result = made;
  });
  return result;
}

// Language-preserving LTLf rewrites applicable at node `g` (X strong, N
// weak; docs/ltl.md §2).
std::vector<Formula> Rewrites(FormulaFactory& ff, Formula g) {
  std::vector<Formula> out;
  auto kid = [&](std::size_t i) { return g.child(i); };
  auto negate_all = [&](Formula h) {
    std::vector<Formula> kids;
    for (Formula c : h.children()) kids.push_back(ff.Not(c));
    return kids;
  };
  switch (g.op()) {
    case Op::kFinally:
      out.push_back(ff.Or(kid(0), ff.Next(g)));    // F a = a | X F a
      out.push_back(ff.Until(ff.True(), kid(0)));  // F a = 1 U a
      out.push_back(ff.Not(ff.Globally(ff.Not(kid(0)))));
      if (kid(0).op() == Op::kOr) {
        std::vector<Formula> parts;
        for (Formula c : kid(0).children()) parts.push_back(ff.Finally(c));
        out.push_back(ff.Or(parts));
      }
      if (kid(0).op() == Op::kGlobally) {  // F G a = F(a & N 0)
        out.push_back(
            ff.Finally(ff.And(kid(0).child(0), ff.WeakNext(ff.False()))));
      }
      break;
    case Op::kGlobally:
      out.push_back(ff.And(kid(0), ff.WeakNext(g)));  // G a = a & N G a
      out.push_back(ff.Release(ff.False(), kid(0)));  // G a = 0 R a
      out.push_back(ff.Not(ff.Finally(ff.Not(kid(0)))));
      if (kid(0).op() == Op::kAnd) {
        std::vector<Formula> parts;
        for (Formula c : kid(0).children()) parts.push_back(ff.Globally(c));
        out.push_back(ff.And(parts));
      }
      if (kid(0).op() == Op::kFinally) {  // G F a = F(a & N 0)
        out.push_back(
            ff.Finally(ff.And(kid(0).child(0), ff.WeakNext(ff.False()))));
      }
      break;
    case Op::kNext:
      out.push_back(ff.Not(ff.WeakNext(ff.Not(kid(0)))));
      out.push_back(ff.And(ff.Next(ff.True()), ff.WeakNext(kid(0))));
      if (kid(0).op() == Op::kAnd || kid(0).op() == Op::kOr) {
        std::vector<Formula> parts;
        for (Formula c : kid(0).children()) parts.push_back(ff.Next(c));
        out.push_back(ff.Make(kid(0).op(), parts));
      }
      break;
    case Op::kWeakNext:
      out.push_back(ff.Not(ff.Next(ff.Not(kid(0)))));
      out.push_back(ff.Or(ff.WeakNext(ff.False()), ff.Next(kid(0))));
      if (kid(0).op() == Op::kAnd || kid(0).op() == Op::kOr) {
        std::vector<Formula> parts;
        for (Formula c : kid(0).children()) parts.push_back(ff.WeakNext(c));
        out.push_back(ff.Make(kid(0).op(), parts));
      }
      break;
    case Op::kUntil:  // a U b = b | (a & X(a U b))
      out.push_back(ff.Or(kid(1), ff.And(kid(0), ff.Next(g))));
      out.push_back(ff.And(ff.WeakUntil(kid(0), kid(1)), ff.Finally(kid(1))));
      out.push_back(ff.Not(ff.Release(ff.Not(kid(0)), ff.Not(kid(1)))));
      break;
    case Op::kRelease:  // a R b = b & (a | N(a R b))
      out.push_back(ff.And(kid(1), ff.Or(kid(0), ff.WeakNext(g))));
      out.push_back(ff.Not(ff.Until(ff.Not(kid(0)), ff.Not(kid(1)))));
      out.push_back(
          ff.Or(ff.StrongRelease(kid(0), kid(1)), ff.Globally(kid(1))));
      break;
    case Op::kWeakUntil:  // a W b = (a U b) | G a = a U (b | G a)
      out.push_back(ff.Or(ff.Until(kid(0), kid(1)), ff.Globally(kid(0))));
      out.push_back(ff.Until(kid(0), ff.Or(kid(1), ff.Globally(kid(0)))));
      out.push_back(ff.Release(kid(1), ff.Or(kid(0), kid(1))));
      break;
    case Op::kStrongRelease:  // a M b = b U (a & b)
      out.push_back(ff.Until(kid(1), ff.And(kid(0), kid(1))));
      out.push_back(ff.And(ff.Release(kid(0), kid(1)), ff.Finally(kid(0))));
      break;
    case Op::kNot:
      if (kid(0).op() == Op::kAnd) out.push_back(ff.Or(negate_all(kid(0))));
      if (kid(0).op() == Op::kOr) out.push_back(ff.And(negate_all(kid(0))));
      if (kid(0).op() == Op::kNext) {
        out.push_back(ff.WeakNext(ff.Not(kid(0).child(0))));
      }
      if (kid(0).op() == Op::kFinally) {
        out.push_back(ff.Globally(ff.Not(kid(0).child(0))));
      }
      break;
    case Op::kAnd:
      out.push_back(ff.Not(ff.Or(negate_all(g))));
      break;
    case Op::kOr:
      out.push_back(ff.Not(ff.And(negate_all(g))));
      break;
    case Op::kImplies:
      out.push_back(ff.Or(ff.Not(kid(0)), kid(1)));
      break;
    case Op::kEquiv:
      out.push_back(ff.Or(ff.And(kid(0), kid(1)),
                          ff.And(ff.Not(kid(0)), ff.Not(kid(1)))));
      break;
    case Op::kXor:
      out.push_back(ff.Or(ff.And(kid(0), ff.Not(kid(1))),
                          ff.And(ff.Not(kid(0)), kid(1))));
      break;
    default:
      break;
  }
  return out;
}

// Small edits that usually change the language.
std::vector<Formula> Mutations(FormulaFactory& ff, Formula g) {
  std::vector<Formula> out;
  const auto kids =
      std::vector<Formula>(g.children().begin(), g.children().end());
  auto swap_op = [&](Op op) { out.push_back(ff.Make(op, kids)); };
  switch (g.op()) {
    case Op::kNext:
      swap_op(Op::kWeakNext);
      break;
    case Op::kWeakNext:
      swap_op(Op::kNext);
      break;
    case Op::kFinally:
      swap_op(Op::kGlobally);
      break;
    case Op::kGlobally:
      swap_op(Op::kFinally);
      break;
    case Op::kUntil:
      swap_op(Op::kWeakUntil);
      break;
    case Op::kWeakUntil:
      swap_op(Op::kUntil);
      break;
    case Op::kRelease:
      swap_op(Op::kStrongRelease);
      break;
    case Op::kStrongRelease:
      swap_op(Op::kRelease);
      break;
    case Op::kAnd:
      swap_op(Op::kOr);
      break;
    case Op::kOr:
      swap_op(Op::kAnd);
      break;
    case Op::kXor:
      swap_op(Op::kEquiv);
      break;
    case Op::kEquiv:
      swap_op(Op::kXor);
      break;
    case Op::kImplies:
      out.push_back(ff.Implies(kids[1], kids[0]));
      break;
    case Op::kAtom:
      out.push_back(ff.Atom(g.name() == "a" ? "b" : "a"));
      out.push_back(ff.Next(g));
      out.push_back(ff.WeakNext(g));
      break;
    default:
      break;
  }
  return out;
}

// Applies one random edit from `edits` somewhere in `f` (f itself if none
// applies).
Formula EditSomewhere(
    FormulaFactory& ff, std::mt19937_64& rng, Formula f,
    const std::function<std::vector<Formula>(FormulaFactory&, Formula)>&
        edits) {
  std::vector<std::pair<Formula, Formula>> choices;
  ltl::ForEachNode(f, [&](Formula g) {
    for (Formula r : edits(ff, g)) choices.emplace_back(g, r);
  });
  if (choices.empty()) return f;
  std::uniform_int_distribution<std::size_t> pick(0, choices.size() - 1);
  const auto& [from, to] = choices[pick(rng)];
  return Substitute(ff, f, from, to);
}

class LtlfOracleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!testing::HaveMona()) GTEST_SKIP() << "mona is not installed";
  }
  FormulaFactory ff;
};

TEST_F(LtlfOracleTest, MinimalSizesOverFullAlphabetMatchMona) {
  std::mt19937_64 rng(0x5e1f0001);
  int compared = 0, mona_failed = 0, ours_failed = 0, total_states = 0;
  std::size_t largest = 0;
  for (int i = 0; i < 250; ++i) {
    const Formula f = Random(ff, rng);
    const auto props = ltl::Propositions(f);
    auto mona = testing::MonaLtlfDfa(f);
    if (!mona) {
      ++mona_failed;
      ADD_FAILURE() << "mona failed on " << Describe(f);
      continue;
    }
    auto alphabet = Alphabet::Full(props);
    ASSERT_TRUE(alphabet.has_value()) << alphabet.error().ToString();
    auto dfa = LtlfToDfa(f, *alphabet, Budget{});
    if (!dfa) {
      ++ours_failed;
      ADD_FAILURE() << dfa.error().ToString() << "\n" << Describe(f);
      continue;
    }
    ++compared;
    total_states += static_cast<int>(mona->states);
    largest = std::max(largest, mona->states);
    EXPECT_EQ(dfa->num_states(), mona->states) << Describe(f);
    // Memberships agree with the direct evaluator too.
    const std::vector<std::string> atoms =
        props.empty() ? std::vector<std::string>{"a"} : props;
    for (int k = 0; k < 20; ++k) {
      const NamedTrace trace = testing::RandomTrace(rng, atoms, 1 + k % 6);
      std::vector<std::size_t> word;
      for (const auto& step : trace) {
        word.push_back(LetterIndex(*alphabet, step).value());
      }
      ASSERT_EQ(dfa->Accepts(word), ltl::HoldsLtlf(f, trace))
          << Print(trace) << "\n"
          << Describe(f);
    }
  }
  EXPECT_GE(compared, 200);
  RecordProperty("full_alphabet_compared", compared);
  std::cout << "[ oracle   ] full alphabet: " << compared
            << " formulas compared with MONA (" << total_states
            << " states in all, largest " << largest << "), " << mona_failed
            << " MONA failures, " << ours_failed << " translation failures\n";
}

TEST_F(LtlfOracleTest, MinimalSizesOverOneHotAlphabetMatchMona) {
  std::mt19937_64 rng(0x5e1f0002);
  int compared = 0, mona_failed = 0, ours_failed = 0;
  for (int i = 0; i < 150; ++i) {
    std::vector<std::string> atoms;
    const Formula f = Random(ff, rng, &atoms);
    // Sometimes an extra proposition the formula ignores, sometimes one of
    // its atoms missing from the alphabet (false at every step).
    std::vector<std::string> props = atoms;
    switch (i % 3) {
      case 1:
        props.push_back("z");
        break;
      case 2:
        props.erase(props.begin());
        break;
      default:
        break;
    }
    auto mona = testing::MonaLtlfDfaOneHot(f, props);
    if (!mona) {
      ++mona_failed;
      ADD_FAILURE() << "mona failed on " << Describe(f);
      continue;
    }
    auto alphabet = Alphabet::OneHot(props);
    ASSERT_TRUE(alphabet.has_value()) << alphabet.error().ToString();
    auto dfa = LtlfToDfa(f, *alphabet, Budget{});
    if (!dfa) {
      ++ours_failed;
      ADD_FAILURE() << dfa.error().ToString() << "\n" << Describe(f);
      continue;
    }
    ++compared;
    EXPECT_EQ(dfa->num_states(), mona->states)
        << "one-hot over " << props.size() << " props\n"
        << Describe(f);
    // One-hot traces: the DFA, MONA's DFA and the evaluator agree.
    std::uniform_int_distribution<std::size_t> pick(0, props.size() - 1);
    for (int k = 0; k < 20; ++k) {
      NamedTrace trace;
      std::vector<std::size_t> word;
      for (int step = 0; step < 1 + k % 6; ++step) {
        const std::size_t p = pick(rng);
        trace.push_back({props[p]});
        word.push_back(LetterIndex(*alphabet, trace.back()).value());
      }
      const bool holds = ltl::HoldsLtlf(f, trace);
      ASSERT_EQ(dfa->Accepts(word), holds) << Print(trace) << "\n"
                                           << Describe(f);
      ASSERT_EQ(mona->Accepts(trace), holds) << Print(trace) << "\n"
                                             << Describe(f);
    }
  }
  EXPECT_GE(compared, 100);
  RecordProperty("onehot_compared", compared);
  std::cout << "[ oracle   ] one-hot alphabet: " << compared
            << " formulas compared with MONA, " << mona_failed
            << " MONA failures, " << ours_failed << " translation failures\n";
}

TEST_F(LtlfOracleTest, EquivalenceVerdictsMatchMona) {
  std::mt19937_64 rng(0x5e1f0003);
  int pairs = 0, equivalent = 0, rewritten = 0, identical = 0, witnesses = 0;
  int mona_failed = 0, ours_failed = 0;
  for (int i = 0; i < 240; ++i) {
    const Formula a = Random(ff, rng);
    Formula b;
    const int kind = i % 4;
    if (kind <= 1) {  // likely equivalent: one or two known rewrites
      b = EditSomewhere(ff, rng, a, Rewrites);
      if (kind == 1) b = EditSomewhere(ff, rng, b, Rewrites);
    } else if (kind == 2) {  // likely not: a small mutation
      b = EditSomewhere(ff, rng, a, Mutations);
    } else {  // an unrelated random formula
      b = Random(ff, rng);
    }
    const std::optional<bool> mona = testing::MonaEquivalent(a, b);
    if (!mona) {
      ++mona_failed;
      ADD_FAILURE() << "mona failed on\n" << Describe(ff.Xor(a, b));
      continue;
    }
    identical += a == b;
    if (kind <= 1) {
      ++rewritten;
      // The rewrites are LTLf identities: the oracle must agree.
      EXPECT_TRUE(*mona) << "rewrite not equivalent per MONA:\n"
                         << Describe(ff.Xor(a, b));
    }
    auto ours = CheckLtlfEquivalence(a, b, Budget{});
    if (!ours) {
      ++ours_failed;
      ADD_FAILURE() << ours.error().ToString() << "\n" << Describe(a);
      continue;
    }
    ++pairs;
    equivalent += *mona;
    EXPECT_EQ(ours->equivalent, *mona) << Describe(ff.Xor(a, b));
    if (ours->equivalent) {
      EXPECT_FALSE(ours->witness.has_value());
      continue;
    }
    ASSERT_TRUE(ours->witness.has_value()) << Describe(ff.Xor(a, b));
    const NamedTrace& w = *ours->witness;
    ASSERT_FALSE(w.empty());
    ++witnesses;
    EXPECT_NE(ltl::HoldsLtlf(a, w), ltl::HoldsLtlf(b, w))
        << "witness " << Print(w) << "\n"
        << Describe(ff.Xor(a, b));
    // Shortest: as long as the shortest model of a xor b per MONA.
    auto xor_dfa = testing::MonaLtlfDfa(ff.Xor(a, b));
    if (xor_dfa) {
      EXPECT_EQ(std::optional<std::size_t>(w.size()),
                xor_dfa->ShortestAcceptedLength())
          << "witness " << Print(w) << "\n"
          << Describe(ff.Xor(a, b));
    }
  }
  EXPECT_GE(pairs, 200);
  RecordProperty("pairs", pairs);
  RecordProperty("equivalent_pairs", equivalent);
  std::cout << "[ oracle   ] equivalence: " << pairs << " pairs (" << equivalent
            << " equivalent per MONA, " << rewritten << " built by rewrites, "
            << identical << " syntactically identical), " << witnesses
            << " witnesses checked, " << mona_failed << " MONA failures, "
            << ours_failed << " check failures\n";
}

}  // namespace
}  // namespace selp::automata
