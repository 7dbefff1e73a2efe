#include "selp/ltl/parser.h"

#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "selp/ltl/formula.h"
#include "selp/ltl/printer.h"

#include "support/test_data.h"

namespace selp::ltl {
namespace {

using selp::testing::DataDir;
using selp::testing::ReadJsonl;

// Parses `text`, failing the test (and returning null) on error.
Formula MustParse(FormulaFactory& ff, std::string_view text,
                  Syntax syntax = Syntax::kAuto) {
  ParseOptions options;
  options.syntax = syntax;
  auto r = ParseFormula(ff, text, options);
  EXPECT_TRUE(r.has_value())
      << "'" << text << "': " << (r ? "" : r.error().ToString());
  return r ? *r : Formula();
}

// The reason of the parse error of `text` ("" if it parses).
std::string ReasonOf(FormulaFactory& ff, std::string_view text,
                     Syntax syntax = Syntax::kAuto) {
  ParseOptions options;
  options.syntax = syntax;
  auto r = ParseFormula(ff, text, options);
  return r ? "" : r.error().reason;
}

Error ErrorOf(FormulaFactory& ff, std::string_view text,
              const ParseOptions& options = {}) {
  auto r = ParseFormula(ff, text, options);
  EXPECT_FALSE(r.has_value()) << "'" << text << "' parsed";
  return r ? Error{} : r.error();
}

TEST(LtlParserTest, BuildsTheExpectedNodes) {
  FormulaFactory ff;
  const Formula a = ff.Atom("a"), b = ff.Atom("b"), c = ff.Atom("c");
  EXPECT_EQ(MustParse(ff, "a"), a);
  EXPECT_EQ(MustParse(ff, "!a"), ff.Not(a));
  EXPECT_EQ(MustParse(ff, "a & b"), ff.And(a, b));
  EXPECT_EQ(MustParse(ff, "a | b | c"), ff.Or({a, b, c}));
  EXPECT_EQ(MustParse(ff, "a xor b"), ff.Xor(a, b));
  EXPECT_EQ(MustParse(ff, "a -> b"), ff.Implies(a, b));
  EXPECT_EQ(MustParse(ff, "a <-> b"), ff.Equiv(a, b));
  EXPECT_EQ(MustParse(ff, "X a"), ff.Next(a));
  EXPECT_EQ(MustParse(ff, "X[!] a"), ff.Next(a));
  EXPECT_EQ(MustParse(ff, "N a"), ff.WeakNext(a));
  EXPECT_EQ(MustParse(ff, "WX a"), ff.WeakNext(a));
  EXPECT_EQ(MustParse(ff, "F a"), ff.Finally(a));
  EXPECT_EQ(MustParse(ff, "G a"), ff.Globally(a));
  EXPECT_EQ(MustParse(ff, "a U b"), ff.Until(a, b));
  EXPECT_EQ(MustParse(ff, "a W b"), ff.WeakUntil(a, b));
  EXPECT_EQ(MustParse(ff, "a R b"), ff.Release(a, b));
  EXPECT_EQ(MustParse(ff, "a V b"), ff.Release(a, b));
  EXPECT_EQ(MustParse(ff, "a M b"), ff.StrongRelease(a, b));
  EXPECT_EQ(MustParse(ff, "1"), ff.True());
  EXPECT_EQ(MustParse(ff, "0"), ff.False());
}

TEST(LtlParserTest, Synonyms) {
  FormulaFactory ff;
  const std::map<std::string, std::vector<std::string>> groups = {
      {"!a", {"~a", "¬a", "a=0", "!(a)", "(a)=0"}},
      {"a", {"a=1", "(a)", "((a))", "  a  ", "a /* c */", "!!a"}},
      {"a & b", {"a && b", "a /\\ b", "a * b", "a ∧ b", "a ∩ b", "b & a"}},
      {"a | b", {"a || b", "a \\/ b", "a + b", "a ∨ b", "a ∪ b"}},
      {"a xor b", {"a ^ b", "a ⊕ b"}},
      {"a -> b", {"a => b", "a --> b", "a → b", "a ⟶ b", "a ⇒ b", "a ⟹ b"}},
      {"a <-> b", {"a <=> b", "a <--> b", "a ↔ b", "a ⇔ b"}},
      {"X a", {"()a", "○a", "◯a", "X[!]a", "Ⓧa", "Xa", "X[!] a"}},
      {"F a", {"<>a", "◇a", "⋄a", "♢a", "Fa"}},
      {"G a", {"[]a", "□a", "⬜a", "◻a", "Ga"}},
      {"N a", {"WX a", "N(a)", "WX(a)"}},
      {"1", {"true", "TRUE", "True", "tRuE"}},
      {"0", {"false", "FALSE", "False"}},
  };
  for (const auto& [canonical, spellings] : groups) {
    const Formula want = MustParse(ff, canonical);
    for (const std::string& s : spellings) {
      EXPECT_EQ(MustParse(ff, s), want) << s << " vs " << canonical;
    }
  }
}

TEST(LtlParserTest, PrecedenceAndAssociativity) {
  FormulaFactory ff;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a | b xor c", "a | (b xor c)"},
      {"a xor b | c", "(a xor b) | c"},
      {"a & b xor c", "(a & b) xor c"},
      {"a xor b & c", "a xor (b & c)"},
      {"a xor b xor c", "(a xor b) xor c"},
      {"a & b U c", "a & (b U c)"},
      {"a U b & c", "(a U b) & c"},
      {"a * b U c", "a & (b U c)"},
      {"a & b * c | d", "(a & (b & c)) | d"},
      {"F a U b", "(F a) U b"},
      {"G a U b", "(G a) U b"},
      {"X a U b", "(X a) U b"},
      {"N a U b", "(N a) U b"},
      {"!a U b", "(!a) U b"},
      {"a U b U c", "a U (b U c)"},
      {"a R b R c", "a R (b R c)"},
      {"a U b R c", "a U (b R c)"},
      {"a W b M c", "a W (b M c)"},
      {"a -> b -> c", "a -> (b -> c)"},
      {"a <-> b <-> c", "a <-> (b <-> c)"},
      {"a -> b <-> c", "a -> (b <-> c)"},
      {"a <-> b -> c", "a <-> (b -> c)"},
      {"a | b -> c", "(a | b) -> c"},
      {"a -> b | c", "a -> (b | c)"},
      {"a U b -> c", "(a U b) -> c"},
      {"F a & b", "(F a) & b"},
      {"G a -> F b", "(G a) -> (F b)"},
      {"!F a", "!(F a)"},
      {"F !a", "F (!a)"},
      {"F a=0", "F (!a)"},
      {"!a=0", "a"},
      {"X a=0 U b", "(X !a) U b"},
      {"G(a -> X b) & F c", "(G (a -> (X b))) & (F c)"},
  };
  for (const auto& [text, grouped] : cases) {
    EXPECT_EQ(MustParse(ff, text), MustParse(ff, grouped)) << text;
  }
}

TEST(LtlParserTest, WordsAtomsAndOperators) {
  FormulaFactory ff;
  auto atom = [&](std::string_view n) { return ff.Atom(n); };
  EXPECT_EQ(MustParse(ff, "X0"), atom("X0"));
  EXPECT_EQ(MustParse(ff, "F1"), atom("F1"));
  EXPECT_EQ(MustParse(ff, "G2x"), atom("G2x"));
  EXPECT_EQ(MustParse(ff, "GFa"), ff.Globally(ff.Finally(atom("a"))));
  EXPECT_EQ(MustParse(ff, "FINISHED"), ff.Finally(atom("INISHED")));
  EXPECT_EQ(MustParse(ff, "Fab"), ff.Finally(atom("ab")));
  EXPECT_EQ(MustParse(ff, "FX100"), ff.Finally(atom("X100")));
  EXPECT_EQ(MustParse(ff, "Ga.b"), ff.Globally(atom("a.b")));
  EXPECT_EQ(MustParse(ff, "FALSE"), ff.False());
  EXPECT_EQ(MustParse(ff, "Ffalse"), ff.False());  // F(0) = 0
  EXPECT_EQ(MustParse(ff, "aUb"), atom("aUb"));
  EXPECT_EQ(MustParse(ff, "UFXp"), atom("UFXp"));
  EXPECT_EQ(MustParse(ff, "A"), atom("A"));
  EXPECT_EQ(MustParse(ff, "a.b_c"), atom("a.b_c"));
  EXPECT_EQ(MustParse(ff, "_x"), atom("_x"));
  EXPECT_EQ(MustParse(ff, "p=0Uq=1"), ff.Until(ff.Not(atom("p")), atom("q")));
  EXPECT_EQ(MustParse(ff, "(a)Ub"), ff.Until(atom("a"), atom("b")));
  EXPECT_EQ(MustParse(ff, "a Wb"), ff.WeakUntil(atom("a"), atom("b")));
  // N is the weak next as a whole word or before F, G, X, N.
  EXPECT_EQ(MustParse(ff, "N a"), ff.WeakNext(atom("a")));
  EXPECT_EQ(MustParse(ff, "NFa"), ff.WeakNext(ff.Finally(atom("a"))));
  EXPECT_EQ(MustParse(ff, "NXa"), ff.WeakNext(ff.Next(atom("a"))));
  EXPECT_EQ(MustParse(ff, "NN a"), ff.WeakNext(ff.WeakNext(atom("a"))));
  EXPECT_EQ(MustParse(ff, "NNa"), ff.WeakNext(atom("Na")));
  EXPECT_EQ(MustParse(ff, "North"), atom("North"));
  EXPECT_EQ(MustParse(ff, "Na"), atom("Na"));
  EXPECT_EQ(MustParse(ff, "WXa"), atom("WXa"));
  // Quoted atoms.
  EXPECT_EQ(MustParse(ff, "\"a b\""), atom("a b"));
  EXPECT_EQ(MustParse(ff, "\"X\""), atom("X"));
  EXPECT_EQ(MustParse(ff, R"("\"quoted\"")"), atom("\"quoted\""));
  EXPECT_EQ(MustParse(ff, R"("back\\slash")"), atom("back\\slash"));
  EXPECT_EQ(MustParse(ff, R"(X"X")"), ff.Next(atom("X")));
  EXPECT_EQ(MustParse(ff, "\"a<=b+c\""), atom("a<=b+c"));
  // Comments nest.
  EXPECT_EQ(MustParse(ff, "a & /* nested /* c */ */ b"),
            ff.And(atom("a"), atom("b")));
  EXPECT_EQ(MustParse(ff, "/**/a"), atom("a"));
  EXPECT_EQ(MustParse(ff, "a\t&\r\nb"), ff.And(atom("a"), atom("b")));
}

