#include "selp/automata/dfa_cache.h"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "selp/automata/ltlf_to_dfa.h"
#include "selp/ltl/parser.h"

namespace selp::automata {
namespace {

Alphabet OneHot() { return Alphabet::OneHot({"a", "b", "c"}).value(); }

TEST(DfaCacheTest, SameFormulaAndAlphabetIsAHitAcrossFactories) {
  DfaCache cache(8);
  ltl::FormulaFactory f1, f2;
  auto first =
      cache.Get(ltl::ParseFormula(f1, "F a & G !b").value(), OneHot(), {});
  auto second =
      cache.Get(ltl::ParseFormula(f2, "G !b & F a").value(), OneHot(), {});
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->get(), second->get());
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(cache.misses(), 1u);
  // The cached automaton is the one LtlfToDfa builds.
  auto fresh =
      LtlfToDfa(ltl::ParseFormula(f1, "F a & G !b").value(), OneHot(), {});
  ASSERT_TRUE(fresh);
  EXPECT_EQ((*first)->num_states(), fresh->num_states());
}

TEST(DfaCacheTest, AlphabetIsPartOfTheKey) {
  DfaCache cache(8);
  ltl::FormulaFactory f;
  const ltl::Formula a = ltl::ParseFormula(f, "F a").value();
  auto onehot = cache.Get(a, OneHot(), {});
  auto full = cache.Get(a, Alphabet::Full({"a", "b", "c"}).value(), {});
  auto fewer = cache.Get(a, Alphabet::OneHot({"a", "b"}).value(), {});
  ASSERT_TRUE(onehot && full && fewer);
  EXPECT_EQ(cache.misses(), 3u);
  EXPECT_EQ(cache.hits(), 0u);
  EXPECT_EQ((*full)->alphabet().size(), 8u);
}

TEST(DfaCacheTest, EvictsLeastRecentlyUsedAndDoesNotCacheFailures) {
  DfaCache cache(2);
  ltl::FormulaFactory f;
  auto get = [&](const char* text) {
    return cache.Get(ltl::ParseFormula(f, text).value(), OneHot(), {});
  };
  ASSERT_TRUE(get("F a") && get("F b") && get("F a") && get("F c"));
  EXPECT_EQ(cache.size(), 2u);
  const auto misses = cache.misses();
  ASSERT_TRUE(get("F a"));  // kept: used more recently than F b
  EXPECT_EQ(cache.misses(), misses);
  ASSERT_TRUE(get("F b"));  // evicted
  EXPECT_EQ(cache.misses(), misses + 1);

  Budget tiny;
  tiny.max_states = 2;
  auto over = cache.Get(ltl::ParseFormula(f, "F(a & X(b & X c))").value(),
                        OneHot(), tiny);
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().reason, "automata.budget_exceeded");
  auto again = cache.Get(ltl::ParseFormula(f, "F(a & X(b & X c))").value(),
                         OneHot(), {});
  EXPECT_TRUE(again);
}

TEST(DfaCacheTest, ConcurrentUseIsSafe) {
  DfaCache cache(4);
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      ltl::FormulaFactory f;
      const char* texts[] = {"F a", "F b & G !c", "a U b", "G(a -> F c)",
                             "F a & F b & F c"};
      for (int i = 0; i < 200; ++i) {
        auto dfa = cache.Get(ltl::ParseFormula(f, texts[(i + t) % 5]).value(),
                             OneHot(), {});
        if (!dfa) ++failures;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(cache.hits() + cache.misses(), 800u);
  EXPECT_LE(cache.size(), 4u);
}

}  // namespace
}  // namespace selp::automata
