#include "selp/automata/export.h"

#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/automata/ltlf_to_dfa.h"
#include "selp/ltl/parser.h"

namespace selp::automata {
namespace {

Dfa Build(const std::string& text, bool onehot) {
  static ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, text).value();
  auto props = ltl::Propositions(f);
  auto alphabet = onehot ? Alphabet::OneHot(props) : Alphabet::Full(props);
  return LtlfToDfa(f, *alphabet).value();
}

// Evaluates a HOA label ("0&!1 | 2", "t") on a letter.
bool EvalHoaLabel(const std::string& label, Letter letter) {
  std::stringstream cubes(label);
  std::string cube;
  bool any = false;
  for (std::size_t start = 0; start <= label.size();) {
    std::size_t bar = label.find('|', start);
    if (bar == std::string::npos) bar = label.size();
    std::string c = label.substr(start, bar - start);
    c.erase(std::remove_if(
                c.begin(), c.end(),
                [](char ch) { return ch == ' ' || ch == '(' || ch == ')'; }),
            c.end());
    bool holds = true;
    std::stringstream lits(c);
    std::string lit;
    while (std::getline(lits, lit, '&')) {
      if (lit == "t") continue;
      if (lit == "f") {
        holds = false;
        continue;
      }
      const bool neg = lit[0] == '!';
      const int ap = std::stoi(neg ? lit.substr(1) : lit);
      holds = holds && (((letter >> ap) & 1) != 0) != neg;
    }
    any = any || holds;
    start = bar + 1;
  }
  return any;
}

// Reads back our own HOA and checks every letter of the alphabet takes the
// DFA's transition, and only that one.
void CheckHoaMatches(const Dfa& dfa) {
  const std::string hoa = ToHoa(dfa, "test");
  EXPECT_EQ(hoa.rfind("HOA: v1\n", 0), 0u);
  EXPECT_NE(hoa.find("States: " + std::to_string(dfa.num_states())),
            std::string::npos);
  EXPECT_NE(hoa.find("--END--"), std::string::npos);
  std::stringstream in(hoa.substr(hoa.find("--BODY--")));
  std::string line;
  int state = -1;
  std::vector<std::vector<std::pair<std::string, int>>> edges(dfa.num_states());
  std::regex state_re(R"(State: (\d+)( \{0\})?)"), edge_re(R"(\[(.*)\] (\d+))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, state_re)) {
      state = std::stoi(m[1]);
      EXPECT_EQ(m[2].matched, dfa.IsAccepting(state));
    } else if (std::regex_match(line, m, edge_re)) {
      edges[state].emplace_back(m[1], std::stoi(m[2]));
    }
  }
  for (State s = 0; s < dfa.num_states(); ++s) {
    for (std::size_t l = 0; l < dfa.num_letters(); ++l) {
      int matches = 0, target = -1;
      for (const auto& [label, dst] : edges[s]) {
        if (EvalHoaLabel(label, dfa.alphabet().letters()[l])) {
          ++matches;
          target = dst;
        }
      }
      EXPECT_EQ(matches, 1);
      EXPECT_EQ(target, static_cast<int>(dfa.Step(s, l)));
    }
  }
}

TEST(ExportTest, HoaLabelsAreExact) {
  for (const char* text : {"F(a & F b)", "G(a -> X(!b U c))", "(a xor b) W c",
                           "1", "0", "G !a & F(b & c)"}) {
    CheckHoaMatches(Build(text, false));
    CheckHoaMatches(Build(text, true));
  }
}

TEST(ExportTest, JsonShape) {
  const Dfa dfa = Build("!b U a", false);
  const auto j = nlohmann::json::parse(ToJson(dfa));
  EXPECT_EQ(j["states"], 3);
  EXPECT_EQ(j["initial"], 0);
  EXPECT_EQ(j["accepting"], nlohmann::json::array({1}));
  EXPECT_EQ(j["sink"], 2);
  EXPECT_EQ(j["alphabet"], "full");
  std::size_t letters = 0;
  for (const auto& t : j["transitions"]) letters += t["letters"].size();
  EXPECT_EQ(letters, 3u * 4u);  // complete: every state, every letter
}

TEST(ExportTest, OneHotJsonLabelsNameTheActions) {
  const Dfa dfa = Build("F a & F b", true);
  const auto j = nlohmann::json::parse(ToJson(dfa));
  EXPECT_EQ(j["alphabet"], "onehot");
  for (const auto& t : j["transitions"]) {
    for (const auto& letter : t["letters"]) EXPECT_EQ(letter.size(), 1u);
  }
}

TEST(ExportTest, DotMentionsEveryState) {
  const Dfa dfa = Build("G(a -> F b)", false);
  const std::string dot = ToDot(dfa, "g");
  EXPECT_EQ(dot.rfind("digraph", 0), 0u);
  for (State s = 0; s < dfa.num_states(); ++s) {
    EXPECT_NE(dot.find("  " + std::to_string(s) + " ["), std::string::npos);
  }
  EXPECT_NE(dot.find("doublecircle"), std::string::npos);
}

TEST(ExportTest, PictureDotNamesActionsOverOneHot) {
  // F a & G !b over {a, b, c, d}: from the start, b goes to the sink,
  // a to acceptance, c and d stay; afterwards every action but b stays.
  static ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, "F a & G !b").value();
  const Dfa dfa =
      LtlfToDfa(f, Alphabet::OneHot({"a", "b", "c", "d"}).value()).value();
  const std::string dot = ToPictureDot(dfa, "F a & G !b");
  EXPECT_NE(dot.find("label=\"F a & G !b\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("[label=\"c, d\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("[label=\"not b\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("[label=\"any\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("doublecircle"), std::string::npos);
  EXPECT_NE(dot.find("dashed"), std::string::npos);  // the sink
  // 0 -> 0, 0 -> acc, 0 -> sink, acc -> acc, acc -> sink, sink -> sink.
  EXPECT_EQ(dfa.num_states(), 3u);
  EXPECT_EQ(NumDrawnEdges(dfa), 6u);
}

TEST(ExportTest, PictureDotWrapsLongActionLists) {
  std::vector<std::string> props;
  std::string formula = "F goal";
  for (int i = 0; i < 12; ++i) {
    props.push_back("room_" + std::to_string(i));
    if (i < 7) formula += " & G !room_" + std::to_string(i);
  }
  props.push_back("goal");
  static ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, formula).value();
  const Dfa dfa = LtlfToDfa(f, Alphabet::OneHot(props).value()).value();
  const std::string dot = ToPictureDot(dfa);
  // The start's self-loop, "room_7, ..., room_11", is broken into lines of
  // about 28 characters.
  EXPECT_NE(dot.find("\"room_7, room_8, room_9,\\nroom_10, room_11\""),
            std::string::npos)
      << dot;
}

}  // namespace
}  // namespace selp::automata