TEST(LtlParserTest, ReservedWordsAreNotOperands) {
  FormulaFactory ff;
  for (std::string_view text :
       {"xor", "U", "R", "W", "M", "V", "N", "WX", "a & U", "U a", "N & a"}) {
    EXPECT_FALSE(ParseFormula(ff, text).has_value()) << text;
  }
}

TEST(LtlParserTest, BoundedSugar) {
  FormulaFactory ff;
  const Formula a = ff.Atom("a");
  auto x = [&](Formula f, int n) {
    for (int i = 0; i < n; ++i) f = ff.Next(f);
    return f;
  };
  auto n = [&](Formula f, int k) {
    for (int i = 0; i < k; ++i) f = ff.WeakNext(f);
    return f;
  };
  EXPECT_EQ(MustParse(ff, "X[3]a"), x(a, 3));
  EXPECT_EQ(MustParse(ff, "X[3!]a"), x(a, 3));
  EXPECT_EQ(MustParse(ff, "X[0]a"), a);
  EXPECT_EQ(MustParse(ff, "X [4]a"), x(a, 4));
  const Formula f24 =
      x(ff.Or(a, ff.Next(ff.Or(a, ff.Next(a)))), 2);  // XX(a | X(a | Xa))
  for (std::string_view s : {"F[2:4]a", "F[4:2]a", "F[2..4]a", "F[2,4]a",
                             "F[2 to 4]a", "F [ 2 : 4 ] a", "F[2:4!]a"}) {
    EXPECT_EQ(MustParse(ff, s), f24) << s;
  }
  EXPECT_EQ(MustParse(ff, "G[2:4]a"),
            n(ff.And(a, ff.WeakNext(ff.And(a, ff.WeakNext(a)))), 2));
  EXPECT_EQ(MustParse(ff, "G [2..4!] a"),
            x(ff.And(a, ff.Next(ff.And(a, ff.Next(a)))), 2));
  EXPECT_EQ(MustParse(ff, "G[0:2]a"),
            ff.And(a, ff.WeakNext(ff.And(a, ff.WeakNext(a)))));
  EXPECT_EQ(MustParse(ff, "F[0:0]a"), a);
  EXPECT_EQ(MustParse(ff, "F[:1]a"), ff.Or(a, ff.Next(a)));
  for (std::string_view s : {"F[2:]a", "F[2..$]a", "F[2:inf]a", "F[2:!]a"}) {
    EXPECT_EQ(MustParse(ff, s), x(ff.Finally(a), 2)) << s;
  }
  EXPECT_EQ(MustParse(ff, "G[2:]a"), n(ff.Globally(a), 2));
  EXPECT_EQ(MustParse(ff, "G[2:!]a"), x(ff.Globally(a), 2));
  EXPECT_EQ(MustParse(ff, "X[]a"), ff.Next(ff.Globally(a)));
  EXPECT_EQ(MustParse(ff, "F[]a"), ff.Finally(ff.Globally(a)));
  EXPECT_EQ(MustParse(ff, "G[]a"), ff.Globally(a));
  EXPECT_EQ(MustParse(ff, "G [] a"), ff.Globally(a));
  EXPECT_EQ(MustParse(ff, "F[2:2]b | a"), ff.Or(a, x(ff.Atom("b"), 2)));

  for (std::string_view s :
       {"F[2]a", "G[4]a", "F[2!]a", "G[4!]a", "X[2:3]a", "X[2:4!]a", "F[a",
        "G[a", "X[a", "X[2", "F[", "G[2:.]a", "X[200000]a", "F[0:100001]a",
        "F[99999999999999999999:1]a", "F[!]a"}) {
    EXPECT_EQ(ReasonOf(ff, s), "ltl.parse.bad_bound") << s;
  }
  const Error e = ErrorOf(ff, "F[2]a");
  EXPECT_NE(e.message.find("F[n:m] expects two parameters"), std::string::npos);
  EXPECT_EQ(e.violations.at(0).span, (Span{0, 4}));
  // Bounds within range whose expansion is too deep.
  EXPECT_EQ(ReasonOf(ff, "X[20000]a"), "ltl.parse.too_deep");
  EXPECT_EQ(ReasonOf(ff, "F[0:9000]a"), "ltl.parse.too_deep");
  EXPECT_EQ(MustParse(ff, "X[100000] 0"), ff.False());  // X 0 = 0
}

