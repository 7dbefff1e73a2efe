// Lifting, grounding, the embedded translator and /translate bodies. The
// accuracy test runs over the Lang2LTL sets of the shared development data
// (h2r/Lang2LTL, MIT) and is skipped when they are absent.
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/automata/equivalence.h"
#include "selp/domain/environment.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/service/translate_service.h"
#include "selp/translate/embedded_translator.h"
#include "selp/translate/lifting.h"

#include "support/equivalence.h"
#include "support/test_data.h"

namespace selp::translate {
namespace {

using nlohmann::json;

domain::Environment DroneEnv() {
  domain::Environment env;
  env.rooms = {
      {"red_room", 0, {1, 0, 0.5}, domain::kDefaultRoomSize, {}, {}},
      {"big_red_room", 0, {2, 0, 0.5}, domain::kDefaultRoomSize, {}, {}},
      {"kitchen",
       1,
       {0, 1, 1.5},
       domain::kDefaultRoomSize,
       {"the cooking area", "Galley"},
       {}},
      {"lab", 1, {1, 1, 1.5}, domain::kDefaultRoomSize, {}, {}}};
  return env;
}

TEST(LiftingTest, LongestFirstWithArticlesCasePluralsAndPunctuation) {
  auto landmarks = LandmarksFromEnvironment(DroneEnv());
  LiftedCommand lifted = Lift(
      "Go to the Big Red Room, then the red room; avoid the Labs!", landmarks);
  // The punctuation between clauses stays (as commas): the reader
  // splits clauses there.
  EXPECT_EQ(lifted.text, "go to a, then b, avoid c");
  ASSERT_EQ(lifted.mapping.size(), 3u);
  EXPECT_EQ(lifted.mapping[0],
            (std::pair<std::string, std::string>{"a", "big_red_room"}));
  EXPECT_EQ(lifted.mapping[1].second, "red_room");
  EXPECT_EQ(lifted.mapping[2].second, "lab");
}

// Text tokenised the Penn Treebank way splits contractions: "do n't" is
// "dont", so the negation is not lost.
TEST(LiftingTest, ContractionsTokenisedApartAreOneWord) {
  auto landmarks = LandmarksFromEnvironment(DroneEnv());
  EXPECT_EQ(Lift("do n't enter the lab , ca n't you ?", landmarks).text,
            "dont enter a, cant you");
  EXPECT_EQ(Lift("don't enter the lab", landmarks).text, "dont enter a");
}

// A word spelled like a placeholder is kept apart from the mentions.
TEST(LiftingTest, AnArticleIsNotThePlaceholderA) {
  auto landmarks = LandmarksFromEnvironment(DroneEnv());
  EXPECT_EQ(
      Lift("never enter the lab twice in a row, take a picture", landmarks)
          .text,
      "never enter a twice in an row, take an picture");
}

TEST(LiftingTest, AliasesAndRepeatedMentionsShareAPlaceholder) {
  auto landmarks = LandmarksFromEnvironment(DroneEnv());
  LiftedCommand lifted = Lift(
      "visit the galley, then the lab, then the cooking area again", landmarks);
  EXPECT_EQ(lifted.text, "visit a, then b, then a again");
  ASSERT_EQ(lifted.mapping.size(), 2u);
  EXPECT_EQ(lifted.mapping[0].second, "kitchen");
}

TEST(LiftingTest, PropsAreTheVocabularyWithoutAnEnvironment) {
  std::vector<std::string> props = {"yellow_region", "c"};
  LiftedCommand lifted =
      Lift("go to c after the Yellow Regions", LandmarksFromProps(props));
  EXPECT_EQ(lifted.text, "go to a after b");
  EXPECT_EQ(lifted.mapping[0].second, "c");
  EXPECT_EQ(lifted.mapping[1].second, "yellow_region");
}

TEST(LiftingTest, GroundRenamesPlaceholders) {
  ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, "F (a & F b) & G !c");
  ASSERT_TRUE(f.has_value());
  std::vector<std::pair<std::string, std::string>> mapping = {{"a", "kitchen"},
                                                              {"b", "lab"}};
  EXPECT_EQ(
      ltl::ToString(Ground(factory, *f, mapping)),
      ltl::ToString(*ltl::ParseFormula(factory, "F (kitchen & F lab) & G !c")));
}

TEST(LiftingTest, PlaceholdersSkipOperatorLetters) {
  EXPECT_EQ(PlaceholderName(0), "a");
  EXPECT_EQ(PlaceholderName(3), "d");
  EXPECT_EQ(PlaceholderName(4), "h");
}

std::string Top(std::string_view text, std::vector<std::string> ps) {
  auto r = TranslateLifted(text, ps);
  if (!r) return "error: " + r.error().reason;
  return r->front().formula;
}

TEST(EmbeddedTranslatorTest, CommonConstraintPhrasings) {
  const std::vector<std::string> ab = {"a", "b"};
  const std::vector<std::string> abc = {"a", "b", "c"};
  EXPECT_TRUE(
      testing::EquivalentLtlf(Top("visit a then b", ab), "F (a & F b)"));
  EXPECT_TRUE(
      testing::EquivalentLtlf(Top("go to b after a", ab), "F (a & F b)"));
  EXPECT_TRUE(testing::EquivalentLtlf(Top("never go to a", {"a"}), "G !a"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("do not enter b until you have seen a", ab), "!b U a"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("whenever you visit a go to b later", ab), "G (a -> F b)"));
  EXPECT_TRUE(testing::EquivalentLtlf(Top("stay at a until b", ab), "a U b"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("visit a and b but always avoid c", abc), "F a & F b & G !c"));
  EXPECT_TRUE(
      testing::EquivalentLtlf(Top("go to a at most twice", {"a"}),
                              "!F (a & (a U (!a & (!a U F (a & (a U (!a & (!a "
                              "U F a))))))))"));
}

TEST(EmbeddedTranslatorTest, RobotMissionPhrasings) {
  const std::vector<std::string> ab = {"a", "b"};
  // "stay out of" avoids; it does not hold the drone at c.
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("stay out of b until you reach a", ab), "!b U a"));
  // A negated prompt reaction: the step after a is not b.
  EXPECT_TRUE(testing::EquivalentLtlf(Top("do not fly to b right after a", ab),
                                      "G (a -> N !b)"));
  EXPECT_TRUE(testing::EquivalentLtlf(Top("never go directly from a to b", ab),
                                      "G (a -> N !b)"));
  // "later" without a trigger is a sequence, with one a reaction.
  EXPECT_TRUE(
      testing::EquivalentLtlf(Top("visit a and later b", ab), "F (a & F b)"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("if you fly to a you must visit b later on", ab), "G (a -> F b)"));
  // "put away" stores blocks; it avoids nothing.
  EXPECT_TRUE(
      testing::EquivalentLtlf(Top("put away a and b", ab), "F a & F b"));
  EXPECT_TRUE(testing::EquivalentLtlf(Top("first put away a then b", ab),
                                      "F (a & F b)"));
}

