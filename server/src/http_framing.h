// Strict HTTP/1.1 request-head parsing (RFC 9112 §2-§6). The connection
// layer calls ParseRequestHead() on the bytes received so far; a head is
// either incomplete, complete, or rejected with the status to answer. Any
// rejection closes the connection, so that bytes of an unread body are never
// read as a new request. Pure functions: no sockets, no threads (fuzzed by
// tests/fuzz/http_head_fuzzer.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace selp::server::internal {

struct HeadLimits {
  // The request line, header fields and their CRLFs.
  std::size_t max_head_bytes{64 * 1024};
  std::size_t max_header_fields{100};
  std::size_t max_request_line_bytes{8 * 1024};
};

struct RequestHead {
  std::string method;
  std::string target;    // as sent, e.g. "/plan?x=1"
  std::string path;      // the target without its query
  int minor_version{1};  // HTTP/1.<minor_version>
  std::vector<std::pair<std::string, std::string>> headers;
  // Content-Length's value, 0 when absent.
  std::uint64_t content_length{0};
  bool has_content_length{false};
  bool has_transfer_encoding{false};
  bool keep_alive{true};
  bool expect_continue{false};
  // Bytes of the head, including the empty line that ends it.
  std::size_t head_bytes{0};
};

// Why a head was rejected: the status to answer (400, 414, 431) and the
// problem's reason and detail.
struct HeadError {
  int status{400};
  std::string reason;
  std::string detail;
};

struct HeadIncomplete {};

using HeadParse = std::variant<HeadIncomplete, RequestHead, HeadError>;

// Parses the request head at the front of `data`. Leading empty lines are
// skipped (RFC 9112 §2.2). Rejects: a request line that is not
// `method SP origin-form SP HTTP/1.x`, header names with whitespace before
// the colon, obsolete line folding, control characters, a head over
// `limits` (431; an over-long request line is 414), a Content-Length that is
// not a plain decimal or that is repeated with different values or given as
// a list, Transfer-Encoding together with Content-Length, and a missing or
// repeated Host in HTTP/1.1.
HeadParse ParseRequestHead(std::string_view data, const HeadLimits& limits);

// The reason phrase of an HTTP status (status lines and problem titles).
std::string_view StatusText(int status);

}  // namespace selp::server::internal
