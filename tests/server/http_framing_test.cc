// The strict request-head parser of selpd's connection layer
// (server/src/http_framing.h): what RFC 9112 §6.3 makes ambiguous is
// rejected, everything else is framed exactly.
#include "http_framing.h"

#include <string>
#include <variant>

#include <gtest/gtest.h>

namespace selp::server::internal {
namespace {

HeadParse Parse(const std::string& text, HeadLimits limits = {}) {
  return ParseRequestHead(text, limits);
}

// The status of a rejected head, 0 if accepted, -1 if incomplete.
int Status(const std::string& text, HeadLimits limits = {}) {
  const HeadParse parsed = Parse(text, limits);
  if (const auto* error = std::get_if<HeadError>(&parsed)) {
    return error->status;
  }
  return std::holds_alternative<RequestHead>(parsed) ? 0 : -1;
}

std::string Post(const std::string& fields) {
  return "POST /plan HTTP/1.1\r\nHost: x\r\n" + fields + "\r\n";
}

TEST(HttpFramingTest, FramesAWellFormedHead) {
  const std::string text =
      "\r\nPOST /plan?x=1 HTTP/1.1\r\nHost: a\r\nContent-Length: 12\r\n"
      "X-Request-Id:  id-1 \r\n\r\n{\"body\":1}..";
  const HeadParse parsed = Parse(text);
  const auto* head = std::get_if<RequestHead>(&parsed);
  ASSERT_NE(head, nullptr);
  EXPECT_EQ(head->method, "POST");
  EXPECT_EQ(head->target, "/plan?x=1");
  EXPECT_EQ(head->path, "/plan");
  EXPECT_EQ(head->content_length, 12u);
  EXPECT_TRUE(head->keep_alive);
  EXPECT_EQ(head->head_bytes, text.find("{"));
  ASSERT_EQ(head->headers.size(), 3u);
  EXPECT_EQ(head->headers[2].second, "id-1");
}

TEST(HttpFramingTest, IncompleteHeadWaitsForMore) {
  EXPECT_EQ(Status("GET /healthz HTTP/1.1\r\nHost: x\r\n"), -1);
  EXPECT_EQ(Status(""), -1);
}

TEST(HttpFramingTest, RejectsAmbiguousContentLength) {
  for (const char* value :
       {"abc", "0x40", "23abc", "+23", "-1", "23, 23", "2 3", ""}) {
    EXPECT_EQ(Status(Post(std::string("Content-Length: ") + value + "\r\n")),
              400)
        << value;
  }
  EXPECT_EQ(Status(Post("Content-Length: 2\r\nContent-Length: 3\r\n")), 400);
  EXPECT_EQ(Status(Post("Content-Length: 2\r\nContent-Length: 2\r\n")), 0);
  EXPECT_EQ(Status(Post("Transfer-Encoding: chunked\r\nContent-Length: 2\r\n")),
            400);
}

TEST(HttpFramingTest, RejectsWhitespaceBeforeColonAndFolding) {
  EXPECT_EQ(Status(Post("Transfer-Encoding : chunked\r\n")), 400);
  EXPECT_EQ(Status(Post("X-A: 1\r\n  folded\r\n")), 400);
  EXPECT_EQ(Status(Post("NoColon\r\n")), 400);
  EXPECT_EQ(Status(Post("X-A: a\x01z\r\n")), 400);
}

TEST(HttpFramingTest, RejectsBadRequestLinesAndHosts) {
  EXPECT_EQ(Status("NONSENSE\r\n\r\n"), 400);
  EXPECT_EQ(Status("GET healthz HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(Status("GET /healthz HTTP/2.0\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(Status("GET /healthz HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(Status("GET /healthz HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n"), 400);
  EXPECT_EQ(Status("GET /healthz HTTP/1.0\r\n\r\n"), 0);
}

TEST(HttpFramingTest, LimitsTheHead) {
  std::string many = "GET / HTTP/1.1\r\nHost: x\r\n";
  for (int i = 0; i < 100; ++i) many += "X-" + std::to_string(i) + ": v\r\n";
  EXPECT_EQ(Status(many + "\r\n"), 431);
  EXPECT_EQ(Status(many), 431) << "known before the head ends";
  const std::string big =
      "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(70000, 'a');
  EXPECT_EQ(Status(big), 431);
  EXPECT_EQ(Status("GET /" + std::string(9000, 'a')), 414);
}

TEST(HttpFramingTest, ConnectionHeaderDecidesKeepAlive) {
  const auto keep_alive = [](const std::string& text) {
    const HeadParse parsed = Parse(text);
    return std::get<RequestHead>(parsed).keep_alive;
  };
  EXPECT_FALSE(
      keep_alive("GET / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  EXPECT_FALSE(keep_alive("GET / HTTP/1.0\r\n\r\n"));
  EXPECT_TRUE(keep_alive("GET / HTTP/1.0\r\nConnection: keep-alive\r\n\r\n"));
}

}  // namespace
}  // namespace selp::server::internal
