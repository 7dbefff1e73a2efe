#include "selp/automata/export.h"

#include <cctype>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/automata/ltlf_to_dfa.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"

#include "support/ltl_oracles.h"
#include "support/random_formula.h"

namespace selp::automata {
namespace {

Dfa Build(const std::string& text, bool onehot) {
  static ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, text).value();
  auto props = ltl::Propositions(f);
  auto alphabet = onehot ? Alphabet::OneHot(props) : Alphabet::Full(props);
  return LtlfToDfa(f, *alphabet).value();
}

// Evaluates a HOA label-expr ("0&!1 | 2", "t", "@onehot&(1|3)") on a
// valuation, by recursive descent over the HOA v1 grammar (`|` below `&`
// below `!`); `aliases` are the header's `Alias:` definitions.
class HoaLabelEval {
 public:
  HoaLabelEval(const std::map<std::string, std::string>& aliases, Letter letter)
      : aliases_(aliases), letter_(letter) {}

  bool Eval(const std::string& text) {
    const std::string saved_text = text_;
    const std::size_t saved_pos = pos_;
    text_ = text;
    pos_ = 0;
    const bool value = Or();
    Skip();
    EXPECT_EQ(pos_, text_.size()) << "trailing text in label: " << text_;
    text_ = saved_text;
    pos_ = saved_pos;
    return value;
  }

 private:
  void Skip() {
    while (pos_ < text_.size() && text_[pos_] == ' ') ++pos_;
  }
  bool Or() {
    bool value = And();
    for (Skip(); pos_ < text_.size() && text_[pos_] == '|'; Skip()) {
      ++pos_;
      value = And() || value;
    }
    return value;
  }
  bool And() {
    bool value = Not();
    for (Skip(); pos_ < text_.size() && text_[pos_] == '&'; Skip()) {
      ++pos_;
      value = Not() && value;
    }
    return value;
  }
  bool Not() {
    Skip();
    if (pos_ < text_.size() && text_[pos_] == '!') {
      ++pos_;
      return !Not();
    }
    return Atom();
  }
  bool Atom() {
    Skip();
    if (pos_ >= text_.size()) {
      ADD_FAILURE() << "label ends early: " << text_;
      return false;
    }
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      const bool value = Or();
      Skip();
      EXPECT_LT(pos_, text_.size());
      EXPECT_EQ(text_[pos_], ')') << text_;
      ++pos_;
      return value;
    }
    if (c == 't' || c == 'f') {
      ++pos_;
      return c == 't';
    }
    if (c == '@') {
      std::size_t end = pos_ + 1;
      while (end < text_.size() &&
             (std::isalnum(static_cast<unsigned char>(text_[end])) ||
              text_[end] == '_' || text_[end] == '-')) {
        ++end;
      }
      const std::string alias = text_.substr(pos_, end - pos_);
      pos_ = end;
      auto it = aliases_.find(alias);
      EXPECT_NE(it, aliases_.end()) << "undefined alias " << alias;
      return it != aliases_.end() && Eval(it->second);
    }
    std::size_t end = pos_;
    while (end < text_.size() &&
           std::isdigit(static_cast<unsigned char>(text_[end]))) {
      ++end;
    }
    EXPECT_GT(end, pos_) << "unexpected '" << c << "' in " << text_;
    if (end == pos_) {
      ++pos_;
      return false;
    }
    const int ap = std::stoi(text_.substr(pos_, end - pos_));
    pos_ = end;
    return ((letter_ >> ap) & 1) != 0;
  }

  const std::map<std::string, std::string>& aliases_;
  Letter letter_;
  std::string text_;
  std::size_t pos_{0};
};

struct ParsedHoa {
  std::map<std::string, std::string> aliases;
  std::vector<std::vector<std::pair<std::string, int>>> edges;
  std::vector<bool> accepting;
};

ParsedHoa ParseDfaHoa(const std::string& hoa, std::size_t states) {
  ParsedHoa parsed;
  parsed.edges.resize(states);
  parsed.accepting.resize(states);
  std::stringstream in(hoa);
  std::string line;
  int state = -1;
  bool body = false;
  std::regex alias_re(R"(Alias: (@[A-Za-z0-9_-]+) (.*))");
  std::regex state_re(R"(State: (\d+)( \{0\})?)"), edge_re(R"(\[(.*)\] (\d+))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (line == "--BODY--") body = true;
    if (!body && std::regex_match(line, m, alias_re)) {
      parsed.aliases[m[1]] = m[2];
    } else if (body && std::regex_match(line, m, state_re)) {
      state = std::stoi(m[1]);
      parsed.accepting[state] = m[2].matched;
    } else if (body && std::regex_match(line, m, edge_re)) {
      parsed.edges[state].emplace_back(m[1], std::stoi(m[2]));
    }
  }
  return parsed;
}

