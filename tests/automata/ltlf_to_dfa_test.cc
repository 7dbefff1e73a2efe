#include "selp/automata/ltlf_to_dfa.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "selp/automata/alphabet.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/ltl/trace_eval.h"

#include "support/random_formula.h"

namespace selp::automata {
namespace {

using ltl::Formula;
using ltl::FormulaFactory;

class LtlfToDfaTest : public ::testing::Test {
 protected:
  Formula Parse(const std::string& text) {
    auto f = ltl::ParseFormula(factory_, text);
    EXPECT_TRUE(f.has_value()) << text << ": " << f.error().ToString();
    return *f;
  }
  Dfa Full(const std::string& text) {
    Formula f = Parse(text);
    auto dfa = LtlfToDfa(f, Alphabet::Full(ltl::Propositions(f)).value());
    EXPECT_TRUE(dfa.has_value()) << dfa.error().ToString();
    return *dfa;
  }
  FormulaFactory factory_;
};

// Letter indices of a named trace over a full alphabet.
std::vector<std::size_t> Word(const Alphabet& alphabet,
                              const ltl::NamedTrace& trace) {
  std::vector<std::size_t> word;
  for (const auto& step : trace) {
    Letter letter = 0;
    for (const std::string& p : step) {
      letter |= Letter{1} << alphabet.PropIndex(p);
    }
    const auto& letters = alphabet.letters();
    word.push_back(static_cast<std::size_t>(
        std::find(letters.begin(), letters.end(), letter) - letters.begin()));
  }
  return word;
}

TEST_F(LtlfToDfaTest, KnownMinimalSizes) {
  // Minimal complete DFAs, rejecting sink included (docs/ltl.md §6, MONA).
  const std::vector<std::pair<std::string, std::size_t>> cases = {
      {"F(a & F b)", 3},
      {"F(a & F(b & F c))", 4},
      {"G(a -> F b)", 3},
      {"G(a -> X b)", 4},
      {"G(a -> N b)", 4},
      {"!b U a", 3},
      {"G !c & F a", 3},
      {"F a & F b & F c", 8},
      {"(a U b) & F c", 5},
      {"G(a -> X(!a U b))", 4},
      {"F(a & X X b)", 5},
      {"G F a", 2},
      {"1", 2},
      {"0", 1},
      {"X 1", 3},
      {"N 0", 3},
      {"a", 3},
  };
  for (const auto& [text, states] : cases) {
    EXPECT_EQ(Full(text).num_states(), states) << text;
  }
}

TEST_F(LtlfToDfaTest, StrongAndWeakNextDifferOnTheLastStep) {
  const Dfa strong = Full("X a");
  const Dfa weak = Full("N a");
  // The one-letter trace {}: no next step.
  EXPECT_FALSE(strong.Accepts({0}));
  EXPECT_TRUE(weak.Accepts({0}));
  EXPECT_FALSE(strong.Accepts({}));  // the empty trace is never accepted
  EXPECT_FALSE(weak.Accepts({}));
}

TEST_F(LtlfToDfaTest, AcceptanceMatchesTheDirectEvaluator) {
  std::mt19937_64 rng(20261212);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "b", "c"};
  options.max_size = 20;
  int checked = 0;
  for (int i = 0; i < 600; ++i) {
    Formula f = testing::RandomFormula(factory_, rng, options);
    auto alphabet = Alphabet::Full(options.atoms).value();
    auto dfa = LtlfToDfa(f, alphabet);
    ASSERT_TRUE(dfa.has_value()) << ltl::ToString(f);
    for (int t = 0; t < 30; ++t) {
      const auto trace =
          testing::RandomTrace(rng, options.atoms, 1 + rng() % 7);
      ASSERT_EQ(dfa->Accepts(Word(alphabet, trace)), ltl::HoldsLtlf(f, trace))
          << ltl::ToString(f);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 600 * 30);
}

TEST_F(LtlfToDfaTest, OneHotAcceptanceMatchesTheDirectEvaluator) {
  std::mt19937_64 rng(7);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "b", "c", "d"};
  options.max_size = 20;
  const auto alphabet = Alphabet::OneHot(options.atoms).value();
  for (int i = 0; i < 400; ++i) {
    Formula f = testing::RandomFormula(factory_, rng, options);
    auto dfa = LtlfToDfa(f, alphabet);
    ASSERT_TRUE(dfa.has_value());
    for (int t = 0; t < 30; ++t) {
      ltl::NamedTrace trace;
      std::vector<std::size_t> word;
      for (std::size_t n = 1 + rng() % 8; n > 0; --n) {
        word.push_back(rng() % 4);
        trace.push_back({options.atoms[word.back()]});
      }
      ASSERT_EQ(dfa->Accepts(word), ltl::HoldsLtlf(f, trace))
          << ltl::ToString(f);
    }
  }
}

// Brute-force minimality: no two states accept the same words up to a
// length that separates any two states of an n-state DFA (n - 1).
bool StatesDistinguishable(const Dfa& dfa) {
  const std::size_t n = dfa.num_states(), k = dfa.num_letters();
  // Moore refinement from scratch, independent of Hopcroft.
  std::vector<int> cls(n);
  for (std::size_t s = 0; s < n; ++s) cls[s] = dfa.IsAccepting(s) ? 1 : 0;
  for (std::size_t round = 0; round < n; ++round) {
    std::map<std::vector<int>, int> ids;
    std::vector<int> next(n);
    for (std::size_t s = 0; s < n; ++s) {
      std::vector<int> sig{cls[s]};
      for (std::size_t l = 0; l < k; ++l) sig.push_back(cls[dfa.Step(s, l)]);
      next[s] = ids.emplace(sig, static_cast<int>(ids.size())).first->second;
    }
    cls = next;
  }
  std::set<int> distinct(cls.begin(), cls.end());
  return distinct.size() == n;
}

TEST_F(LtlfToDfaTest, ResultsAreMinimalAndCanonical) {
  std::mt19937_64 rng(11);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "b"};
  options.max_size = 18;
  for (int i = 0; i < 300; ++i) {
    Formula f = testing::RandomFormula(factory_, rng, options);
    const auto alphabet = Alphabet::Full(options.atoms).value();
    auto dfa = LtlfToDfa(f, alphabet);
    ASSERT_TRUE(dfa.has_value());
    EXPECT_TRUE(StatesDistinguishable(*dfa)) << ltl::ToString(f);
    EXPECT_FALSE(dfa->IsAccepting(dfa->initial()));
    // Minimising again changes nothing, numbering included.
    auto again = Minimize(*dfa);
    ASSERT_TRUE(again.has_value());
    EXPECT_EQ(again->table(), dfa->table());
    EXPECT_EQ(again->accepting(), dfa->accepting());
  }
}