TEST(LtlParserTest, ErrorReasonsAndOffsets) {
  FormulaFactory ff;
  struct Case {
    std::string text;
    std::string reason;
    Span span;
  };
  const std::vector<Case> cases = {
      {"", "empty", {0, 0}},
      {"  /* c */ ", "empty", {10, 10}},
      {"a)", "unmatched_parenthesis", {1, 2}},
      {"(a", "unclosed_parenthesis", {0, 1}},
      {"a & ((b)", "unclosed_parenthesis", {4, 5}},
      {"a U", "unexpected_end", {3, 3}},
      {"a &", "unexpected_end", {3, 3}},
      {"F", "unexpected_end", {1, 1}},
      {"G(", "unexpected_end", {2, 2}},
      {"\"unclosed", "unclosed_string", {0, 9}},
      {"a /* unclosed", "unclosed_comment", {2, 13}},
      {"a /* x /* y */", "unclosed_comment", {2, 14}},
      {"a b", "unexpected_token", {2, 3}},
      {"a U b c", "unexpected_token", {6, 7}},
      {"1a", "unexpected_token", {1, 2}},
      {"U a", "unexpected_token", {0, 1}},
      {"a !b", "unexpected_token", {2, 3}},
      {"a U U b", "missing_operand", {4, 5}},
      {"a &&& b", "missing_operand", {4, 5}},
      {"a => => b", "missing_operand", {5, 7}},
      {"(& a)", "unexpected_token", {1, 2}},
      {"a - b", "invalid_character", {2, 3}},
      {"a@b", "invalid_character", {1, 2}},
      {"#a", "invalid_character", {0, 1}},
      {"a = b", "invalid_character", {2, 3}},
      {"a & é", "invalid_character", {4, 6}},
      {"a & 2", "invalid_character", {4, 5}},
      {"\"\"", "unexpected_token", {0, 2}},
      {"{a;b}", "unsupported", {0, 1}},
      {"a |-> b", "unsupported", {2, 5}},
      {"a[*2]", "unsupported", {1, 3}},
      {"a ##1 b", "unsupported", {2, 4}},
  };
  for (const Case& c : cases) {
    const Error e = ErrorOf(ff, c.text);
    EXPECT_EQ(e.code, ErrorCode::kInvalidArgument) << c.text;
    EXPECT_EQ(e.reason, "ltl.parse." + c.reason) << c.text << ": " << e.message;
    ASSERT_EQ(e.violations.size(), 1u) << c.text;
    EXPECT_EQ(e.violations[0].span, c.span)
        << c.text << ": " << e.violations[0].span->begin << ","
        << e.violations[0].span->end << " " << e.message;
    EXPECT_NE(e.message.find("at offset " + std::to_string(c.span.begin)),
              std::string::npos)
        << e.message;
  }
  EXPECT_EQ(ErrorOf(ff, "a & (b | c))").message, "unmatched ')' at offset 11");
  EXPECT_EQ(ErrorOf(ff, "a b").message,
            "unexpected atomic proposition \"b\" at offset 2");
}