// Reads back our own HOA and checks that every valuation of 2^AP takes the
// DFA's transition when it is a letter of the alphabet, and no edge
// otherwise (what Spot's autfilt reads).
void CheckHoaMatches(const Dfa& dfa) {
  const std::string hoa = ToHoa(dfa, "test");
  EXPECT_EQ(hoa.rfind("HOA: v1\n", 0), 0u);
  EXPECT_NE(hoa.find("States: " + std::to_string(dfa.num_states())),
            std::string::npos);
  EXPECT_NE(hoa.find("--END--"), std::string::npos);
  const ParsedHoa parsed = ParseDfaHoa(hoa, dfa.num_states());
  const std::size_t n = dfa.alphabet().props().size();
  ASSERT_LE(n, 10u);
  for (State s = 0; s < dfa.num_states(); ++s) {
    EXPECT_EQ(parsed.accepting[s], dfa.IsAccepting(s));
    for (Letter v = 0; v < (Letter{1} << n); ++v) {
      const auto& letters = dfa.alphabet().letters();
      const auto l = std::find(letters.begin(), letters.end(), v);
      int matches = 0, target = -1;
      for (const auto& [label, dst] : parsed.edges[s]) {
        if (HoaLabelEval(parsed.aliases, v).Eval(label)) {
          ++matches;
          target = dst;
        }
      }
      if (l == letters.end()) {
        EXPECT_EQ(matches, 0) << "valuation " << v << " is not a letter\n"
                              << hoa;
        continue;
      }
      EXPECT_EQ(matches, 1) << hoa;
      EXPECT_EQ(target, static_cast<int>(dfa.Step(
                            s, static_cast<std::size_t>(l - letters.begin()))));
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

// Over the one-hot alphabet a label is the letter(s), not a conjunction
// of every proposition: JSON/DOT `a | b` or `!c`, HOA `@onehot&...`.
TEST(ExportTest, OneHotLabelsAreTheLetters) {
  static ltl::FormulaFactory factory;
  std::vector<std::string> rooms;
  std::string formula;
  for (int i = 0; i < 6; ++i) {
    rooms.push_back("room_" + std::to_string(i));
    formula += (i ? " & F " : "F ") + rooms.back();
  }
  formula += " & G !room_5";
  auto f = ltl::ParseFormula(factory, formula).value();
  const Dfa dfa = LtlfToDfa(f, Alphabet::OneHot(rooms).value()).value();
  const auto j = nlohmann::json::parse(ToJson(dfa));
  for (const auto& t : j["transitions"]) {
    const std::string label = t["label"];
    std::set<std::string> letters;
    for (const auto& letter : t["letters"]) letters.insert(letter[0]);
    // The label names the letters or, negated, the letters left out.
    std::set<std::string> named;
    bool negated = false;
    std::stringstream words(label);
    for (std::string w; words >> w;) {
      if (w == "|" || w == "&") continue;
      negated = w[0] == '!';
      named.insert(negated ? w.substr(1) : w);
    }
    if (label == "1") {
      EXPECT_EQ(letters.size(), rooms.size());
    } else if (negated) {
      EXPECT_EQ(label.find('|'), std::string::npos) << label;
      for (const std::string& r : rooms) {
        EXPECT_NE(named.count(r), letters.count(r)) << label;
      }
      EXPECT_LT(named.size(), letters.size()) << label;
    } else {
      EXPECT_EQ(label.find('&'), std::string::npos) << label;
      EXPECT_EQ(named, letters) << label;
    }
  }
  const std::string hoa = ToHoa(dfa, formula);
  EXPECT_NE(hoa.find("Alias: @onehot 0&!1&!2&!3&!4&!5 | !0&1&"),
            std::string::npos)
      << hoa;
  std::stringstream lines(hoa.substr(hoa.find("--BODY--")));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '[') continue;
    EXPECT_EQ(line.rfind("[@onehot", 0), 0u) << line;
    EXPECT_LE(line.size(), 40u) << line;  // no full cubes per letter
  }
  const std::string dot = ToDot(dfa, "d");
  EXPECT_EQ(dot.find("!room_0 & !room_1 & !room_2"), std::string::npos) << dot;
  CheckHoaMatches(dfa);
}

TEST(ExportTest, OneHotHoaWithPropositionsTheFormulaIgnores) {
  static ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, "a U b").value();
  CheckHoaMatches(
      LtlfToDfa(f, Alphabet::OneHot({"a", "b", "c"}).value()).value());
  auto t = ltl::ParseFormula(factory, "1").value();
  CheckHoaMatches(LtlfToDfa(t, Alphabet::OneHot({"x"}).value()).value());
}