// Planning-shaped conjunctions over one-hot rooms: goals plus mission
// constraints, some of which react to every step ("not right after",
// "next"), so the translation's products skip minimisation only where
// ProductStaysMinimal proves it safe. The result must be minimal and
// accept exactly what the direct evaluator accepts.
TEST_F(LtlfToDfaTest, MissionConjunctionsOverOneHotAreMinimal) {
  const std::vector<std::string> templates = {"!B U A",
                                              "G(A -> F B)",
                                              "G(A -> N !B)",
                                              "F(A & F B)",
                                              "!B W A",
                                              "G !A",
                                              "G(A -> X B)",
                                              "F(A & X B)",
                                              "G(A -> N G !A)",
                                              "A",
                                              "X A",
                                              "G(A -> N B)",
                                              "F A & G(A -> N G !B)",
                                              "!A U (B & X !A)"};
  std::mt19937_64 rng(23);
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const std::size_t n = 3 + rng() % 4;
    std::vector<std::string> rooms;
    for (std::size_t r = 0; r < n; ++r)
      rooms.push_back("r" + std::to_string(r));
    std::string text;
    for (const std::string& r : rooms) {
      if (rng() % 3 != 0) text += (text.empty() ? "F " : " & F ") + r;
    }
    for (std::size_t c = 1 + rng() % 3; c > 0; --c) {
      std::string t = templates[rng() % templates.size()];
      const std::string a = rooms[rng() % n];
      std::string b = rooms[rng() % n];
      if (b == a) b = rooms[(std::stoi(a.substr(1)) + 1) % n];
      for (std::size_t at; (at = t.find('A')) != std::string::npos;) {
        t.replace(at, 1, a);
      }
      for (std::size_t at; (at = t.find('B')) != std::string::npos;) {
        t.replace(at, 1, b);
      }
      text += (text.empty() ? "(" : " & (") + t + ")";
    }
    Formula f = Parse(text);
    const auto alphabet = Alphabet::OneHot(rooms).value();
    auto dfa = LtlfToDfa(f, alphabet);
    ASSERT_TRUE(dfa.has_value()) << text;
    ASSERT_TRUE(StatesDistinguishable(*dfa)) << text;
    auto again = Minimize(*dfa);
    ASSERT_TRUE(again.has_value());
    ASSERT_EQ(again->num_states(), dfa->num_states()) << text;
    for (int t = 0; t < 40; ++t) {
      ltl::NamedTrace trace;
      std::vector<std::size_t> word;
      for (std::size_t len = 1 + rng() % 10; len > 0; --len) {
        word.push_back(rng() % n);
        trace.push_back({rooms[word.back()]});
      }
      ASSERT_EQ(dfa->Accepts(word), ltl::HoldsLtlf(f, trace)) << text;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 300);
}

