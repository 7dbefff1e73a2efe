#include "selp/ltl/formula.h"

#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"

namespace selp::ltl {
namespace {

Formula MustParse(FormulaFactory& ff, std::string_view text) {
  auto r = ParseFormula(ff, text);
  EXPECT_TRUE(r.has_value())
      << "'" << text << "': " << (r ? "" : r.error().ToString());
  return r ? *r : ff.False();
}

TEST(LtlFormulaTest, HashConsing) {
  FormulaFactory ff;
  const Formula a = ff.Atom("a"), b = ff.Atom("b"), c = ff.Atom("c");
  EXPECT_EQ(ff.Atom("a"), a);
  EXPECT_EQ(ff.And(a, b), ff.And(b, a));
  EXPECT_EQ(ff.Or({c, a, b}), ff.Or({b, c, a}));
  EXPECT_EQ(ff.Until(a, ff.Next(b)), ff.Until(ff.Atom("a"), ff.Next(b)));
  EXPECT_NE(ff.Until(a, b), ff.Until(b, a));
  // Flattening: a & (b & c) is one node with three children.
  const Formula flat = ff.And(a, ff.And(b, c));
  EXPECT_EQ(flat, ff.And({a, b, c}));
  EXPECT_EQ(flat, ff.And(ff.And(a, b), c));
  EXPECT_EQ(flat.num_children(), 3u);
  EXPECT_EQ(ff.And({a, a, b}), ff.And(a, b));
  // Equal structure, equal hash (across factories too).
  FormulaFactory other;
  EXPECT_EQ(MustParse(other, "G(a -> F b)").hash(),
            MustParse(ff, "G(a -> F b)").hash());
  const std::size_t before = ff.num_nodes();
  (void)MustParse(ff, "b & a");
  EXPECT_EQ(ff.num_nodes(), before);
}

TEST(LtlFormulaTest, TrivialIdentities) {
  FormulaFactory ff;
  const std::vector<std::pair<std::string, std::string>> folded = {
      {"!!a", "a"},     {"a & a", "a"},    {"a | a", "a"},   {"0 & a", "0"},
      {"1 & a", "a"},   {"1 | a", "1"},    {"0 | a", "a"},   {"a xor a", "0"},
      {"a xor 0", "a"}, {"a xor 1", "!a"}, {"a <-> a", "1"}, {"a <-> 0", "!a"},
      {"a -> a", "1"},  {"1 -> a", "a"},   {"0 -> a", "1"},  {"a -> 1", "1"},
      {"a -> 0", "!a"}, {"F F a", "F a"},  {"G G a", "G a"}, {"F 1", "1"},
      {"F 0", "0"},     {"G 0", "0"},      {"G 1", "1"},     {"X 0", "0"},
      {"N 1", "1"},     {"a U 1", "1"},    {"a U 0", "0"},   {"0 U a", "a"},
      {"a U a", "a"},   {"a R 0", "0"},    {"1 R a", "a"},   {"a R 1", "1"},
      {"a W 1", "1"},   {"0 W a", "a"},    {"1 W a", "1"},   {"a M 0", "0"},
      {"0 M a", "0"},   {"1 M a", "a"},    {"!1", "0"},
  };
  for (const auto& [text, want] : folded) {
    EXPECT_EQ(MustParse(ff, text), MustParse(ff, want)) << text;
  }
  // Kept as they are (not trivial, or not valid on finite traces).
  for (std::string_view text : {"X 1", "N 0", "1 U a", "a W 0", "a M 1",
                                "0 R a", "a | !a", "a & !a", "X a & N a"}) {
    const Formula f = MustParse(ff, text);
    EXPECT_FALSE(f.is_constant()) << text;
    EXPECT_NE(f.op(), Op::kAtom) << text;
  }
  EXPECT_EQ(MustParse(ff, "X 1").op(), Op::kNext);
  EXPECT_EQ(MustParse(ff, "N 0").op(), Op::kWeakNext);
  EXPECT_EQ(MustParse(ff, "1 U a").op(), Op::kUntil);
  EXPECT_EQ(MustParse(ff, "a W 0").op(), Op::kWeakUntil);
  EXPECT_EQ(MustParse(ff, "a M 1").op(), Op::kStrongRelease);
}

TEST(LtlFormulaTest, OrderDoesNotDependOnCreationOrder) {
  const std::vector<std::string> texts = {
      "Xb & a & Fc & d",           "G(d & e) | FG(Xf | !c) | h | i",
      "b & !Xc & e & (f | g)",     "(a U b) & (c R d) & !e & e",
      "z | y | x | Gw | X(v & u)", "F(a & b) & F(b & a) & G!c"};
  FormulaFactory forward, backward;
  // Pollute `backward` with the subformulas in another order first.
  for (auto it = texts.rbegin(); it != texts.rend(); ++it) {
    (void)MustParse(backward, "!(" + *it + ")");
    (void)MustParse(backward, "c & b & a & e");
  }
  for (const std::string& t : texts) {
    EXPECT_EQ(ToString(MustParse(forward, t)), ToString(MustParse(backward, t)))
        << t;
  }
  EXPECT_EQ(ToString(MustParse(forward, "Xb & a & Fc & d")), "a & d & Xb & Fc");
  EXPECT_EQ(ToString(MustParse(forward, "b & !Xc & e & (f | g)")),
            "b & e & (f | g) & !Xc");
}

TEST(LtlFormulaTest, ImportBetweenFactories) {
  FormulaFactory a, b;
  for (std::string_view text : {"G(a -> F b)", "(a U b) W (c M !d)",
                                "X 1 & N 0", "\"x y\" xor z", "1", "p"}) {
    const Formula f = MustParse(a, text);
    const Formula g = b.Import(f);
    EXPECT_EQ(g, MustParse(b, text)) << text;
    EXPECT_EQ(ToString(g), ToString(f));
    EXPECT_EQ(g.hash(), f.hash());
    EXPECT_EQ(a.Import(g), f);
  }
}

TEST(LtlFormulaTest, ConcurrentConstructionSharesNodes) {
  FormulaFactory ff;
  const std::vector<std::string> texts = {
      "G(a -> F b)", "a U (b U c)", "F a & F b & F c & F d & F h",
      "G(request -> X(!grant U ack))", "(a | b) & (c | d) & X(e W f)"};
  constexpr int kThreads = 4;
  std::vector<std::vector<Formula>> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 200; ++rep) {
        for (std::size_t i = 0; i < texts.size(); ++i) {
          // Each thread walks the list from a different start.
          const std::string& text = texts[(i + t) % texts.size()];
          auto r = ParseFormula(ff, text);
          if (rep == 0) results[t].push_back(r ? *r : Formula());
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    for (std::size_t i = 0; i < texts.size(); ++i) {
      const Formula mine =
          results[t][(texts.size() - t % texts.size() + i) % texts.size()];
      ASSERT_FALSE(mine.is_null());
      EXPECT_EQ(mine, results[0][i]) << texts[i];
    }
  }
}

TEST(LtlFormulaTest, Propositions) {
  FormulaFactory ff;
  EXPECT_EQ(Propositions(MustParse(ff, "G(b -> F a) & (c U b) & X \"x y\"")),
            (std::vector<std::string>{"a", "b", "c", "x y"}));
  EXPECT_TRUE(Propositions(MustParse(ff, "1 U 0 | X 1")).empty());
  EXPECT_TRUE(MentionsAtom(MustParse(ff, "a U b"), "b"));
  EXPECT_FALSE(MentionsAtom(MustParse(ff, "a U b"), "c"));
}

TEST(LtlFormulaTest, HeightAndBoolean) {
  FormulaFactory ff;
  EXPECT_EQ(MustParse(ff, "a").height(), 1u);
  EXPECT_EQ(MustParse(ff, "a & (b | !c)").height(), 4u);
  EXPECT_TRUE(MustParse(ff, "a & (b | !c) -> d").is_boolean());
  EXPECT_FALSE(MustParse(ff, "a & X b").is_boolean());
}

}  // namespace
}  // namespace selp::ltl
