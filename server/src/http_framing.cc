#include "http_framing.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "selp/common/text.h"

namespace selp::server::internal {
namespace {

// RFC 9110 §5.6.2 tchar.
bool IsTokenChar(char c) {
  if (std::isalnum(static_cast<unsigned char>(c))) return true;
  switch (c) {
    case '!':
    case '#':
    case '$':
    case '%':
    case '&':
    case '\'':
    case '*':
    case '+':
    case '-':
    case '.':
    case '^':
    case '_':
    case '`':
    case '|':
    case '~':
      return true;
    default:
      return false;
  }
}

bool IsToken(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), IsTokenChar);
}

// Field values may hold visible ASCII, obs-text, SP and HTAB (RFC 9110 §5.5).
bool IsFieldValue(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == '\t' || (u >= 0x20 && u != 0x7f);
  });
}

// The request target's characters: visible ASCII only.
bool IsTarget(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u > 0x20 && u < 0x7f;
  });
}

std::string_view TrimOws(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) {
    text.remove_prefix(1);
  }
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) {
    text.remove_suffix(1);
  }
  return text;
}

HeadError Bad(std::string detail) {
  return {400, "http.bad_request", std::move(detail)};
}

HeadError TooLarge(std::string detail) {
  return {431, "http.header_too_large", std::move(detail)};
}