TEST_F(LtlfToDfaTest, LazyViewAgreesWithTheMinimalDfa) {
  std::mt19937_64 rng(5);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "b", "c"};
  options.max_size = 16;
  const auto alphabet = Alphabet::OneHot(options.atoms).value();
  for (int i = 0; i < 200; ++i) {
    Formula f = testing::RandomFormula(factory_, rng, options);
    auto dfa = LtlfToDfa(f, alphabet);
    auto lazy = LazyDfa::Create(f, alphabet);
    ASSERT_TRUE(dfa.has_value());
    ASSERT_TRUE(lazy.has_value());
    for (int t = 0; t < 20; ++t) {
      State s = (*lazy)->initial(), d = dfa->initial();
      for (std::size_t n = 1 + rng() % 6; n > 0; --n) {
        const std::size_t l = rng() % alphabet.size();
        auto next = (*lazy)->Step(s, l);
        ASSERT_TRUE(next.has_value());
        s = *next;
        d = dfa->Step(d, l);
        ASSERT_EQ((*lazy)->IsAccepting(s), dfa->IsAccepting(d));
        auto live = (*lazy)->IsLive(s);
        ASSERT_TRUE(live.has_value());
        ASSERT_EQ(*live, dfa->IsLive(d)) << ltl::ToString(f);
      }
    }
  }
}

TEST_F(LtlfToDfaTest, DistancesAndSink) {
  const Dfa dfa = Full("F(a & F b)");
  EXPECT_EQ(dfa.DistanceToAccepting(dfa.initial()), 1);  // {a, b} at once
  ASSERT_FALSE(dfa.sink().has_value());                  // nothing is ever lost
  const Dfa avoid = Full("G !a & F b");
  ASSERT_TRUE(avoid.sink().has_value());
  EXPECT_FALSE(avoid.IsLive(*avoid.sink()));
}

TEST_F(LtlfToDfaTest, DroneSizedTaskOverOneHotRooms) {
  // 12 rooms, visit all, plus ordering constraints (DroneNav scale).
  std::vector<std::string> rooms;
  std::string text;
  for (int i = 0; i < 12; ++i) {
    rooms.push_back("room_" + std::to_string(i));
    text += (i ? " & F " : "F ") + rooms.back();
  }
  text += " & (!room_1 U room_0) & (!room_3 U room_2) & G(room_4 -> F room_5)";
  text += " & (!room_7 U room_6) & G(room_8 -> N G !room_8)";
  Formula f = Parse(text);
  auto dfa = LtlfToDfa(f, Alphabet::OneHot(rooms).value());
  ASSERT_TRUE(dfa.has_value()) << dfa.error().ToString();
  EXPECT_TRUE(dfa->IsLive(dfa->initial()));
  EXPECT_GT(dfa->num_states(), 1000u);
  // Visiting the rooms in index order is a valid plan.
  std::vector<std::size_t> plan;
  for (std::size_t i = 0; i < 12; ++i) plan.push_back(i);
  EXPECT_TRUE(dfa->Accepts(plan));
  std::swap(plan[0], plan[1]);  // room_1 before room_0
  EXPECT_FALSE(dfa->Accepts(plan));
}