TEST(LtlParserTest, DeepNestingIsAnErrorNotACrash) {
  FormulaFactory ff;
  const std::size_t n = 100000;
  const std::string parens = std::string(n, '(') + "a" + std::string(n, ')');
  EXPECT_EQ(ReasonOf(ff, parens), "ltl.parse.too_deep");
  EXPECT_EQ(ReasonOf(ff, std::string(n, '(') + "a"), "ltl.parse.too_deep");
  EXPECT_EQ(ReasonOf(ff, std::string(n, '!') + "a"), "ltl.parse.too_deep");
  // Right-associative chains stack up operators too.
  std::string chain;
  for (std::size_t i = 0; i < n; ++i) chain += "a" + std::to_string(i) + " U ";
  EXPECT_EQ(ReasonOf(ff, chain + "b"), "ltl.parse.too_deep");
  EXPECT_EQ(ReasonOf(ff, std::string(2 * n, '&') + " a", Syntax::kPrefix),
            "ltl.parse.too_deep");
}

TEST(LtlParserTest, DepthLimitIsExact) {
  FormulaFactory ff;
  const ParseOptions defaults;
  ASSERT_EQ(defaults.max_depth, 10000u);
  auto xs = [](std::size_t k) {
    std::string s;
    for (std::size_t i = 0; i < k; ++i) s += "X ";
    return s + "a";
  };
  // k nexts over an atom: height k + 1.
  auto within = ParseFormula(ff, xs(9999));
  ASSERT_TRUE(within.has_value()) << within.error().ToString();
  EXPECT_EQ(within->height(), 10000u);
  EXPECT_EQ(ReasonOf(ff, xs(10000)), "ltl.parse.too_deep");
  EXPECT_EQ(ReasonOf(ff, xs(10000), Syntax::kPrefix), "ltl.parse.too_deep");
  ASSERT_TRUE(ParseFormula(ff, xs(9999), {Syntax::kPrefix}).has_value());
  // Negations fold, but the text still nests: 10000 pending operators are
  // accepted, 10001 are not.
  EXPECT_EQ(MustParse(ff, std::string(10000, '!') + "a"), ff.Atom("a"));
  EXPECT_EQ(ReasonOf(ff, std::string(10001, '!') + "a"), "ltl.parse.too_deep");
  EXPECT_EQ(
      MustParse(ff, std::string(10000, '(') + "a" + std::string(10000, ')')),
      ff.Atom("a"));
  EXPECT_EQ(
      ReasonOf(ff, std::string(10001, '(') + "a" + std::string(10001, ')')),
      "ltl.parse.too_deep");
  ParseOptions shallow;
  shallow.max_depth = 3;
  EXPECT_TRUE(ParseFormula(ff, "X X a", shallow).has_value());
  EXPECT_FALSE(ParseFormula(ff, "X X X a", shallow).has_value());
  EXPECT_TRUE(ParseFormula(ff, "(a U b) U (c & d)", shallow).has_value());
  EXPECT_FALSE(ParseFormula(ff, "((a U b) U c) U d", shallow).has_value());
}

