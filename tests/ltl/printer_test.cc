#include "selp/ltl/printer.h"

#include <algorithm>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "selp/ltl/formula.h"
#include "selp/ltl/parser.h"

#include "support/test_data.h"

namespace selp::ltl {
namespace {

using selp::testing::DataDir;
using selp::testing::ReadJsonl;

Formula MustParse(FormulaFactory& ff, std::string_view text) {
  auto r = ParseFormula(ff, text);
  EXPECT_TRUE(r.has_value())
      << "'" << text << "': " << (r ? "" : r.error().ToString());
  return r ? *r : ff.False();
}

// Spot-style print of the parse of `text`.
std::string Reprint(std::string_view text,
                    PrintStyle style = PrintStyle::kSpot) {
  FormulaFactory ff;
  return ToString(MustParse(ff, text), style);
}

// Random formulas over a few atoms (some of them awkward to print) and
// every operator, with at most `size` nodes.
class RandomFormulas {
 public:
  RandomFormulas(FormulaFactory& ff, std::uint32_t seed)
      : ff_(ff), rng_(seed) {}

  Formula Make(int size) {
    if (size <= 1) return Leaf();
    const int pick = Uniform(0, 15);
    if (pick <= 4) {
      const Formula f = Make(size - 1);
      switch (pick) {
        case 0:
          return ff_.Not(f);
        case 1:
          return ff_.Next(f);
        case 2:
          return ff_.WeakNext(f);
        case 3:
          return ff_.Finally(f);
        default:
          return ff_.Globally(f);
      }
    }
    if (pick <= 6) {
      // n-ary with 2 to 4 operands.
      std::vector<Formula> args;
      const int n = std::min(Uniform(2, 4), std::max(2, size - 1));
      for (int i = 0; i < n; ++i) args.push_back(Make((size - 1) / n));
      return pick == 5 ? ff_.And(std::move(args)) : ff_.Or(std::move(args));
    }
    const int left = Uniform(1, std::max(1, size - 2));
    const Formula a = Make(left), b = Make(size - 1 - left);
    switch (pick) {
      case 7:
        return ff_.Xor(a, b);
      case 8:
        return ff_.Implies(a, b);
      case 9:
        return ff_.Equiv(a, b);
      case 10:
        return ff_.Until(a, b);
      case 11:
        return ff_.Release(a, b);
      case 12:
        return ff_.WeakUntil(a, b);
      case 13:
        return ff_.StrongRelease(a, b);
      default:
        return ff_.And(a, ff_.Or(b, a));
    }
  }

 private:
  Formula Leaf() {
    static const std::vector<std::string> kAtoms = {
        "a",   "b",    "c",   "d", "e",     "a",   "b",     "c",    "d", "e",
        "X0",  "F1",   "a b", "N", "Na",    "NFa", "alse",  "ALSE", "U", "Ub",
        "xor", "true", "WX",  "i", "\"q\\", "GFa", "x.y_z", "1a"};
    const int pick = Uniform(0, static_cast<int>(kAtoms.size()) + 1);
    if (pick == static_cast<int>(kAtoms.size())) return ff_.True();
    if (pick > static_cast<int>(kAtoms.size())) return ff_.False();
    return ff_.Atom(kAtoms[pick]);
  }

  int Uniform(int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng_);
  }