TEST_F(LtlfToDfaTest, BudgetIsEnforced) {
  Formula f = Parse("F a & F b & F c & F d & F e & F f & F g & F h");
  Budget budget;
  budget.max_states = 100;
  auto dfa = LtlfToDfa(f, Alphabet::Full(ltl::Propositions(f)).value(), budget);
  ASSERT_FALSE(dfa.has_value());
  EXPECT_EQ(dfa.error().reason, "automata.budget_exceeded");
  EXPECT_EQ(dfa.error().code, ErrorCode::kInvalidArgument);
}

TEST_F(LtlfToDfaTest, DeadlineIsEnforced) {
  // 2^16 letters and an exponential automaton: would take far too long.
  std::string text;
  for (int i = 0; i < 16; ++i) {
    text += (i ? " & F(p" : "F(p") + std::to_string(i) + " & X p" +
            std::to_string((i + 1) % 16) + ")";
  }
  Formula f = Parse(text);
  Budget budget;
  budget.stop = StopToken::WithTimeout(std::chrono::milliseconds(50));
  const auto start = std::chrono::steady_clock::now();
  auto dfa = LtlfToDfa(f, Alphabet::Full(ltl::Propositions(f)).value(), budget);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  ASSERT_FALSE(dfa.has_value());
  EXPECT_EQ(dfa.error().code, ErrorCode::kDeadlineExceeded);
  EXPECT_LT(elapsed, std::chrono::seconds(5));
}

// A formula (or conjunct) over fewer propositions than the alphabet is
// translated over the letters as its propositions see them and read back
// over the whole alphabet: the same minimal, canonical DFA.
TEST_F(LtlfToDfaTest, AlphabetsWiderThanTheFormula) {
  std::mt19937_64 rng(31);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "c"};
  options.max_size = 16;
  const std::vector<std::string> props = {"a", "b", "c", "d"};
  const auto full = Alphabet::Full(props).value();
  const auto onehot = Alphabet::OneHot(props).value();
  for (int i = 0; i < 200; ++i) {
    Formula f = testing::RandomFormula(factory_, rng, options);
    auto narrow = LtlfToDfa(f, Alphabet::Full(options.atoms).value());
    ASSERT_TRUE(narrow.has_value());
    for (const Alphabet* alphabet : {&full, &onehot}) {
      auto dfa = LtlfToDfa(f, *alphabet);
      ASSERT_TRUE(dfa.has_value()) << ltl::ToString(f);
      ASSERT_TRUE(StatesDistinguishable(*dfa)) << ltl::ToString(f);
      auto again = Minimize(*dfa);
      ASSERT_TRUE(again.has_value());
      EXPECT_EQ(again->table(), dfa->table()) << ltl::ToString(f);
      if (alphabet == &full) {
        EXPECT_EQ(dfa->num_states(), narrow->num_states()) << ltl::ToString(f);
      }
      for (int t = 0; t < 20; ++t) {
        ltl::NamedTrace trace;
        std::vector<std::size_t> word;
        for (std::size_t n = 1 + rng() % 7; n > 0; --n) {
          word.push_back(rng() % alphabet->size());
          trace.push_back(alphabet->Names(alphabet->letters()[word.back()]));
        }
        ASSERT_EQ(dfa->Accepts(word), ltl::HoldsLtlf(f, trace))
            << ltl::ToString(f);
      }
    }
  }
}