TEST(LtlParserTest, LengthLimit) {
  FormulaFactory ff;
  std::string big(11u << 20, ' ');
  big[0] = 'a';
  const Error e = ErrorOf(ff, big);
  EXPECT_EQ(e.reason, "ltl.parse.too_long");
  ParseOptions small;
  small.max_length = 4;
  EXPECT_TRUE(ParseFormula(ff, "a& b", small).has_value());
  EXPECT_EQ(ErrorOf(ff, "a & b", small).reason, "ltl.parse.too_long");
}

// Nested bounded operators share subformulas: 26 bytes that would print to
// gigabytes are refused before anyone prints them.
TEST(LtlParserTest, PrintedLengthLimit) {
  FormulaFactory ff;
  const Error e = ErrorOf(ff, "G[:580] G[:580] G[:580] a");
  EXPECT_EQ(e.reason, "ltl.parse.too_long");
  EXPECT_NE(e.message.find("prints to more than"), std::string::npos)
      << e.message;
  const Formula ok = MustParse(ff, "G[:580] a");
  ParseOptions tight;
  tight.max_printed_length = ToString(ok).size();
  EXPECT_TRUE(ParseFormula(ff, "G[:580] a", tight).has_value());
  tight.max_printed_length -= 1;
  EXPECT_EQ(ErrorOf(ff, "G[:580] a", tight).reason, "ltl.parse.too_long");
  // The prefix syntax is held to the same limit.
  tight.syntax = Syntax::kPrefix;
  tight.max_printed_length = 4;
  EXPECT_FALSE(ParseFormula(ff, "& a b", tight).has_value());
  tight.max_printed_length = 5;
  EXPECT_TRUE(ParseFormula(ff, "& a b", tight).has_value());
}

