// Translation through a text-sampling model backend: the prompts, the
// parsing of what the model writes, and /translate's handling of a scripted
// model that paraphrases, translates, and sometimes writes garbage.
#include "selp/translate/model_translator.h"

#include <atomic>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/service/translate_service.h"
#include "selp/translate/embedded_translator.h"

namespace selp::translate {
namespace {

using nlohmann::json;

std::string LastLineAfter(const std::string& prompt, const std::string& tag) {
  const std::size_t at = prompt.rfind(tag);
  if (at == std::string::npos) return "";
  const std::size_t from = at + tag.size();
  return prompt.substr(from, prompt.find('\n', from) - from);
}

// A deterministic stand-in for an LLM: it paraphrases by prefixing
// polite phrases, and translates a command with the embedded grammar —
// except that every `garbage_every`-th sample (by seed) is prose, and every
// `foreign_every`-th names a proposition that is not in the command.
class ScriptedModel : public plan::ModelBackend {
 public:
  int garbage_every{5};
  int foreign_every{0};
  bool fail{false};
  std::atomic<int> calls{0};
  std::vector<std::vector<std::string>> stops_seen;

  std::string name() const override { return "scripted"; }
  plan::Capabilities capabilities() const override {
    return {.score = false, .choose = false, .sample = true};
  }
  Result<std::vector<std::string>> Sample(
      const std::string& prompt, int n,
      const plan::CallOptions& options) override {
    ++calls;
    stops_seen.push_back(options.stop_strings);
    if (fail) {
      return MakeError(ErrorCode::kUnavailable, "backend.unavailable",
                       "scripted model is down");
    }
    if (prompt.ends_with("Explanation:")) {
      const std::string command = LastLineAfter(prompt, "Command: ");
      return std::vector<std::string>{
          " The robot must do what is asked.\n1. please " + command +
          "\n2. please " + command + "\n- kindly " + command +
          "\n3. no landmark here\n4. you should " + command + "\n"};
    }
    const std::string command = LastLineAfter(prompt, "Command: ");
    const std::vector<std::string> placeholders = {"a", "b", "c"};
    auto nbest = TranslateLifted(command, placeholders);
    std::vector<std::string> out;
    for (int i = 0; i < n; ++i) {
      const std::uint64_t s = options.seed + static_cast<std::uint64_t>(i);
      if (garbage_every > 0 && s % garbage_every == 0) {
        out.push_back(" I think the robot should go there F(");
      } else if (foreign_every > 0 && s % foreign_every == 1) {
        out.push_back(" F zebra");
      } else {
        out.push_back(nbest ? " `" + nbest->front().formula + "`."
                            : " no idea");
      }
    }
    return out;
  }
};

TEST(ModelTranslatorTest, PromptsEndWhereTheModelContinues) {
  const std::vector<std::string> placeholders = {"a", "b"};
  const std::string t = TranslationPrompt("go to a then b", placeholders);
  EXPECT_TRUE(t.ends_with("Command: go to a then b\nLTL:")) << t;
  EXPECT_NE(t.find("Propositions: a, b\n"), std::string::npos);
  EXPECT_NE(t.find("LTL: F a & G !b"), std::string::npos);  // an example
  const std::string p = ParaphrasePrompt("go to a", 3);
  EXPECT_TRUE(p.ends_with("Command: go to a\nExplanation:")) << p;
  EXPECT_NE(p.find("numbered 1. to 3."), std::string::npos);
}

TEST(ModelTranslatorTest, ParaphrasesAreNumberedOrBulletedLinesWithLandmarks) {
  const std::vector<std::string> placeholders = {"a", "b"};
  const Paraphrases p = ParseParaphrases(
      " Reach a first, b later.\n\n1. go to a and then b\n2) visit a, "
      "later b\n- go to a and then b\n* reach the goal\n3. first a, then "
      "b\n4. extra a b",
      3, placeholders);
  EXPECT_EQ(p.explanation, "Reach a first, b later.");
  EXPECT_EQ(p.texts,
            (std::vector<std::string>{"go to a and then b", "visit a, later b",
                                      "first a, then b"}));
  // "a" inside a word is no placeholder.
  EXPECT_TRUE(ParseParaphrases("1. drive away", 2, placeholders).texts.empty());
  EXPECT_TRUE(ParseParaphrases("", 2, placeholders).texts.empty());
}

TEST(ModelTranslatorTest, CleaningKeepsTheFormulaOnly) {
  EXPECT_EQ(CleanTranslation(" F a & G !b"), "F a & G !b");
  EXPECT_EQ(CleanTranslation("\n\n  LTL: `F (a & F b)`.\nmore text"),
            "F (a & F b)");
  EXPECT_EQ(CleanTranslation("\"G !c\""), "G !c");
  EXPECT_EQ(CleanTranslation("   \n"), "");
}

TEST(ModelTranslatorTest, PipelineParaphrasesThenSamplesEachText) {
  ScriptedModel model;
  model.garbage_every = 0;
  ModelTranslateOptions options;
  options.paraphrases = 3;
  options.samples = 4;
  const std::vector<std::string> placeholders = {"a", "b"};
  auto r =
      TranslateWithModel(model, "go to a and then to b", placeholders, options);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(r->texts,
            (std::vector<std::string>{"go to a and then to b",
                                      "please go to a and then to b",
                                      "kindly go to a and then to b"}));
  EXPECT_EQ(r->explanation, "The robot must do what is asked.");
  ASSERT_EQ(r->candidates.size(), 12u);
  EXPECT_EQ(r->candidates.front(), "F(a & Fb)");
  EXPECT_EQ(r->model_calls, 4);
  // The paraphrase call may write several lines; translations end at one.
  ASSERT_EQ(model.stops_seen.size(), 4u);
  EXPECT_TRUE(model.stops_seen[0].empty());
  EXPECT_EQ(model.stops_seen[1], std::vector<std::string>{"\n"});
}

TEST(ModelTranslatorTest, BackendsThatCannotSampleAreRefused) {
  auto registry = service::BackendRegistry::WithEmbedded();
  auto r = service::TranslateJson({{"text", "go to a"},
                                   {"props", {"a"}},
                                   {"backend", "embedded_untrained"}},
                                  {}, &registry);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().reason, "backend.unsupported");
  EXPECT_EQ(HttpStatusFor(r.error().code), 400);
}

class TranslateThroughModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_ = service::BackendRegistry::WithEmbedded();
    registry_.Add("scripted", model_);
  }
  Result<json> Translate(json body) {
    body["backend"] = "scripted";
    return service::TranslateJson(body, {}, &registry_);
  }
  std::shared_ptr<ScriptedModel> model_ = std::make_shared<ScriptedModel>();
  service::BackendRegistry registry_;
};