TEST(ExportTest, DfaStats) {
  const Dfa full = Build("F a & F b", false);
  const AutomatonStats stats = Stats(full);
  EXPECT_EQ(stats.states, 4u);
  EXPECT_EQ(stats.accepting, 1u);
  EXPECT_EQ(stats.props, 2u);
  EXPECT_EQ(stats.letters, 4u);
  EXPECT_EQ(stats.transitions, 16u);
  EXPECT_EQ(stats.edges, NumDrawnEdges(full));
  EXPECT_EQ(stats.edges,
            nlohmann::json::parse(ToJson(full))["transitions"].size());
  const Dfa onehot = Build("!b U a", true);
  const AutomatonStats o = Stats(onehot);
  EXPECT_EQ(o.states, 3u);  // start, accepting, sink
  EXPECT_EQ(o.letters, 2u);
  EXPECT_EQ(o.transitions, 6u);
  EXPECT_EQ(o.edges, 4u);  // 0->1, 0->2, 1->1, 2->2
}

BuchiAutomaton Gba(const std::string& text) {
  static ltl::FormulaFactory factory;
  return LtlToBuchi(ltl::ParseFormula(factory, text).value()).value();
}

TEST(ExportTest, BuchiStatsJsonAndDot) {
  const BuchiAutomaton a = Gba("G F a & G F b");
  const AutomatonStats stats = Stats(a);
  EXPECT_EQ(stats.states, a.num_states());
  EXPECT_EQ(stats.edges, a.num_edges());
  EXPECT_EQ(stats.acceptance_sets, 2u);
  EXPECT_EQ(stats.letters, 4u);
  EXPECT_EQ(stats.accepting, 0u);
  std::uint64_t transitions = 0;
  for (State s = 0; s < a.num_states(); ++s) {
    for (const auto& e : a.edges(s)) {
      transitions += std::uint64_t{1}
                     << (2 - __builtin_popcountll(e.label.pos | e.label.neg));
    }
  }
  EXPECT_EQ(stats.transitions, transitions);

  const auto j = nlohmann::json::parse(BuchiToJson(a, {}).value());
  EXPECT_EQ(j["states"], a.num_states());
  EXPECT_EQ(j["acceptance"], "Inf(0)&Inf(1)");
  EXPECT_EQ(j["acceptance_sets"], 2);
  EXPECT_EQ(j["alphabet"], "full");
  EXPECT_EQ(j["transitions"].size(), a.num_edges());
  EXPECT_EQ(j["obligations"].size(), a.num_states());
  for (const auto& t : j["transitions"]) {
    EXPECT_TRUE(t["marks"].is_array());
    EXPECT_FALSE(t["label"].get<std::string>().empty());
  }
  const std::string dot = BuchiToDot(a, "gfa", {}).value();
  EXPECT_EQ(dot.rfind("digraph \"gfa\"", 0), 0u) << dot;
  EXPECT_NE(dot.find("{0}"), std::string::npos) << dot;
  EXPECT_EQ(BuchiToHoa(a, "x", {}).value(), BuchiToHoa(a, "x"));

  // The response budget applies to every form.
  ExportLimits tiny{16, {}};
  for (const auto& r : {BuchiToHoa(a, "x", tiny), BuchiToDot(a, "x", tiny),
                        BuchiToJson(a, tiny)}) {
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().reason, "automata.response_budget_exceeded");
  }
  // G 1: no marks, every run accepts.
  const auto g = nlohmann::json::parse(BuchiToJson(Gba("G a"), {}).value());
  EXPECT_EQ(g["acceptance"], "t");
}

TEST(ExportTest, BuchiWithPropsRenumbersCubes) {
  const BuchiAutomaton a = Gba("G(b -> F d)");
  const BuchiAutomaton wide = WithProps(a, {"a", "b", "c", "d"}).value();
  EXPECT_EQ(wide.props(), (std::vector<std::string>{"a", "b", "c", "d"}));
  ASSERT_EQ(wide.num_states(), a.num_states());
  std::mt19937_64 rng(5);
  for (int i = 0; i < 50; ++i) {
    Lasso lasso{testing::RandomTrace(rng, {"a", "b", "c", "d"}, 2),
                testing::RandomTrace(rng, {"a", "b", "c", "d"}, 3)};
    EXPECT_EQ(BuchiAcceptsLasso(a, lasso).value(),
              BuchiAcceptsLasso(wide, lasso).value())
        << LassoToString(lasso);
  }
  EXPECT_FALSE(WithProps(a, std::vector<std::string>(65, "p")).has_value());
}

