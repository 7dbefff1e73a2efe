#include "selp/common/error.h"

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selp/common/check.h"

namespace selp {
namespace {

using ::testing::MatchesRegex;

constexpr ErrorCode kAllCodes[] = {
    ErrorCode::kOk,
    ErrorCode::kCancelled,
    ErrorCode::kInvalidArgument,
    ErrorCode::kDeadlineExceeded,
    ErrorCode::kNotFound,
    ErrorCode::kResourceExhausted,
    ErrorCode::kFailedPrecondition,
    ErrorCode::kOutOfRange,
    ErrorCode::kUnimplemented,
    ErrorCode::kInternal,
    ErrorCode::kUnavailable,
};

TEST(ErrorCodeTest, NamesAreTheGoogleRpcNames) {
  EXPECT_EQ(ErrorCodeName(ErrorCode::kOk), "OK");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kCancelled), "CANCELLED");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kInvalidArgument), "INVALID_ARGUMENT");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kDeadlineExceeded), "DEADLINE_EXCEEDED");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kNotFound), "NOT_FOUND");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kResourceExhausted), "RESOURCE_EXHAUSTED");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kFailedPrecondition),
            "FAILED_PRECONDITION");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kOutOfRange), "OUT_OF_RANGE");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kUnimplemented), "UNIMPLEMENTED");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kInternal), "INTERNAL");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kUnavailable), "UNAVAILABLE");
}

TEST(ErrorCodeTest, NamesAreDistinctUpperSnakeCase) {
  std::set<std::string> names;
  for (ErrorCode code : kAllCodes) {
    const std::string name(ErrorCodeName(code));
    EXPECT_THAT(name, MatchesRegex("[A-Z]+(_[A-Z]+)*"));
    names.insert(name);
  }
  EXPECT_EQ(names.size(), std::size(kAllCodes));
}

TEST(ErrorCodeTest, UnknownValueHasAName) {
  EXPECT_EQ(ErrorCodeName(static_cast<ErrorCode>(999)), "UNKNOWN");
  EXPECT_EQ(HttpStatusFor(static_cast<ErrorCode>(999)), 500);
}

// The mapping table of schemas/README.md, "Errors" (google.rpc code.proto).
TEST(ErrorCodeTest, HttpStatusFollowsTheMappingTable) {
  struct Row {
    ErrorCode code;
    int status;
  };
  const std::vector<Row> table = {
      {ErrorCode::kOk, 200},
      {ErrorCode::kInvalidArgument, 400},
      {ErrorCode::kFailedPrecondition, 400},
      {ErrorCode::kOutOfRange, 400},
      {ErrorCode::kNotFound, 404},
      {ErrorCode::kResourceExhausted, 429},
      {ErrorCode::kCancelled, 499},
      {ErrorCode::kInternal, 500},
      {ErrorCode::kUnimplemented, 501},
      {ErrorCode::kUnavailable, 503},
      {ErrorCode::kDeadlineExceeded, 504},
  };
  ASSERT_EQ(table.size(), std::size(kAllCodes)) << "a code is missing";
  for (const Row& row : table) {
    EXPECT_EQ(HttpStatusFor(row.code), row.status) << ErrorCodeName(row.code);
  }
}

TEST(ErrorCodeTest, OnlyInternalMapsTo500) {
  for (ErrorCode code : kAllCodes) {
    if (code == ErrorCode::kInternal) continue;
    EXPECT_NE(HttpStatusFor(code), 500) << ErrorCodeName(code);
  }
}

TEST(ErrorTest, DefaultIsInternal) {
  const Error error;
  EXPECT_EQ(error.code, ErrorCode::kInternal);
  EXPECT_TRUE(error.violations.empty());
}

TEST(ErrorTest, WithPointerOnAnErrorWithoutViolationsAddsOne) {
  const Error error{ErrorCode::kInvalidArgument,
                    "unexpected ')'",
                    "ltl.parse.unexpected_token",
                    {}};
  const Error located = error.WithPointer("/formula");
  ASSERT_EQ(located.violations.size(), 1u);
  EXPECT_EQ(located.violations[0].pointer, "/formula");
  EXPECT_EQ(located.violations[0].detail, "unexpected ')'");
  EXPECT_FALSE(located.violations[0].span.has_value());
  EXPECT_EQ(located.code, error.code);
  EXPECT_EQ(located.reason, error.reason);
  EXPECT_EQ(located.message, error.message);
  EXPECT_TRUE(error.violations.empty()) << "the original is unchanged";
}

TEST(ErrorTest, WithPointerPrefixesEveryViolation) {
  const Error error{ErrorCode::kInvalidArgument,
                    "two problems",
                    "request.invalid",
                    {{"/ltl", "bad", Span{3, 4}}, {"", "also bad", {}}}};
  const Error located = error.WithPointer("/constraints/0");
  ASSERT_EQ(located.violations.size(), 2u);
  EXPECT_EQ(located.violations[0].pointer, "/constraints/0/ltl");
  EXPECT_EQ(located.violations[0].detail, "bad");
  EXPECT_EQ(located.violations[0].span, (Span{3, 4}));
  EXPECT_EQ(located.violations[1].pointer, "/constraints/0");
  EXPECT_EQ(located.violations[1].detail, "also bad");
}