  FormulaFactory& ff_;
  std::mt19937 rng_;
};

TEST(LtlPrinterTest, SpotStyle) {
  const std::map<std::string, std::string> cases = {
      {"a & b", "a & b"},
      {"a -> b", "a -> b"},
      {"a xor b", "a xor b"},
      {"a <-> b", "a <-> b"},
      {"a U b", "a U b"},
      {"a W b", "a W b"},
      {"a V b", "a R b"},
      {"a M b", "a M b"},
      {"!a", "!a"},
      {"G F a", "GFa"},
      {"X (a | b)", "X(a | b)"},
      {"!X c", "!Xc"},
      {"F !a", "F!a"},
      {"a & b | c", "c | (a & b)"},
      // Spot prints `(ad xor af) | (ab & ac)`: the same up to operand order.
      {"ab & ac | ad ^ af", "(ab & ac) | (ad xor af)"},
      {"a U b U c", "a U (b U c)"},
      {"(a U b) U c", "(a U b) U c"},
      {"a & b U c", "a & (b U c)"},
      {"a U b & c", "c & (a U b)"},
      {"F a U b", "Fa U b"},
      {"!(a & b)", "!(a & b)"},
      {"Xb & a & Fc & d", "a & d & Xb & Fc"},
      {"true", "1"},
      {"false", "0"},
      {"X(1)", "X(1)"},
      {"X0", "\"X0\""},
      {"\"a b\"", "\"a b\""},
      {"X\"X\"", "X\"X\""},
      {"FX100", "F\"X100\""},
      {"FINISHED", "FINISHED"},
      {R"("\"quoted\"")", R"("\"quoted\"")"},
      {R"("a\\b")", R"("a\\b")"},
      {"\"N\"", "\"N\""},
      {"\"WX\"", "\"WX\""},
      {"\"NFa\"", "\"NFa\""},
      {"Na", "Na"},
      {"\"True\"", "\"True\""},
      {"\"xor\"", "\"xor\""},
      {"\"U\"", "\"U\""},
      {"Ub", "Ub"},
      {"F \"alse\"", "F\"alse\""},
      {"G alse", "Galse"},
      // The weak next: a space, or parentheses where needed.
      {"N a", "N a"},
      {"N F a", "N Fa"},
      {"N N a", "N N a"},
      {"N !a", "N !a"},
      {"N (a | b)", "N(a | b)"},
      {"N 0", "N(0)"},
      {"N \"a b\"", "N \"a b\""},
      {"X N a", "XN a"},
  };
  for (const auto& [input, want] : cases) {
    EXPECT_EQ(Reprint(input), want) << input;
  }
}

TEST(LtlPrinterTest, FullParens) {
  const std::map<std::string, std::string> cases = {
      {"a & b", "(a) & (b)"},
      {"!a", "!(a)"},
      {"GFa", "G(F(a))"},
      {"a | b xor c", "(a) | ((b) xor (c))"},
      {"!a U b", "(!(a)) U (b)"},
      {"a", "a"},
      {"1", "1"},
      {"a W 0", "(a) W (0)"},
      {"X0", "\"X0\""},
      {"FX100", "F(\"X100\")"},
      {"N a", "N(a)"},
      {"x1 & Xx1", "(x1) & (X(x1))"},
  };
  for (const auto& [input, want] : cases) {
    EXPECT_EQ(Reprint(input, PrintStyle::kFullParens), want) << input;
  }
}

TEST(LtlPrinterTest, SpinStyle) {
  const std::map<std::string, std::string> cases = {
      {"a & b", "(a) && (b)"},
      {"a | b | c", "(a) || (b) || (c)"},
      {"!a", "!(a)"},
      {"G F a", "[](<>(a))"},
      {"X a", "X(a)"},
      {"N a", "X(a)"},
      {"a -> b", "(a) -> (b)"},
      {"a <-> b", "(a) <-> (b)"},
      {"a U b", "(a) U (b)"},
      {"a R b", "(a) V (b)"},
      {"a W b", "((a) U (b)) || [](a)"},
      {"a M b", "(b) U ((a) && (b))"},
      {"a xor b", "!((a) <-> (b))"},
      {"1 U a", "(true) U (a)"},
      {"0 R a", "(false) V (a)"},
      {"true", "true"},
  };
  for (const auto& [input, want] : cases) {
    EXPECT_EQ(Reprint(input, PrintStyle::kSpin), want) << input;
  }
}

TEST(LtlPrinterTest, LbtStyle) {
  const std::map<std::string, std::string> cases = {
      {"p0 & p1", "& p0 p1"},
      {"p1 & p0 & p2", "& & p0 p1 p2"},
      {"p0 | p1 xor p2", "| p0 ^ p1 p2"},
      {"p0 -> p1 <-> p2", "i p0 e p1 p2"},
      {"G F p0", "G F p0"},
      {"X p0 & N p1", "& X p0 X p1"},
      {"!p0 U p1", "U ! p0 p1"},
      {"p0 R p1", "V p0 p1"},
      {"p0 W p1", "| U p0 p1 G p0"},
      {"p0 M p1", "U p1 & p0 p1"},
      {"1 U p0", "U t p0"},
      {"0 R p0", "V f p0"},
  };
  for (const auto& [input, want] : cases) {
    EXPECT_EQ(Reprint(input, PrintStyle::kLbt), want) << input;
  }
}

TEST(LtlPrinterTest, IsBareAtom) {
  for (std::string_view s : {"a", "A", "_x", ".b.", "a.b_c", "p11011", "Na",
                             "North", "Ub", "UFXp", "WXa", "i", "e", "M2"}) {
    EXPECT_TRUE(IsBareAtom(s)) << s;
  }
  for (std::string_view s :
       {"",    "X0",  "F1",  "G2x", "Fa", "X",   "GFa", "true", "FALSE",
        "xor", "U",   "R",   "W",   "M",  "V",   "N",   "WX",   "NFa",
        "NXa", "NGa", "NNa", "a b", "1a", "a-b", "é",   "\"a\""}) {
    EXPECT_FALSE(IsBareAtom(s)) << s;
  }
}

TEST(LtlPrinterTest, RandomRoundTrip) {
  FormulaFactory ff;
  RandomFormulas gen(ff, 20240611);
  int checked = 0;
  for (int i = 0; i < 5000; ++i) {
    const Formula f = gen.Make(1 + i % 30);
    for (PrintStyle style : {PrintStyle::kSpot, PrintStyle::kFullParens}) {
      const std::string text = ToString(f, style);
      EXPECT_EQ(text, ToString(f, style));  // deterministic
      auto back = ParseFormula(ff, text, {Syntax::kInfix});
      ASSERT_TRUE(back.has_value()) << text << ": " << back.error().ToString();
      EXPECT_EQ(*back, f) << text << " re-parses as " << ToString(*back);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10000);
}

TEST(LtlPrinterTest, SameTextInAnotherFactory) {
  FormulaFactory ff1, ff2;
  RandomFormulas gen1(ff1, 7), gen2(ff2, 7);
  // Make unrelated nodes first in ff2 so node ids differ.
  RandomFormulas noise(ff2, 99);
  for (int i = 0; i < 100; ++i) noise.Make(20);
  for (int i = 0; i < 500; ++i) {
    const Formula f1 = gen1.Make(1 + i % 30), f2 = gen2.Make(1 + i % 30);
    EXPECT_EQ(ToString(f1), ToString(f2));
    EXPECT_EQ(ToString(ff2.Import(f1)), ToString(f1));
  }
}

std::string Replace(std::string s, std::string_view from, std::string_view to) {
  for (std::size_t at = s.find(from); at != std::string::npos;
       at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

std::string SortedChars(std::string s) {
  std::sort(s.begin(), s.end());
  return s;
}

// How our print of Spot's print differs from Spot's print.
std::string Difference(const std::string& ours, const std::string& spot) {
  if (ours == spot) return "";
  // Spot's strong next is X[!]; ours is X (and X 1 needs parentheses, as
  // X1 is an atom). Spot keeps X(0) (its X is weak), our strong X folds it.
  const std::string strong =
      Replace(Replace(spot, "X[!]1", "X(1)"), "X[!]", "X");
  if (spot == "X(0)" || spot == "X((0))") return ours == "0" ? "X(0)" : "?";
  if (ours == strong) return "strong next";
  // Same characters, other arrangement: n-ary operands are sorted
  // structurally by us and by creation order by Spot.
  if (SortedChars(ours) == SortedChars(strong)) return "operand order";
  return "?";
}

TEST(LtlPrinterTest, DataRowsRoundTripAndMatchSpot) {
  FormulaFactory ff;
  int rows = 0;
  std::map<std::string, int> differences, full_differences;
  for (const char* file :
       {"ltl/spot_syntax_cases.jsonl", "ltl/spot_syntax_probes.jsonl"}) {
    for (const auto& row : ReadJsonl(DataDir() / file)) {
      if (row["status"] != "ok") continue;
      auto parsed = ParseFormula(ff, row["input"].get<std::string>());
      if (!parsed) continue;  // SERE/PSL rows (see parser_test)
      ++rows;
      for (PrintStyle style : {PrintStyle::kSpot, PrintStyle::kFullParens}) {
        const std::string text = ToString(*parsed, style);
        auto back = ParseFormula(ff, text);
        ASSERT_TRUE(back.has_value()) << text;
        EXPECT_EQ(*back, *parsed) << text;
      }
      // Spot's own print, re-printed by us.
      const std::string spot = row["spot_2_12_1_prints"];
      const Formula f = MustParse(ff, spot);
      const std::string diff = Difference(ToString(f), spot);
      EXPECT_NE(diff, "?") << spot << " vs ours " << ToString(f);
      ++differences[diff];
      if (row.contains("spot_2_12_1_full_parens")) {
        const std::string full = row["spot_2_12_1_full_parens"];
        const std::string d =
            Difference(ToString(f, PrintStyle::kFullParens), full);
        EXPECT_NE(d, "?") << full << " vs ours "
                          << ToString(f, PrintStyle::kFullParens);
        ++full_differences[d];
      }
    }
  }
  EXPECT_EQ(rows, 259);
  EXPECT_EQ(differences[""], 238);
  EXPECT_EQ(differences["operand order"], 10);
  EXPECT_EQ(differences["strong next"], 10);
  EXPECT_EQ(differences["X(0)"], 1);
  EXPECT_EQ(full_differences[""], 160);
  EXPECT_EQ(full_differences["strong next"], 5);
  EXPECT_EQ(full_differences["X(0)"], 1);
}

TEST(LtlPrinterTest, DeepFormulas) {
  FormulaFactory ff;
  Formula f = ff.Atom("a");
  Formula g = ff.Atom("a");
  for (int i = 0; i < 10000; ++i) {
    f = i % 2 ? ff.Next(f) : ff.Finally(ff.Not(f));
    g = ff.Until(ff.Atom("b"), g);
  }
  for (Formula h : {f, g}) {
    for (PrintStyle style : {PrintStyle::kSpot, PrintStyle::kFullParens,
                             PrintStyle::kSpin, PrintStyle::kLbt}) {
      EXPECT_GT(ToString(h, style).size(), 10000u);
    }
  }
  ParseOptions options;
  options.max_depth = 100000;
  options.max_length = 10u << 20;
  auto back = ParseFormula(ff, ToString(g), options);
  ASSERT_TRUE(back.has_value()) << back.error().ToString();
  EXPECT_EQ(*back, g);
}

TEST(PrinterTest, ToStringWithinStopsEarly) {
  FormulaFactory ff;
  const Formula a = ff.Atom("a");
  EXPECT_EQ(ToStringWithin(ff.And(a, ff.Next(a)), 7), "a & Xa");
  EXPECT_EQ(ToStringWithin(ff.And(a, ff.Next(a)), 6), "a & Xa");
  EXPECT_EQ(ToStringWithin(ff.And(a, ff.Next(a)), 5), std::nullopt);
  // A tree of 2^60 leaves in a formula of about 120 nodes: refused, not
  // printed.
  Formula f = a;
  for (int i = 0; i < 60; ++i) f = ff.Until(f, ff.Next(f));
  EXPECT_EQ(ToStringWithin(f, 1u << 20), std::nullopt);
  EXPECT_EQ(ToStringWithin(f, 1u << 20, PrintStyle::kLbt), std::nullopt);
}

}  // namespace
}  // namespace selp::ltl