TEST(LtlParserTest, LongFlatFormulaIsFast) {
  FormulaFactory ff;
  std::string text;
  std::size_t count = 0;
  while (text.size() < 900000) {
    if (count > 0) text += count % 2 ? " & " : " && ";
    text += "a" + std::to_string(count++);
  }
  // How fast is measured in bench/ (BM_ParseLongFlatFormula).
  auto r = ParseFormula(ff, text);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(r->op(), Op::kAnd);
  EXPECT_EQ(r->num_children(), count);
}

// Each level flattens into the enclosing & (or |): built once, not per level.
TEST(LtlParserTest, NestedConjunctionsAreLinear) {
  FormulaFactory ff;
  const std::size_t n = 9000;
  std::string right, left, prefix;
  for (std::size_t i = 0; i < n; ++i) {
    right += "a" + std::to_string(i) + " & (";
    left += "(";
    prefix += "& a" + std::to_string(i) + " ";
  }
  right += "z" + std::string(n, ')');
  left += "z";
  for (std::size_t i = 0; i < n; ++i) left += " | a" + std::to_string(i) + ")";
  prefix += "z";
  // Flattened into one n-ary node; the time is measured in bench/
  // (BM_ParseNestedConjunctions).
  for (const std::string& text : {right, left, prefix}) {
    auto r = ParseFormula(ff, text);
    ASSERT_TRUE(r.has_value()) << r.error().ToString();
    EXPECT_EQ(r->num_children(), n + 1);
    EXPECT_EQ(r->height(), 2u);
  }
}

TEST(LtlParserTest, PrefixNotation) {
  FormulaFactory ff;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"& F a F b", "F a & F b"},
      {"U ! b a", "!b U a"},
      {"G i a X G ! b", "G(a -> X G !b)"},
      {"& U! a b F h", "(!a U b) & F h"},
      {"G e b X a", "G(b <-> X a)"},
      {"GF a", "G F a"},
      {"&! a |! b c", "!a & (!b | c)"},
      {"!a", "!a"},
      {"G!! a", "G a"},
      {"M a b", "a M b"},
      {"W R a b N c", "(a R b) W N c"},
      {"X true", "X 1"},
      {"| 0 a", "a"},
      {"& \"x y\" b", "\"x y\" & b"},
      {"a", "a"},
  };
  for (const auto& [prefix, infix] : cases) {
    EXPECT_EQ(MustParse(ff, prefix, Syntax::kPrefix),
              MustParse(ff, infix, Syntax::kInfix))
        << prefix;
    // kAuto falls back to prefix when infix fails.
    EXPECT_EQ(MustParse(ff, prefix), MustParse(ff, infix, Syntax::kInfix))
        << prefix;
  }
  struct Bad {
    std::string text;
    std::string reason;
    Span span;
  };
  for (const Bad& c : std::vector<Bad>{
           {"& a", "unexpected_end", {3, 3}},
           {"U a b c", "unexpected_token", {6, 7}},
           {"a b", "unexpected_token", {2, 3}},
           {"F (a)", "invalid_character", {2, 3}},
           {"& Fa b", "unexpected_token", {2, 4}},
           {"xor", "unexpected_token", {0, 3}},
           {"", "empty", {0, 0}},
       }) {
    ParseOptions options;
    options.syntax = Syntax::kPrefix;
    const Error e = ErrorOf(ff, c.text, options);
    EXPECT_EQ(e.reason, "ltl.parse." + c.reason) << c.text << ": " << e.message;
    ASSERT_EQ(e.violations.size(), 1u);
    EXPECT_EQ(e.violations[0].span, c.span) << c.text << ": " << e.message;
  }
  // When both fail, kAuto reports the infix error.
  EXPECT_EQ(ErrorOf(ff, "a b").message,
            "unexpected atomic proposition \"b\" at offset 2");
  // Infix-only input is not prefix.
  EXPECT_FALSE(ParseFormula(ff, "a & b", {Syntax::kPrefix}).has_value());
  EXPECT_FALSE(ParseFormula(ff, "& a b", {Syntax::kInfix}).has_value());
}

// --- Spot's syntax data (tests/data/ltl). ---