// Reads a Büchi automaton back from our HOA text alone (labels are cubes
// over AP indices, marks in braces), independently of the C++ object.
BuchiAutomaton ReadBuchiHoa(const std::string& hoa) {
  std::stringstream in(hoa);
  std::vector<std::string> props;
  std::size_t marks = 0, states = 0;
  std::vector<std::vector<BuchiAutomaton::Edge>> edges;
  int state = -1;
  std::regex ap_re(R"re(AP: (\d+)(.*))re"), acc_re(R"(Acceptance: (\d+) .*)"),
      states_re(R"(States: (\d+))"), state_re(R"(State: (\d+).*)"),
      edge_re(R"(\[([^\]]*)\] (\d+)( \{([\d ]*)\})?)"),
      quoted_re(R"re("((?:[^"\\]|\\.)*)")re");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, ap_re)) {
      const std::string rest = m[2];
      for (auto it = std::sregex_iterator(rest.begin(), rest.end(), quoted_re);
           it != std::sregex_iterator(); ++it) {
        props.push_back((*it)[1]);
      }
      EXPECT_EQ(props.size(), std::stoul(m[1]));
    } else if (std::regex_match(line, m, acc_re)) {
      marks = std::stoul(m[1]);
    } else if (std::regex_match(line, m, states_re)) {
      states = std::stoul(m[1]);
      edges.resize(states);
    } else if (std::regex_match(line, m, state_re)) {
      state = std::stoi(m[1]);
    } else if (std::regex_match(line, m, edge_re)) {
      BuchiAutomaton::Edge e;
      e.dst = static_cast<State>(std::stoul(m[2]));
      std::stringstream lits(m[1].str());
      for (std::string lit; std::getline(lits, lit, '&');) {
        if (lit == "t") continue;
        const bool neg = lit[0] == '!';
        const auto bit = std::uint64_t{1}
                         << std::stoi(neg ? lit.substr(1) : lit);
        (neg ? e.label.neg : e.label.pos) |= bit;
      }
      std::stringstream ms(m[4].str());
      for (std::uint32_t k; ms >> k;) e.marks.push_back(k);
      edges.at(static_cast<std::size_t>(state)).push_back(std::move(e));
    }
  }
  return BuchiAutomaton(props, marks, std::move(edges),
                        std::vector<std::string>(states, "?"));
}

// The HOA text's language is the formula's: random lassos are accepted by
// the automaton read back from HOA iff the LTL evaluator says the formula
// holds, and the text's emptiness agrees with lbt's (when installed).
TEST(ExportTest, BuchiHoaLanguageMatchesTheFormula) {
  static ltl::FormulaFactory factory;
  std::mt19937_64 rng(16);
  testing::RandomFormulaOptions options;
  options.atoms = {"a", "b", "c"};
  options.max_size = 10;
  int lbt_checked = 0;
  for (int i = 0; i < 60; ++i) {
    const ltl::Formula f = testing::RandomFormula(factory, rng, options);
    auto built = LtlToBuchi(f);
    ASSERT_TRUE(built.has_value()) << built.error().ToString();
    const BuchiAutomaton read = ReadBuchiHoa(BuchiToHoa(*built, "f"));
    ASSERT_EQ(read.num_states(), built->num_states()) << ltl::ToString(f);
    for (int k = 0; k < 20; ++k) {
      Lasso lasso{testing::RandomTrace(rng, options.atoms, rng() % 3),
                  testing::RandomTrace(rng, options.atoms, 1 + rng() % 3)};
      EXPECT_EQ(BuchiAcceptsLasso(read, lasso).value(), EvaluateLasso(f, lasso))
          << ltl::ToString(f) << " on " << LassoToString(lasso);
    }
    if (testing::HaveLbt()) {
      const auto lbt = testing::LbtSatisfiable(f);
      if (!lbt) continue;
      ++lbt_checked;
      EXPECT_EQ(FindAcceptingLasso(read).value().has_value(), *lbt)
          << ltl::ToString(f);
    }
  }
  if (testing::HaveLbt()) {
    EXPECT_GT(lbt_checked, 30);
  }
}

}  // namespace
}  // namespace selp::automata