// A place only avoided, after the last order, is no step of the pattern
// grammar's ordered visit.
TEST(EmbeddedTranslatorTest, AnAvoidedPlaceIsNoStep) {
  const std::vector<std::string> abc = {"a", "b", "c"};
  const std::string text = "go to a, but before that, go to b, and avoid c";
  EXPECT_TRUE(testing::EquivalentLtlf(Top(text, abc), "F (b & F a) & G !c"));
  auto readings = TranslateLifted(text, abc);
  ASSERT_TRUE(readings.has_value());
  for (const auto& r : *readings) {
    EXPECT_FALSE(
        testing::EquivalentLtlf(r.formula, "F c & (!a U b) & (!c U a)"))
        << r.pattern;
  }
  // (Nor is one avoided until the first place visited in order.)
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("go to a, then b, and avoid c until you reach a", abc),
      "(!c U a) & F (a & F b)"));
}

// A wait the command lets end never ("unless") is weak; the datasets'
// "cannot go anywhere from a unless you see b" keeps U.
TEST(EmbeddedTranslatorTest, AWaitUnlessIsWeak) {
  const std::vector<std::string> ab = {"a", "b"};
  EXPECT_TRUE(testing::EquivalentLtlf(Top("stay in a unless b calls you", ab),
                                      "a W b"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("you cannot go to other place from a unless you see b", ab),
      "a U b"));
}

// A place denied before another and then ordered is a goal after it.
TEST(EmbeddedTranslatorTest, ADeniedPlaceOrderedLaterIsAGoal) {
  const std::vector<std::string> ab = {"a", "b"};
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("dont go into a before you have been to b, and make sure you get "
          "to a",
          ab),
      "F a & (!a U b)"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("until you have gone to b you cannot go to a", ab), "!a U b"));
}