// SERE / PSL input, which the parser rejects as unsupported.
bool IsPsl(const std::string& text) {
  return text.find('{') != std::string::npos ||
         text.find("[*") != std::string::npos ||
         text.find("|->") != std::string::npos ||
         text.find("##") != std::string::npos;
}

// Rows where Spot (lenient mode) turns a parenthesised block it cannot parse
// into an atom: `(a < b) U ...` prints `"a < b" U ...`. We reject them.
bool IsSpotParBlock(const nlohmann::json& row) {
  return row.value("spot_2_12_1_prints", "").find("\"a < b\"") !=
         std::string::npos;
}

// Rows whose meaning differs under the project's conventions, with what we
// parse them to. Spot folds X(1) to 1 (X is weak there), we keep X 1 and fold
// X 0 instead; Spot's G[n:m] expands with its (weak) X, which is our N.
const std::map<std::string, std::string>& ConventionExceptions() {
  static const std::map<std::string, std::string> m = {
      {"X(1)", "X(1)"},
      {"G[2:4]a", "N N(a & N(a & N a))"},
      {"G[4:2]a", "N N(a & N(a & N a))"},
      {"G [2:4] a | b", "b | N N(a & N(a & N a))"},
      {"G [4:2] a | b", "b | N N(a & N(a & N a))"},
      {"G [2:] a | b", "b | N N G a"},
      {"G [2..] a | b", "b | N N G a"},
      {"G[1:3]a", "N(a & N(a & N a))"},
      {"G[0:2]a", "a & N(a & N a)"},
      {"G[2:]a", "N N G a"},
  };
  return m;
}

std::vector<nlohmann::json> SyntaxRows() {
  std::vector<nlohmann::json> rows;
  for (const char* file :
       {"ltl/spot_syntax_cases.jsonl", "ltl/spot_syntax_probes.jsonl"}) {
    for (auto& row : ReadJsonl(DataDir() / file))
      rows.push_back(std::move(row));
  }
  return rows;
}

TEST(LtlParserTest, SpotOkRowsParseLikeSpotPrints) {
  const auto rows = SyntaxRows();
  ASSERT_FALSE(rows.empty()) << "tests/data/ltl is missing";
  FormulaFactory ff;
  int compared = 0, psl = 0, par_block = 0;
  std::set<std::string> exceptions_seen;
  for (const auto& row : rows) {
    if (row["status"] != "ok") continue;
    const std::string input = row["input"];
    const std::string spot = row["spot_2_12_1_prints"];
    if (IsPsl(input) || IsSpotParBlock(row)) {
      // Not LTL for us: must be rejected, not misread.
      ++(IsPsl(input) ? psl : par_block);
      EXPECT_FALSE(ParseFormula(ff, input).has_value()) << input;
      continue;
    }
    const Formula got = MustParse(ff, input);
    if (auto it = ConventionExceptions().find(input);
        it != ConventionExceptions().end()) {
      exceptions_seen.insert(input);
      EXPECT_EQ(got, MustParse(ff, it->second)) << input;
      EXPECT_NE(got, MustParse(ff, spot)) << input << " is no exception";
      continue;
    }
    ++compared;
    EXPECT_EQ(got, MustParse(ff, spot))
        << input << " -> " << ToString(got) << ", Spot: " << spot;
  }
  // All in spot_syntax_cases.jsonl: 19 SERE rows `{...}`, and 8 rows
  // `(a < b) U (b == c - 1)` that Spot reads as two atoms (3 of them also
  // hold a `{...}`).
  EXPECT_EQ(psl, 22);
  EXPECT_EQ(par_block, 5);
  EXPECT_EQ(exceptions_seen.size(), ConventionExceptions().size());
  EXPECT_GE(compared, 240);
}