TEST(ErrorTest, WithPointerNests) {
  const Error error{ErrorCode::kInvalidArgument, "m", "r", {}};
  const Error located = error.WithPointer("/b").WithPointer("/a");
  ASSERT_EQ(located.violations.size(), 1u);
  EXPECT_EQ(located.violations[0].pointer, "/a/b");
}

TEST(ErrorTest, ToStringJoinsReasonAndMessage) {
  EXPECT_EQ((Error{ErrorCode::kInvalidArgument,
                   "unexpected ')'",
                   "ltl.parse.unexpected_token",
                   {}})
                .ToString(),
            "ltl.parse.unexpected_token: unexpected ')'");
  EXPECT_EQ((Error{ErrorCode::kInternal, "just text", "", {}}).ToString(),
            "just text");
}

Result<int> ParsePositive(int value) {
  if (value <= 0) {
    return MakeError(ErrorCode::kOutOfRange, "test.not_positive",
                     "value must be positive",
                     {{"/value", "got " + std::to_string(value), Span{0, 1}}});
  }
  return value;
}

TEST(MakeErrorTest, BuildsAnUnexpectedResult) {
  const Result<int> ok = ParsePositive(3);
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(*ok, 3);

  const Result<int> bad = ParsePositive(-2);
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().code, ErrorCode::kOutOfRange);
  EXPECT_EQ(bad.error().reason, "test.not_positive");
  EXPECT_EQ(bad.error().message, "value must be positive");
  ASSERT_EQ(bad.error().violations.size(), 1u);
  EXPECT_EQ(bad.error().violations[0].pointer, "/value");
  EXPECT_EQ(bad.error().violations[0].detail, "got -2");
  EXPECT_EQ(bad.error().violations[0].span, (Span{0, 1}));
}

TEST(MakeErrorTest, WorksForVoidResultsAndChains) {
  auto check = [](bool ok) -> Result<void> {
    if (!ok) return MakeError(ErrorCode::kNotFound, "test.missing", "gone");
    return {};
  };
  EXPECT_TRUE(check(true).has_value());
  const Result<void> missing = check(false);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_TRUE(missing.error().violations.empty());

  const Result<int> doubled =
      ParsePositive(4).and_then([](int v) -> Result<int> { return 2 * v; });
  EXPECT_EQ(doubled.value(), 8);
  const Result<int> failed =
      ParsePositive(0).and_then([](int v) -> Result<int> { return 2 * v; });
  ASSERT_FALSE(failed.has_value());
  EXPECT_EQ(failed.error().reason, "test.not_positive");
}

TEST(UnexpectedTest, WrapsAnExistingError) {
  const Result<int> result =
      Unexpected(Error{ErrorCode::kUnavailable, "down", "backend.down", {}});
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().code, ErrorCode::kUnavailable);
  EXPECT_EQ(result.error().reason, "backend.down");
}

// Named, so that __func__ in the message is predictable.
void RequireSmall(int value, const std::string& label) {
  SELP_THROW_UNLESS(value < 10, value, label);
}

void RequirePositive(int value) { SELP_THROW_UNLESS(value > 0); }

TEST(CheckTest, ThrowUnlessPassesWhenTheConditionHolds) {
  EXPECT_NO_THROW(RequireSmall(3, "three"));
  EXPECT_NO_THROW(RequirePositive(1));
}

TEST(CheckTest, ThrowUnlessMessageNamesConditionFunctionFileLineAndValues) {
  try {
    RequireSmall(12, "twelve");
    FAIL() << "expected an exception";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(),
                MatchesRegex("Failure at .*error_test\\.cc:[0-9]+ in "
                             "RequireSmall\\(\\): condition 'value < 10' "
                             "failed\\. Values: 12 twelve\\."));
  }
}

TEST(CheckTest, ThrowUnlessWithoutValuesOmitsTheValuesPart) {
  try {
    RequirePositive(0);
    FAIL() << "expected an exception";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(),
                MatchesRegex("Failure at .*error_test\\.cc:[0-9]+ in "
                             "RequirePositive\\(\\): condition 'value > 0' "
                             "failed\\."));
  }
}

TEST(CheckTest, ThrowUnlessEvaluatesValuesOnlyOnFailure) {
  int evaluations = 0;
  auto counted = [&] { return ++evaluations; };
  SELP_THROW_UNLESS(true, counted());
  EXPECT_EQ(evaluations, 0);
  EXPECT_THROW(SELP_THROW_UNLESS(false, counted()), std::logic_error);
  EXPECT_EQ(evaluations, 1);
}

TEST(CheckDeathTest, DemandAbortsWithTheCondition) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(SELP_DEMAND(1 + 1 == 3), "condition '1 \\+ 1 == 3' failed");
}

}  // namespace
}  // namespace selp
