#include "selp/voting/equivalence_vote.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

namespace selp::voting {
namespace {

TEST(EquivalenceVoteTest, GroupsByLanguageNotBySpelling) {
  ltl::FormulaFactory factory;
  const std::vector<std::string> candidates = {
      "F a & F b", "F(b) & F(a)", "& F a F b", "F(a & F b)",
      "a U",       "!G!a & <>b",  "F(a & F b)"};
  auto vote = EquivalenceVote(factory, candidates);
  ASSERT_TRUE(vote.has_value()) << vote.error().ToString();
  ASSERT_EQ(vote->votes.size(), 2u);
  EXPECT_EQ(vote->votes[0].count, 4u);  // F a & F b, in four spellings
  EXPECT_EQ(vote->votes[0].indices, (std::vector<std::size_t>{0, 1, 2, 5}));
  EXPECT_EQ(vote->votes[1].count, 2u);
  EXPECT_DOUBLE_EQ(vote->confidence, 4.0 / 6.0);
  ASSERT_EQ(vote->syntax_errors.size(), 1u);
  EXPECT_EQ(vote->syntax_errors[0].index, 4u);
  // Interned duplicates are translated once.
  EXPECT_LE(vote->automaton_builds, 4u);
}

TEST(EquivalenceVoteTest, TiesGoToTheEarliestGroup) {
  ltl::FormulaFactory factory;
  auto vote = EquivalenceVote(
      factory, std::vector<std::string>{"G a", "F a", "F a", "G a"});
  ASSERT_TRUE(vote.has_value());
  EXPECT_EQ(vote->votes[0].formula, "Ga");
}

TEST(EquivalenceVoteTest, OrderIndependentUpToTieBreak) {
  ltl::FormulaFactory factory;
  std::vector<std::string> candidates = {
      "F a & F b",   "F b & F a", "F a & F b & (c | !c)",
      "F(a & F b)",  "G !c",      "!F c",
      "G !c",        "F a & F b", "G(a -> F b)",
      "F(a & X F b)"};
  auto reference = EquivalenceVote(factory, candidates);
  ASSERT_TRUE(reference.has_value());
  std::mt19937_64 rng(9);
  for (int i = 0; i < 50; ++i) {
    std::shuffle(candidates.begin(), candidates.end(), rng);
    auto vote = EquivalenceVote(factory, candidates);
    ASSERT_TRUE(vote.has_value());
    EXPECT_EQ(vote->votes[0].count, 4u);
    EXPECT_EQ(vote->votes[0].count, reference->votes[0].count);
    EXPECT_EQ(vote->votes.size(), reference->votes.size());
    EXPECT_DOUBLE_EQ(vote->confidence, reference->confidence);
  }
}

TEST(EquivalenceVoteTest, NothingToVoteOn) {
  ltl::FormulaFactory factory;
  auto empty = EquivalenceVote(factory, std::vector<std::string>{});
  ASSERT_FALSE(empty.has_value());
  EXPECT_EQ(empty.error().reason, "voting.no_candidates");
  auto junk =
      EquivalenceVote(factory, std::vector<std::string>{"(", "a U", ")"});
  ASSERT_FALSE(junk.has_value());
  EXPECT_EQ(junk.error().reason, "voting.no_valid_candidates");
  EXPECT_EQ(junk.error().violations.size(), 3u);
}

TEST(EquivalenceVoteTest, SemanticsDecideTheGroups) {
  // G F a and F G a agree on finite traces ("a at the end"), not on
  // infinite ones; X a and N a the other way round.
  const std::vector<std::string> candidates = {
      "G F a", "G F a & F a", "F G a", "X a", "N a", "G(F(a))", "("};
  ltl::FormulaFactory factory;
  VoteOptions ltlf;
  auto finite = EquivalenceVote(factory, candidates, ltlf);
  ASSERT_TRUE(finite.has_value()) << finite.error().ToString();
  ASSERT_EQ(finite->votes.size(), 3u);
  EXPECT_EQ(finite->votes[0].count, 4u);  // GFa, GFa & Fa, FGa, G(F(a))
  VoteOptions ltl;
  ltl.semantics = Semantics::kLtl;
  auto infinite = EquivalenceVote(factory, candidates, ltl);
  ASSERT_TRUE(infinite.has_value()) << infinite.error().ToString();
  ASSERT_EQ(infinite->votes.size(), 3u);
  EXPECT_EQ(infinite->votes[0].formula, "GFa");
  EXPECT_EQ(infinite->votes[0].count, 3u);  // GFa, GFa & Fa, G(F(a))
  EXPECT_EQ(infinite->votes[1].count, 2u);  // X a, N a
  EXPECT_EQ(infinite->votes[1].indices, (std::vector<std::size_t>{3, 4}));
  EXPECT_EQ(infinite->votes[2].formula, "FGa");
  EXPECT_EQ(infinite->votes[2].count, 1u);
  EXPECT_EQ(infinite->syntax_errors.size(), 1u);
  EXPECT_DOUBLE_EQ(infinite->confidence, 0.5);
}

}  // namespace
}  // namespace selp::voting