TEST(LtlParserTest, SpotErrorRowsFail) {
  const auto rows = SyntaxRows();
  ASSERT_FALSE(rows.empty()) << "tests/data/ltl is missing";
  // The reasons of the common cases.
  const std::map<std::string, std::string> reasons = {
      {"", "empty"},
      {"\"unclosed", "unclosed_string"},
      {"a /* unclosed", "unclosed_comment"},
      {"a &", "unexpected_end"},
      {"a U", "unexpected_end"},
      {"a -> ", "unexpected_end"},
      {"F", "unexpected_end"},
      {"a U b V c R", "unexpected_end"},
      {"a &&& b", "missing_operand"},
      {"a ||| b", "missing_operand"},
      {"a &&| b", "missing_operand"},
      {"a U U b", "missing_operand"},
      {"a => => b", "missing_operand"},
      {"a b", "unexpected_token"},
      {"a U b c", "unexpected_token"},
      {"1a", "unexpected_token"},
      {"U", "unexpected_token"},
      {"xor", "unexpected_token"},
      {"M", "unexpected_token"},
      {"W b", "unexpected_token"},
      {"a)", "unmatched_parenthesis"},
      {"(a", "unclosed_parenthesis"},
      {"a & (a + b", "unclosed_parenthesis"},
      {"F[2]a", "bad_bound"},
      {"G[4]a", "bad_bound"},
      {"F[2!]a", "bad_bound"},
      {"X[2:3]a", "bad_bound"},
      {"X[a", "bad_bound"},
      {"#a", "invalid_character"},
      {"a@b", "invalid_character"},
      {"a - b", "invalid_character"},
  };
  FormulaFactory ff;
  int failed = 0, psl = 0, checked_reasons = 0;
  for (const auto& row : rows) {
    if (row["status"] != "error") continue;
    const std::string input = row["input"];
    auto r = ParseFormula(ff, input);
    EXPECT_FALSE(r.has_value()) << input << " parsed as " << ToString(*r);
    if (r) continue;
    ++failed;
    if (IsPsl(input)) {
      ++psl;
      EXPECT_EQ(r.error().reason, "ltl.parse.unsupported") << input;
    }
    if (auto it = reasons.find(input); it != reasons.end()) {
      ++checked_reasons;
      EXPECT_EQ(r.error().reason, "ltl.parse." + it->second)
          << input << ": " << r.error().message;
    }
  }
  EXPECT_EQ(failed, 80);
  EXPECT_EQ(psl, 14);
  EXPECT_GE(checked_reasons, 35);
}

// --- Lang2LTL prefix notation (tests/data/nl2ltl). ---

// Why a row's pred_orig (prefix) and pred (infix) disagree, if it is a
// known artifact of the dataset's own prefix-to-infix conversion, "" if not.
std::string DatasetArtifact(FormulaFactory& ff, const nlohmann::json& row,
                            Formula pred) {
  const std::string orig = row["pred_orig"], text = row["pred"];
  // The model answered in infix already and the converter kept it as is.
  auto infix = ParseFormula(ff, orig, {Syntax::kInfix});
  if (infix && *infix == pred) return "pred_orig is infix";
  // The converter splits on spaces and escapes what is left inside atoms:
  // `F (a & b)` -> `F _x28a & b_x29`, `U b! b` -> `b_x21 U b` (we read
  // `b!` as `b`, `!`, as `U!` is `U`, `!`), and it renames `A` to `_ua`.
  if (text.find("_x") != std::string::npos ||
      text.find("_u") != std::string::npos) {
    return "escaped atom";
  }
  // The converter reads the atom `f` as false (LBT's constant).
  if ((" " + orig + " ").find(" f ") != std::string::npos &&
      text.find("false") != std::string::npos) {
    return "f read as false";
  }
  return "";
}

TEST(LtlParserTest, Lang2LtlPrefixMatchesInfix) {
  const auto rows =
      ReadJsonl(DataDir() / "nl2ltl/lang2ltl_lifted_verdicts.jsonl");
  FormulaFactory ff;
  int checked = 0, equal = 0;
  std::map<std::string, int> artifacts;
  for (const auto& row : rows) {
    const std::string verdict = row["verdict_orig"];
    if (verdict != "True" && verdict != "False") continue;
    ++checked;
    const std::string orig = row["pred_orig"], text = row["pred"];
    auto pred = ParseFormula(ff, text, {Syntax::kInfix});
    ASSERT_TRUE(pred.has_value()) << text << ": " << pred.error().ToString();
    auto prefix = ParseFormula(ff, orig, {Syntax::kPrefix});
    if (prefix && *prefix == *pred) {
      ++equal;
      continue;
    }
    const std::string artifact = DatasetArtifact(ff, row, *pred);
    EXPECT_NE(artifact, "")
        << "prefix '" << orig << "' -> "
        << (prefix ? ToString(*prefix) : prefix.error().ToString())
        << ", infix '" << text << "'";
    ++artifacts[artifact];
  }
  // Every row with a True/False verdict, not only the first 200.
  EXPECT_EQ(checked, 5412);
  EXPECT_EQ(artifacts[""], 0);
  EXPECT_EQ(artifacts["pred_orig is infix"], 74);
  EXPECT_EQ(artifacts["escaped atom"], 20);
  EXPECT_EQ(artifacts["f read as false"], 2);
  EXPECT_EQ(equal, 5316);
}

}  // namespace
}  // namespace selp::ltl
