#include "selp/common/stop_token.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace selp {
namespace {

using namespace std::chrono_literals;
using Clock = StopToken::Clock;

TEST(StopTokenTest, DefaultTokenNeverStops) {
  const StopToken token;
  EXPECT_FALSE(token.ShouldStop());
  EXPECT_FALSE(token.cancelled());
  EXPECT_FALSE(token.deadline().has_value());
}

TEST(StopTokenTest, StopsOncePastItsDeadline) {
  const auto past = Clock::now() - 1ms;
  const StopToken expired = StopToken::WithDeadline(past);
  EXPECT_TRUE(expired.ShouldStop());
  EXPECT_FALSE(expired.cancelled());
  EXPECT_EQ(expired.deadline(), past);

  const StopToken later = StopToken::WithDeadline(Clock::now() + 1h);
  EXPECT_FALSE(later.ShouldStop());
}

TEST(StopTokenTest, WithTimeoutCountsFromNow) {
  const auto before = Clock::now();
  const StopToken token = StopToken::WithTimeout(10min);
  const auto after = Clock::now();
  ASSERT_TRUE(token.deadline().has_value());
  EXPECT_GE(*token.deadline(), before + 10min);
  EXPECT_LE(*token.deadline(), after + 10min);
  EXPECT_FALSE(token.ShouldStop());

  EXPECT_TRUE(StopToken::WithTimeout(0ns).ShouldStop());
}

TEST(StopTokenTest, ShortTimeoutExpires) {
  const StopToken token = StopToken::WithTimeout(20ms);
  const auto give_up = Clock::now() + 10s;
  while (!token.ShouldStop() && Clock::now() < give_up) {
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(token.ShouldStop());
}

TEST(StopTokenTest, DeadlineExceededError) {
  const Error error = StopToken::WithTimeout(0ns).StopError("automata.build");
  EXPECT_EQ(error.code, ErrorCode::kDeadlineExceeded);
  EXPECT_EQ(error.reason, "automata.build.deadline_exceeded");
  EXPECT_FALSE(error.message.empty());
}

TEST(StopSourceTest, CancelStopsEveryToken) {
  StopSource source;
  const StopToken a = source.Token();
  const StopToken b = source.Token(Clock::now() + 1h);
  EXPECT_FALSE(a.ShouldStop());
  EXPECT_FALSE(b.ShouldStop());
  source.Cancel();
  EXPECT_TRUE(a.ShouldStop());
  EXPECT_TRUE(a.cancelled());
  EXPECT_TRUE(b.ShouldStop());
  EXPECT_TRUE(b.cancelled());
  source.Cancel();  // idempotent
  EXPECT_TRUE(a.cancelled());
}

TEST(StopSourceTest, TokensOfDifferentSourcesAreIndependent) {
  StopSource first;
  StopSource second;
  const StopToken token = second.Token();
  first.Cancel();
  EXPECT_FALSE(token.ShouldStop());
}

TEST(StopSourceTest, TokenWithDeadlineCarriesIt) {
  StopSource source;
  const auto deadline = Clock::now() + 5min;
  EXPECT_EQ(source.Token(deadline).deadline(), deadline);
  EXPECT_FALSE(source.Token().deadline().has_value());
}

TEST(StopSourceTest, CancellationWinsInStopError) {
  StopSource source;
  const StopToken token = source.Token(Clock::now() - 1s);  // also expired
  source.Cancel();
  const Error error = token.StopError("decode");
  EXPECT_EQ(error.code, ErrorCode::kCancelled);
  EXPECT_EQ(error.reason, "decode.cancelled");
}

TEST(StopSourceTest, CancelFromAnotherThreadIsSeen) {
  StopSource source;
  const StopToken token = source.Token();
  std::thread canceller([&source] {
    std::this_thread::sleep_for(5ms);
    source.Cancel();
  });
  const auto give_up = Clock::now() + 10s;
  while (!token.ShouldStop() && Clock::now() < give_up) {
    std::this_thread::yield();
  }
  canceller.join();
  EXPECT_TRUE(token.ShouldStop());
}

TEST(StopTokenTest, TightenedTakesTheEarlierDeadline) {
  const auto soon = Clock::now() + 1min;
  const auto later = Clock::now() + 1h;

  EXPECT_EQ(StopToken().Tightened(later).deadline(), later);
  EXPECT_EQ(StopToken::WithDeadline(later).Tightened(soon).deadline(), soon);
  EXPECT_EQ(StopToken::WithDeadline(soon).Tightened(later).deadline(), soon)
      << "tightening never extends a deadline";
}

TEST(StopTokenTest, TightenedSharesCancellation) {
  StopSource source;
  const StopToken parent = source.Token();
  const StopToken child = parent.Tightened(Clock::now() + 1h);
  EXPECT_FALSE(child.ShouldStop());
  source.Cancel();
  EXPECT_TRUE(child.cancelled());
  EXPECT_TRUE(child.ShouldStop());
}

TEST(StopTokenTest, TightenedLeavesTheOriginalAlone) {
  const StopToken original;
  const StopToken tightened = original.Tightened(Clock::now() - 1s);
  EXPECT_TRUE(tightened.ShouldStop());
  EXPECT_FALSE(original.ShouldStop());
  EXPECT_FALSE(original.deadline().has_value());
}

TEST(StopPollerTest, ChecksTheTokenOncePerPeriod) {
  StopSource source;
  const StopToken token = source.Token();
  source.Cancel();
  StopPoller poller(token, 4);
  EXPECT_FALSE(poller.Tick());
  EXPECT_FALSE(poller.Tick());
  EXPECT_FALSE(poller.Tick());
  EXPECT_TRUE(poller.Tick()) << "the 4th tick reads the token";
  EXPECT_FALSE(poller.Tick()) << "the count restarts";
  EXPECT_FALSE(poller.Tick());
  EXPECT_FALSE(poller.Tick());
  EXPECT_TRUE(poller.Tick());
}

TEST(StopPollerTest, NeverStopsForATokenThatNeverStops) {
  const StopToken token;
  StopPoller poller(token, 3);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(poller.Tick());
}

TEST(StopPollerTest, PeriodOneChecksEveryTick) {
  StopSource source;
  const StopToken token = source.Token();
  StopPoller poller(token, 1);
  EXPECT_FALSE(poller.Tick());
  source.Cancel();
  EXPECT_TRUE(poller.Tick());
}

TEST(StopPollerTest, DefaultPeriodSeesADeadlineWithinOnePeriod) {
  const StopToken token = StopToken::WithTimeout(0ns);
  StopPoller poller(token);
  int ticks = 0;
  while (!poller.Tick() && ticks < 100000) ++ticks;
  EXPECT_EQ(ticks + 1, 1024);
}

}  // namespace
}  // namespace selp