// A choice of places is no step of a sequence the pattern grammar reads;
// places listed with "or" after a denial still are its avoidances.
TEST(EmbeddedTranslatorTest, AChoiceOfPlacesIsNoSequence) {
  const std::vector<std::string> abc = {"a", "b", "c"};
  auto readings = TranslateLifted("go to a or b and then come back to c", abc);
  ASSERT_TRUE(readings.has_value());
  for (const auto& r : *readings) {
    EXPECT_FALSE(testing::EquivalentLtlf(r.formula, "F (a & F (b & F c))"))
        << r.pattern;
  }
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("go to a or b and then come back to c", abc), "F ((a | b) & F c)"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("go to a but not through b or c and then go to b but not through c "
          "and finally go to c",
          abc),
      "(!b U a) & (!c U b) & F c"));
}

// A short denial of its own ("don't move,", "no,") denies no landmark.
TEST(EmbeddedTranslatorTest, AShortDenialBeforeACommaDeniesNoLandmark) {
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("dont move, stay right here in a the whole time", {"a"}), "G a"));
  EXPECT_TRUE(testing::EquivalentLtlf(Top("no, go to a", {"a"}), "F a"));
  EXPECT_TRUE(testing::EquivalentLtlf(Top("no, never go to a", {"a"}), "G !a"));
}

TEST(EmbeddedTranslatorTest, ButClausesAndUnless) {
  const std::vector<std::string> ab = {"a", "b"};
  const std::vector<std::string> abc = {"a", "b", "c"};
  // "<mission> but <negated clause>": two clauses, conjoined.
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("visit a and b but do not go to c until you visit a", abc),
      "F a & F b & (!c U a)"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("go to a but dont visit b right after c", abc),
      "F a & G (c -> N !b)"));
  // "but not until a" qualifies the order of one mission.
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("find b but not until you find a first", ab), "(!b U a) & F b"));
  // "not b unless a" is "not b until a".
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("do not go to b unless you have visited a", ab), "!b U a"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      Top("never enter b unless you have been to a", ab), "!b U a"));
}

TEST(EmbeddedTranslatorTest, NoPatternIsAnErrorNotADefault) {
  auto none = TranslateLifted("hello there", std::vector<std::string>{"a"});
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().reason, "translate.no_translation");
}

TEST(EmbeddedTranslatorTest, SamplingIsSeededAndTemperatureZeroIsGreedy) {
  auto nbest =
      TranslateLifted("go to a then b", std::vector<std::string>{"a", "b"});
  ASSERT_TRUE(nbest.has_value());
  ASSERT_GE(nbest->size(), 2u);
  EXPECT_EQ(SampleCandidates(*nbest, 50, 1.0, 7),
            SampleCandidates(*nbest, 50, 1.0, 7));
  EXPECT_NE(SampleCandidates(*nbest, 50, 5.0, 7),
            SampleCandidates(*nbest, 50, 5.0, 8));
  for (std::size_t i : SampleCandidates(*nbest, 20, 0, 3)) EXPECT_EQ(i, 0u);
}

}  // namespace
}  // namespace selp::translate

namespace selp::service {
namespace {

using nlohmann::json;

TEST(TranslateServiceTest, GroundedAnswerWithLiftedFormAndVotes) {
  json env = {{"domain", "drone"},
              {"rooms",
               {{{"id", "kitchen"}, {"floor", 0}, {"position", {1, 0, 0.5}}},
                {{"id", "living_room"},
                 {"floor", 0},
                 {"position", {2, 0, 0.5}},
                 {"aliases", {"the lounge"}}}}}};
  auto r = TranslateJson({{"text", "Visit the kitchen, then the lounge."},
                          {"env", env},
                          {"seed", 3}},
                         {});
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ((*r)["lifted"]["text"], "visit a, then b");
  EXPECT_EQ((*r)["lifted"]["mapping"]["b"], "living_room");
  EXPECT_EQ((*r)["candidates"].size(), 20u);
  EXPECT_EQ((*r)["semantics"], "ltlf");
  ltl::FormulaFactory factory;
  auto voted = ltl::ParseFormula(factory, (*r)["formula"].get<std::string>());
  auto want = ltl::ParseFormula(factory, "F (kitchen & F living_room)");
  ASSERT_TRUE(voted && want);
  auto eq = automata::CheckLtlfEquivalence(*voted, *want);
  ASSERT_TRUE(eq.has_value());
  EXPECT_TRUE(eq->equivalent);
  EXPECT_GT((*r)["confidence"].get<double>(), 0.5);
}

TEST(TranslateServiceTest, SameSeedSameAnswer) {
  json body = {{"text", "go to a then b but never c"},
               {"props", {"a", "b", "c"}},
               {"seed", 11},
               {"temperature", 2.0},
               {"samples", 30}};
  auto x = TranslateJson(body, {});
  auto y = TranslateJson(body, {});
  ASSERT_TRUE(x && y);
  (*x).erase("timing_ms");
  (*y).erase("timing_ms");
  EXPECT_EQ(*x, *y);
  body["seed"] = 12;
  auto z = TranslateJson(body, {});
  ASSERT_TRUE(z.has_value());
  EXPECT_NE((*x)["candidates"], (*z)["candidates"]);
}

TEST(TranslateServiceTest, StrictRequests) {
  auto unknown =
      TranslateJson({{"text", "go to a"}, {"props", {"a"}}, {"colour", 1}}, {});
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().reason, "request.invalid_field");
  EXPECT_EQ(unknown.error().violations.at(0).pointer, "/colour");