TEST_F(TranslateThroughModelTest, VotesOverSamplesAndCountsGarbage) {
  auto r = Translate({{"text", "Go to the kitchen, then the lounge."},
                      {"props", {"kitchen", "lounge"}},
                      {"samples", 10},
                      {"paraphrases", 2},
                      {"seed", 3}});
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ((*r)["formula"], "F(kitchen & Flounge)");
  EXPECT_EQ((*r)["backend"], "scripted");
  EXPECT_EQ((*r)["model_calls"], 3);
  EXPECT_EQ((*r)["paraphrases"].size(), 2u);
  EXPECT_EQ((*r)["candidates"].size(), 20u);
  const int errors = static_cast<int>((*r)["syntax_errors"].size());
  EXPECT_GE(errors, 2);
  EXPECT_EQ((*r)["votes"][0]["count"].get<int>() + errors, 20);
  EXPECT_DOUBLE_EQ((*r)["confidence"].get<double>(), 1.0);
  for (const json& e : (*r)["syntax_errors"]) {
    EXPECT_TRUE(e["reason"].get<std::string>().starts_with("ltl.parse"))
        << e.dump();
  }
  EXPECT_TRUE((*r)["nbest"].empty());
}

TEST_F(TranslateThroughModelTest, ForeignPropositionsAreRejectedSamples) {
  model_->foreign_every = 3;
  auto r = Translate({{"text", "visit a"}, {"props", {"a"}}, {"samples", 9}});
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ((*r)["formula"], "Fa");
  int foreign = 0;
  std::size_t last_index = 0;
  for (const json& e : (*r)["syntax_errors"]) {
    foreign += e["reason"] == "translate.unknown_proposition";
    EXPECT_GE(e["index"].get<std::size_t>(), last_index);  // in order
    last_index = e["index"];
  }
  EXPECT_GE(foreign, 2) << r->dump();
}

TEST_F(TranslateThroughModelTest, AllGarbageOrADeadModelIsABackendError) {
  model_->garbage_every = 1;
  auto garbage = Translate({{"text", "visit a"}, {"props", {"a"}}});
  ASSERT_FALSE(garbage.has_value());
  EXPECT_EQ(garbage.error().reason, "backend.bad_response");
  EXPECT_EQ(HttpStatusFor(garbage.error().code), 503);

  model_->fail = true;
  auto down = Translate({{"text", "visit a"}, {"props", {"a"}}});
  ASSERT_FALSE(down.has_value());
  EXPECT_EQ(down.error().reason, "backend.unavailable");
}

TEST_F(TranslateThroughModelTest, SameSeedSameAnswer) {
  const json body = {{"text", "never go to b, and visit a"},
                     {"props", {"a", "b"}},
                     {"samples", 7},
                     {"paraphrases", 3},
                     {"seed", 11}};
  auto x = Translate(body);
  auto y = Translate(body);
  ASSERT_TRUE(x.has_value() && y.has_value());
  (*x).erase("timing_ms");
  (*y).erase("timing_ms");
  EXPECT_EQ(*x, *y);
}

}  // namespace
}  // namespace selp::translate