// Whether the comma-separated `value` lists `token` (case-insensitive).
bool ListHas(std::string_view value, std::string_view token) {
  while (!value.empty()) {
    const std::size_t comma = value.find(',');
    if (EqualsIgnoreCase(TrimOws(value.substr(0, comma)), token)) return true;
    if (comma == std::string_view::npos) break;
    value.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace

HeadParse ParseRequestHead(std::string_view data, const HeadLimits& limits) {
  std::size_t start = 0;
  while (data.substr(start, 2) == "\r\n") start += 2;
  const std::size_t end = data.find("\r\n\r\n", start);
  const std::size_t line_end = data.find("\r\n", start);
  if (line_end == std::string_view::npos || line_end >= end) {
    // The request line is still arriving (or is the whole head).
    const std::size_t line_bytes =
        (line_end == std::string_view::npos ? data.size() : line_end) - start;
    if (line_bytes > limits.max_request_line_bytes) {
      return HeadError{414, "http.uri_too_long",
                       "the request line exceeds " +
                           std::to_string(limits.max_request_line_bytes) +
                           " bytes"};
    }
  }
  if (end == std::string_view::npos) {
    if (data.size() - start > limits.max_head_bytes) {
      return TooLarge("the request head exceeds " +
                      std::to_string(limits.max_head_bytes) + " bytes");
    }
    // Enough lines without an end are already too many fields.
    if (static_cast<std::size_t>(
            std::count(data.begin() + start, data.end(), '\n')) >
        limits.max_header_fields + 1) {
      return TooLarge("the request has more than " +
                      std::to_string(limits.max_header_fields) +
                      " header fields");
    }
    return HeadIncomplete{};
  }
  RequestHead head;
  head.head_bytes = end + 4;
  if (head.head_bytes - start > limits.max_head_bytes) {
    return TooLarge("the request head exceeds " +
                    std::to_string(limits.max_head_bytes) + " bytes");
  }

  // request-line = method SP request-target SP HTTP-version
  const std::string_view line = data.substr(start, line_end - start);
  if (line.size() > limits.max_request_line_bytes) {
    return HeadError{414, "http.uri_too_long",
                     "the request line exceeds " +
                         std::to_string(limits.max_request_line_bytes) +
                         " bytes"};
  }
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 =
      sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos) {
    return Bad("the request line is not 'METHOD /path HTTP/1.1'");
  }
  const std::string_view method = line.substr(0, sp1);
  const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::string_view version = line.substr(sp2 + 1);
  if (!IsToken(method)) return Bad("the request method is not a token");
  if (!IsTarget(target) || (target.front() != '/' && target != "*")) {
    return Bad("the request target must be an absolute path");
  }
  if (version == "HTTP/1.1") {
    head.minor_version = 1;
  } else if (version == "HTTP/1.0") {
    head.minor_version = 0;
  } else {
    return Bad("only HTTP/1.0 and HTTP/1.1 are served");
  }
  head.method = method;
  head.target = target;
  head.path = target.substr(0, target.find('?'));

  int hosts = 0;
  bool close = false;
  bool keep_alive_token = false;
  for (std::size_t pos = line_end + 2; pos < end + 2;) {
    const std::size_t eol = data.find("\r\n", pos);
    const std::string_view field = data.substr(pos, eol - pos);
    pos = eol + 2;
    if (head.headers.size() >= limits.max_header_fields) {
      return TooLarge("the request has more than " +
                      std::to_string(limits.max_header_fields) +
                      " header fields");
    }
    if (field.front() == ' ' || field.front() == '\t') {
      return Bad("obsolete line folding is not accepted");
    }
    const std::size_t colon = field.find(':');
    if (colon == std::string_view::npos) {
      return Bad("a header field has no ':'");
    }
    const std::string_view name = field.substr(0, colon);
    if (!IsToken(name)) {
      // Includes whitespace before the colon (RFC 9112 §5.1: reject).
      return Bad("malformed header field name '" +
                 std::string(name.substr(0, 64)) + "'");
    }
    const std::string_view value = TrimOws(field.substr(colon + 1));
    if (!IsFieldValue(value)) {
      return Bad("header field '" + std::string(name) +
                 "' has control characters");
    }
    if (EqualsIgnoreCase(name, "Content-Length")) {
      std::uint64_t length = 0;
      const auto [ptr, ec] =
          std::from_chars(value.data(), value.data() + value.size(), length);
      const bool digits =
          !value.empty() && std::all_of(value.begin(), value.end(), [](char c) {
            return c >= '0' && c <= '9';
          });
      if (!digits) {
        return Bad("Content-Length must be one decimal number, got '" +
                   std::string(value.substr(0, 64)) + "'");
      }
      if (ec == std::errc::result_out_of_range) {
        length = UINT64_MAX;  // rejected as too large by the caller
      }
      if (head.has_content_length && length != head.content_length) {
        return Bad("conflicting Content-Length headers");
      }
      head.has_content_length = true;
      head.content_length = length;
    } else if (EqualsIgnoreCase(name, "Transfer-Encoding")) {
      head.has_transfer_encoding = true;
    } else if (EqualsIgnoreCase(name, "Host")) {
      ++hosts;
    } else if (EqualsIgnoreCase(name, "Connection")) {
      close |= ListHas(value, "close");
      keep_alive_token |= ListHas(value, "keep-alive");
    } else if (EqualsIgnoreCase(name, "Expect")) {
      head.expect_continue = EqualsIgnoreCase(value, "100-continue");
    }
    head.headers.emplace_back(name, value);
  }
  if (head.has_transfer_encoding && head.has_content_length) {
    return Bad("Transfer-Encoding and Content-Length together are ambiguous");
  }
  if (head.minor_version == 1 && hosts != 1) {
    return Bad("an HTTP/1.1 request needs exactly one Host header");
  }
  head.keep_alive = !close && (head.minor_version == 1 || keep_alive_token);
  return head;
}

std::string_view StatusText(int status) {
  switch (status) {
    case 100:
      return "Continue";
    case 200:
      return "OK";
    case 201:
      return "Created";
    case 204:
      return "No Content";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 411:
      return "Length Required";
    case 413:
      return "Payload Too Large";
    case 414:
      return "URI Too Long";
    case 415:
      return "Unsupported Media Type";
    case 429:
      return "Too Many Requests";
    case 431:
      return "Request Header Fields Too Large";
    case 499:
      return "Client Closed Request";
    case 500:
      return "Internal Server Error";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    case 504:
      return "Gateway Timeout";
    default:
      return status < 400   ? "OK"
             : status < 500 ? "Client Error"
                            : "Server Error";
  }
}

}  // namespace selp::server::internal