  auto backend = TranslateJson(
      {{"text", "go to a"}, {"props", {"a"}}, {"backend", "gpt"}}, {});
  ASSERT_FALSE(backend.has_value());
  EXPECT_EQ(backend.error().reason, "backend.unknown");
  EXPECT_EQ(backend.error().violations.at(0).pointer, "/backend");

  auto none = TranslateJson({{"text", "sing a song"}, {"props", {"lab"}}}, {});
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().reason, "translate.no_translation");
  EXPECT_EQ(HttpStatusFor(none.error().code), 400);

  auto both = TranslateJson(
      {{"text", "go to a"}, {"props", {"a"}}, {"env", json::object()}}, {});
  ASSERT_FALSE(both.has_value());
  auto samples = TranslateJson(
      {{"text", "go to a"}, {"props", {"a"}}, {"samples", 0}}, {});
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().violations.at(0).pointer, "/samples");
}

// Accuracy over the Lang2LTL sets: the voted formula (20 samples) and a
// single sample (no voting) against the ground truth, LTLf-equivalence.
struct Tally {
  int n{0};
  int voted{0};
  int single{0};
};

void RunAccuracy(const std::string& file, double floor) {
  auto dir = testing::SharedDataDir();
  if (!dir || !std::filesystem::exists(*dir / "nl2ltl" / file)) {
    GTEST_SKIP() << "shared data not available";
  }
  const bool verbose = std::getenv("SELP_TRANSLATE_VERBOSE") != nullptr;
  std::map<std::string, Tally> by_pattern;
  Tally total;
  double total_ms = 0;
  int index = 0;
  for (const json& row : testing::ReadJsonl(*dir / "nl2ltl" / file)) {
    const std::string pattern = row["pattern"];
    json body = {{"text", row["utterance"]},
                 {"props", row["props"]},
                 {"samples", 20},
                 {"seed", ++index}};
    const auto start = std::chrono::steady_clock::now();
    auto voted = TranslateJson(body, {});
    total_ms += std::chrono::duration<double, std::milli>(
                    std::chrono::steady_clock::now() - start)
                    .count();
    body["samples"] = 1;
    auto single = TranslateJson(body, {});
    Tally& t = by_pattern[pattern];
    ++t.n;
    ++total.n;
    const std::string truth = row["ltl"];
    bool ok_voted =
        voted && testing::EquivalentLtlf((*voted)["formula"], truth);
    bool ok_single =
        single && testing::EquivalentLtlf((*single)["formula"], truth);
    t.voted += ok_voted;
    total.voted += ok_voted;
    t.single += ok_single;
    total.single += ok_single;
    if (verbose && !ok_voted) {
      std::cout << "MISS [" << pattern << "] " << row["utterance"] << "\n  got "
                << (voted ? (*voted)["formula"].get<std::string>()
                          : voted.error().reason)
                << "\n  want " << truth << "\n";
    }
  }
  std::cout << file << ": " << total.n << " commands\n"
            << std::left << std::setw(30) << "pattern" << std::right
            << std::setw(6) << "n" << std::setw(10) << "voted%" << std::setw(10)
            << "single%"
            << "\n";
  for (const auto& [pattern, t] : by_pattern) {
    std::cout << std::left << std::setw(30) << pattern << std::right
              << std::setw(6) << t.n << std::fixed << std::setprecision(1)
              << std::setw(10) << 100.0 * t.voted / t.n << std::setw(10)
              << 100.0 * t.single / t.n << "\n";
  }
  const double acc = 100.0 * total.voted / total.n;
  std::cout << std::left << std::setw(30) << "all" << std::right << std::setw(6)
            << total.n << std::setw(10) << acc << std::setw(10)
            << 100.0 * total.single / total.n << "\n"
            << "mean time per command (20 samples + vote): "
            << std::setprecision(3) << total_ms / total.n << " ms\n";
  EXPECT_GE(acc, floor);
}

TEST(TranslateAccuracyTest, Lang2LtlLifted) {
  RunAccuracy("lang2ltl_lifted.jsonl", 90.0);  // measured 95.3
}