// Issue 15's attack: eight independent conjuncts over a full alphabet of 16
// propositions. Each conjunct's DFA is small, but their product has about
// 9^8 states; its size is known from the parts, so the budget refuses it
// before any product table is filled.
TEST_F(LtlfToDfaTest, IndependentProductOverBudgetIsRefusedFromItsParts) {
  std::string text;
  std::vector<std::string> props;
  for (int i = 0; i < 8; ++i) {
    const std::string p = "p" + std::to_string(i), q = "q" + std::to_string(i);
    text += (i ? " & F(" : "F(") + p + " & X(X(X(" + q + "))))";
    props.push_back(p);
    props.push_back(q);
  }
  Formula f = Parse(text);
  auto dfa = LtlfToDfa(f, Alphabet::Full(props).value());
  ASSERT_FALSE(dfa.has_value());
  EXPECT_EQ(dfa.error().reason, "automata.budget_exceeded");
  // Two of the conjuncts fit, and their product is exactly the count.
  auto two = LtlfToDfa(Parse("F(p0 & X(X(X(q0)))) & F(p1 & X(X(X(q1))))"),
                       Alphabet::Full(props).value());
  ASSERT_TRUE(two.has_value()) << two.error().ToString();
  auto one = LtlfToDfa(Parse("F(p0 & X(X(X(q0))))"),
                       Alphabet::Full({"p0", "q0"}).value());
  ASSERT_TRUE(one.has_value());
  // No dead state (F can always still be met): every pair is a state.
  EXPECT_EQ(two->num_states(), one->num_states() * one->num_states());
}

// The count before a product refuses only what building it would: X^3 a
// and X^3 b move in step, so few of their state pairs are reachable, and a
// budget below the pairs but above the reachable ones still builds it.
TEST_F(LtlfToDfaTest, ProductCountedBeforeItIsBuiltStillBuildsWhatFits) {
  Formula f = Parse("X(X(X(a))) & X(X(X(b)))");
  const auto alphabet = Alphabet::Full({"a", "b"}).value();
  auto unbounded = LtlfToDfa(f, alphabet);
  auto one = LtlfToDfa(Parse("X(X(X(a)))"), alphabet);
  ASSERT_TRUE(unbounded.has_value() && one.has_value());
  Budget budget;
  budget.max_states = unbounded->num_states() + 1;
  ASSERT_GT(one->num_states() * one->num_states(), budget.max_states);
  auto bounded = LtlfToDfa(f, alphabet, budget);
  ASSERT_TRUE(bounded.has_value()) << bounded.error().ToString();
  EXPECT_EQ(bounded->table(), unbounded->table());
  budget.max_states = 2;
  auto refused = LtlfToDfa(f, alphabet, budget);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error().reason, "automata.budget_exceeded");
}

TEST_F(LtlfToDfaTest, MissingPropositionsAreFalse) {
  Formula f = Parse("F a | G b");
  auto dfa = LtlfToDfa(f, Alphabet::OneHot({"a", "c"}).value());
  ASSERT_TRUE(dfa.has_value());
  EXPECT_TRUE(dfa->Accepts({0}));   // a
  EXPECT_FALSE(dfa->Accepts({1}));  // c: b never holds
}

TEST_F(LtlfToDfaTest, AlphabetValidation) {
  EXPECT_FALSE(Alphabet::OneHot({"a", "a"}).has_value());
  EXPECT_FALSE(Alphabet::Full(std::vector<std::string>(20, "")).has_value());
  std::vector<std::string> many;
  for (int i = 0; i < 17; ++i) many.push_back("p" + std::to_string(i));
  auto too_big = Alphabet::Full(many);
  ASSERT_FALSE(too_big.has_value());
  EXPECT_EQ(too_big.error().reason, "automata.budget_exceeded");
  EXPECT_FALSE(Alphabet::Explicit({"a"}, {0, 0}).has_value());
  EXPECT_FALSE(Alphabet::Explicit({"a"}, {4}).has_value());
  EXPECT_TRUE(Alphabet::Explicit({"a", "b"}, {1, 2, 3}).has_value());
}

}  // namespace
}  // namespace selp::automata