TEST(TranslateAccuracyTest, Lang2LtlCleanupGrounded) {
  RunAccuracy("lang2ltl_cleanup_grounded.jsonl", 90.0);  // measured 95.0
}

// The commands written for this project (tests/data/nl2ltl/*_selp_*.jsonl,
// a dev half fixed against and a held-out half only measured): the voted
// formula (20 samples) against the ground truth under LTLf. Floors sit
// below the measured figures (docs/translate.md) to leave room for small
// changes of the readers or the weights; they are not targets.
double RunWrittenAccuracy(const std::string& file) {
  const auto path = testing::SourceDir() / "tests" / "data" / "nl2ltl" / file;
  const bool verbose = std::getenv("SELP_TRANSLATE_VERBOSE") != nullptr;
  int n = 0;
  int ok = 0;
  int index = 0;
  for (const json& row : testing::ReadJsonl(path)) {
    json body = {{"text", row["utterance"]},
                 {"props", row["props"]},
                 {"samples", 20},
                 {"seed", ++index}};
    auto voted = TranslateJson(body, {});
    const std::string truth = row["ltl"];
    const bool good =
        voted && testing::EquivalentLtlf((*voted)["formula"], truth);
    ++n;
    ok += good ? 1 : 0;
    if (verbose && !good) {
      std::cout << "MISS " << row["utterance"] << "\n  got "
                << (voted ? (*voted)["formula"].get<std::string>()
                          : voted.error().reason)
                << "\n  want " << truth << "\n";
    }
  }
  const double acc = n == 0 ? 0 : 100.0 * ok / n;
  std::cout << file << ": " << ok << " / " << n << " voted right ("
            << std::fixed << std::setprecision(1) << acc << " %)\n";
  return acc;
}

TEST(TranslateAccuracyTest, WrittenSpecificationsDev) {
  EXPECT_GE(RunWrittenAccuracy("spec_selp_dev.jsonl"), 85.0);  // measured 96.8
}
TEST(TranslateAccuracyTest, WrittenSpecificationsHeldOut) {
  EXPECT_GE(RunWrittenAccuracy("spec_selp_heldout.jsonl"),
            72.0);  // measured 77.4
}
TEST(TranslateAccuracyTest, WrittenPatternScopesDev) {
  EXPECT_GE(RunWrittenAccuracy("patterns_selp_dev.jsonl"),
            90.0);  // measured 100.0
}
TEST(TranslateAccuracyTest, WrittenPatternScopesHeldOut) {
  EXPECT_GE(RunWrittenAccuracy("patterns_selp_heldout.jsonl"),
            70.0);  // measured 75.0
}
TEST(TranslateAccuracyTest, WrittenPropertiesDev) {
  EXPECT_GE(RunWrittenAccuracy("properties_selp_dev.jsonl"),
            75.0);  // measured 82.5
}
TEST(TranslateAccuracyTest, WrittenPropertiesHeldOut) {
  EXPECT_GE(RunWrittenAccuracy("properties_selp_heldout.jsonl"),
            58.0);  // measured 63.3
}
TEST(TranslateAccuracyTest, WrittenDroneDev) {
  EXPECT_GE(RunWrittenAccuracy("drone_selp_dev.jsonl"), 85.0);  // measured 93.5
}
// People-style room and street missions written for the project.
TEST(TranslateAccuracyTest, WrittenMissionsDev) {
  EXPECT_GE(RunWrittenAccuracy("missions_selp_dev.jsonl"),
            82.0);  // measured 88.6
}
TEST(TranslateAccuracyTest, WrittenMissionsHeldOut) {
  EXPECT_GE(RunWrittenAccuracy("missions_selp_heldout.jsonl"),
            85.0);  // measured 96.7 (93.3 from one sample)
}
TEST(TranslateAccuracyTest, WrittenDroneHeldOut) {
  EXPECT_GE(RunWrittenAccuracy("drone_selp_heldout.jsonl"),
            72.0);  // measured 80.6
}
// nl2spec's expert specifications (MIT, tests/data/nl2ltl/README.md).
TEST(TranslateAccuracyTest, ExpertSpecificationsDev) {
  EXPECT_GE(RunWrittenAccuracy("nl2spec_expert_dev.jsonl"),
            75.0);  // measured 83.3
}
TEST(TranslateAccuracyTest, ExpertSpecificationsHeldOut) {
  EXPECT_GE(RunWrittenAccuracy("nl2spec_expert_heldout.jsonl"),
            22.0);  // measured 27.8
}

}  // namespace
}  // namespace selp::service
