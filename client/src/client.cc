#include "selp/client/client.h"

#include <httplib.h>

#include <cctype>
#include <charconv>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

namespace selp {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kNoPort = -1;
constexpr std::string_view kUserAgent = "selp-client/0.1.0";

// A base URL split into what httplib needs and the path prefix.
struct ParsedUrl {
  std::string scheme_host_port;  // "http://127.0.0.1:8080"
  std::string prefix;            // "" or "/api" (no trailing slash)
  bool https{false};
};

std::string Lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

// Parses "http[s]://host[:port][/prefix]"; host may be "[v6 address]".
std::optional<ParsedUrl> ParseBaseUrl(std::string_view url) {
  const std::size_t colon_slashes = url.find("://");
  if (colon_slashes == std::string_view::npos) return std::nullopt;
  const std::string scheme = Lower(url.substr(0, colon_slashes));
  if (scheme != "http" && scheme != "https") return std::nullopt;
#ifndef CPPHTTPLIB_OPENSSL_SUPPORT
  if (scheme == "https") return std::nullopt;
#endif
  std::string_view rest = url.substr(colon_slashes + 3);
  const std::size_t slash = rest.find('/');
  const std::string_view authority = rest.substr(0, slash);
  std::string_view path =
      slash == std::string_view::npos ? std::string_view() : rest.substr(slash);
  if (path.find_first_of("?#") != std::string_view::npos) return std::nullopt;
  while (!path.empty() && path.back() == '/') path.remove_suffix(1);

  std::string_view host = authority;
  std::string_view port_text;
  if (!host.empty() && host.front() == '[') {
    const std::size_t close = host.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    const std::string_view after = host.substr(close + 1);
    host = host.substr(0, close + 1);
    if (!after.empty()) {
      if (after.front() != ':') return std::nullopt;
      port_text = after.substr(1);
    }
  } else if (const std::size_t colon = host.rfind(':');
             colon != std::string_view::npos) {
    port_text = host.substr(colon + 1);
    host = host.substr(0, colon);
  }
  if (host.empty() || host == "[]" ||
      host.find_first_of("@ \t") != std::string_view::npos) {
    return std::nullopt;
  }
  int port = kNoPort;
  if (!port_text.empty()) {
    const auto [end, ec] = std::from_chars(
        port_text.data(), port_text.data() + port_text.size(), port);
    if (ec != std::errc() || end != port_text.data() + port_text.size() ||
        port < 1 || port > 65535) {
      return std::nullopt;
    }
  }
  ParsedUrl parsed;
  parsed.https = scheme == "https";
  parsed.scheme_host_port = scheme + "://" + std::string(host);
  if (port != kNoPort) parsed.scheme_host_port += ":" + std::to_string(port);
  parsed.prefix = std::string(path);
  return parsed;
}

ErrorCode CodeForStatus(int status) {
  switch (status) {
    case 404:
      return ErrorCode::kNotFound;
    case 408:
    case 504:
      return ErrorCode::kDeadlineExceeded;
    case 429:
      return ErrorCode::kResourceExhausted;
    case 499:
      return ErrorCode::kCancelled;
    case 501:
      return ErrorCode::kUnimplemented;
    case 502:
    case 503:
      return ErrorCode::kUnavailable;
    default:
      return status >= 400 && status < 500 ? ErrorCode::kInvalidArgument
                                           : ErrorCode::kInternal;
  }
}

std::optional<std::size_t> Offset(const json& value) {
  if (value.is_number_unsigned()) return value.get<std::size_t>();
  if (value.is_number_integer() && value.get<std::int64_t>() >= 0) {
    return static_cast<std::size_t>(value.get<std::int64_t>());
  }
  return std::nullopt;
}

// The wait a 429/503 response asks for: Retry-After in seconds; 1 s when it
// is absent or an HTTP date (which selpd never sends).
std::chrono::milliseconds RetryWait(const std::string& retry_after,
                                    std::chrono::milliseconds cap) {
  std::chrono::milliseconds wait = std::chrono::seconds(1);
  long seconds = 0;
  const char* end = retry_after.data() + retry_after.size();
  const auto [ptr, ec] = std::from_chars(retry_after.data(), end, seconds);
  if (ec == std::errc() && ptr == end && seconds >= 0) {
    wait = std::chrono::seconds(std::min<long>(seconds, 24 * 3600));
  }
  return std::min(wait, cap);
}

}  // namespace

ErrorCode ErrorCodeFromName(std::string_view name) {
  // The codes are numbered densely from kOk; ErrorCodeName() says "UNKNOWN"
  // past the last one (so codes added later are found too).
  for (int i = 0; i < 256; ++i) {
    const auto code = static_cast<ErrorCode>(i);
    const std::string_view candidate = ErrorCodeName(code);
    if (candidate == "UNKNOWN") break;
    if (candidate == name) return code;
  }
  return ErrorCode::kInternal;
}

Error ErrorFromProblem(const json& problem, int http_status) {
  Error error;
  error.code = CodeForStatus(http_status);
  error.reason = "client.http_error";
  error.message = "HTTP " + std::to_string(http_status);
  if (!problem.is_object()) return error;
  if (const auto it = problem.find("code");
      it != problem.end() && it->is_string()) {
    const std::string& name = it->get_ref<const std::string&>();
    const ErrorCode code = ErrorCodeFromName(name);
    if (code != ErrorCode::kOk &&
        (code != ErrorCode::kInternal || name == "INTERNAL")) {
      error.code = code;
    }
  }
  if (const auto it = problem.find("reason");
      it != problem.end() && it->is_string()) {
    error.reason = it->get<std::string>();
  }
  if (const auto it = problem.find("detail");
      it != problem.end() && it->is_string()) {
    error.message = it->get<std::string>();
  } else if (const auto title = problem.find("title");
             title != problem.end() && title->is_string()) {
    error.message = title->get<std::string>();
  }
  const auto errors = problem.find("errors");
  if (errors == problem.end() || !errors->is_array()) return error;
  for (const json& entry : *errors) {
    if (!entry.is_object()) continue;
    Violation violation;
    if (const auto p = entry.find("pointer"); p != entry.end()) {
      if (p->is_string()) violation.pointer = p->get<std::string>();
    }
    if (const auto d = entry.find("detail"); d != entry.end()) {
      if (d->is_string()) violation.detail = d->get<std::string>();
    }
    const auto span = entry.find("span");
    if (span != entry.end() && span->is_object()) {
      const auto begin = Offset(span->value("begin", json()));
      const auto end = Offset(span->value("end", json()));
      if (begin && end) violation.span = Span{*begin, *end};
    }
    if (!violation.span) {
      if (const auto position = entry.find("position");
          position != entry.end()) {
        if (const auto at = Offset(*position)) violation.span = Span{*at, *at};
      }
    }
    error.violations.push_back(std::move(violation));
  }
  return error;
}

class Client::Impl {
 public:
  Impl(std::string base_url, ClientOptions options)
      : base_url_(std::move(base_url)), options_(std::move(options)) {
    std::optional<ParsedUrl> parsed = ParseBaseUrl(base_url_);
    if (!parsed) return;
    prefix_ = parsed->prefix;
    scheme_host_port_ = parsed->scheme_host_port;
    https_ = parsed->https;
    std::unique_ptr<httplib::Client> first = Connect();
    if (!first) {
      scheme_host_port_.clear();  // httplib cannot use the address
      return;
    }
    idle_.push_back(std::move(first));
  }

  [[nodiscard]] bool valid() const { return !scheme_host_port_.empty(); }
  [[nodiscard]] const std::string& base_url() const { return base_url_; }

  // One request, sent again after 429/503 as ClientOptions says. Each call
  // borrows a configured httplib client from the pool (making one when all
  // are busy), so concurrent callers do not wait for each other.
  Result<json> Send(std::string_view method, std::string_view path,
                    const json* body) {
    if (!valid()) {
      return MakeError(
          ErrorCode::kInvalidArgument, "client.bad_url",
          "not an http[s]://host[:port][/prefix] URL: '" + base_url_ + "'");
    }
    std::unique_ptr<httplib::Client> http = Borrow();
    if (!http) {
      return MakeError(ErrorCode::kInvalidArgument, "client.bad_url",
                       "cannot connect to '" + base_url_ + "'");
    }
    Result<json> answer = SendOn(*http, method, path, body);
    Return(std::move(http));
    return answer;
  }

 private:
  // A configured connection to the server (opened on first use), or null
  // if httplib refuses the address.
  std::unique_ptr<httplib::Client> Connect() const {
    auto http = std::make_unique<httplib::Client>(scheme_host_port_);
    if (!http->is_valid()) return nullptr;
    http->set_connection_timeout(options_.connect_timeout);
    http->set_read_timeout(options_.read_timeout);
    http->set_write_timeout(options_.write_timeout);
    // One connection per request: an httplib server (selpd) gives every
    // open connection a worker thread, so idle kept-alive connections
    // would hold its workers.
    http->set_keep_alive(false);
    http->set_tcp_nodelay(true);  // small requests: no Nagle delay
    http->set_follow_location(false);
    httplib::Headers headers = {
        {"Accept", "application/json, application/problem+json"},
        {"User-Agent", std::string(kUserAgent)}};
    for (const auto& [name, value] : options_.headers) {
      headers.erase(name);
    }
    for (const auto& [name, value] : options_.headers) {
      headers.emplace(name, value);
    }
    http->set_default_headers(std::move(headers));
    if (!options_.api_key.empty()) {
      http->set_bearer_token_auth(options_.api_key);
    }
#ifdef CPPHTTPLIB_OPENSSL_SUPPORT
    if (https_) {
      http->enable_server_certificate_verification(options_.verify_tls);
      if (!options_.ca_cert_path.empty()) {
        http->set_ca_cert_path(options_.ca_cert_path);
      }
    }
#endif
    return http;
  }

  std::unique_ptr<httplib::Client> Borrow() {
    {
      std::lock_guard lock(pool_mutex_);
      if (!idle_.empty()) {
        std::unique_ptr<httplib::Client> http = std::move(idle_.back());
        idle_.pop_back();
        return http;
      }
    }
    return Connect();
  }

  void Return(std::unique_ptr<httplib::Client> http) {
    std::lock_guard lock(pool_mutex_);
    if (idle_.size() < kMaxIdleConnections) idle_.push_back(std::move(http));
  }

  Result<json> SendOn(httplib::Client& http, std::string_view method,
                      std::string_view path, const json* body) {
    std::string target = prefix_;
    if (path.empty() || path.front() != '/') target += '/';
    target += path;
    const std::string payload =
        body ? body->dump(-1, ' ', false, json::error_handler_t::replace)
             : std::string();
    for (int attempt = 0;; ++attempt) {
      const Clock::time_point start = Clock::now();
      httplib::Result result =
          method == "POST" ? http.Post(target, payload, "application/json")
                           : http.Get(target);
      if (!result) return TransportError(result.error(), Clock::now() - start);
      const httplib::Response& response = *result;
      if ((response.status == 429 || response.status == 503) &&
          attempt < options_.max_retries) {
        std::this_thread::sleep_for(RetryWait(
            response.get_header_value("Retry-After"), options_.max_retry_wait));
        continue;
      }
      return Decode(response);
    }
  }

  tl::unexpected<Error> TransportError(httplib::Error error,
                                       Clock::duration elapsed) const {
    const std::string where = " (" + base_url_ + ")";
    switch (error) {
      case httplib::Error::ConnectionTimeout:
        return MakeError(ErrorCode::kDeadlineExceeded, "client.timeout",
                         "connecting took longer than " +
                             std::to_string(options_.connect_timeout.count()) +
                             " ms" + where);
      case httplib::Error::Read:
      case httplib::Error::Write: {
        // httplib reports a timeout as a failed read or write; tell them
        // apart by how long the call took.
        const auto limit = error == httplib::Error::Read
                               ? options_.read_timeout
                               : options_.write_timeout;
        if (elapsed >= limit * 9 / 10) {
          return MakeError(ErrorCode::kDeadlineExceeded, "client.timeout",
                           "no response within " +
                               std::to_string(limit.count()) + " ms" + where);
        }
        break;
      }
      case httplib::Error::SSLConnection:
      case httplib::Error::SSLLoadingCerts:
      case httplib::Error::SSLServerVerification:
        return MakeError(ErrorCode::kUnavailable, "client.tls",
                         "TLS failed: " + httplib::to_string(error) + where);
      default:
        break;
    }
    return MakeError(
        ErrorCode::kUnavailable, "client.unreachable",
        "cannot reach the server: " + httplib::to_string(error) + where);
  }

  static Result<json> Decode(const httplib::Response& response) {
    const int status = response.status;
    json body = response.body.empty()
                    ? json()
                    : json::parse(response.body, nullptr, false);
    if (status >= 200 && status < 300) {
      if (body.is_discarded()) {
        return MakeError(ErrorCode::kInternal, "client.bad_response",
                         "the server's answer (HTTP " + std::to_string(status) +
                             ") is not JSON");
      }
      return body;
    }
    if (body.is_discarded()) body = json();
    return Unexpected(ErrorFromProblem(body, status));
  }

  static constexpr std::size_t kMaxIdleConnections = 64;

  std::string base_url_;
  ClientOptions options_;
  std::string prefix_;
  std::string scheme_host_port_;  // empty: the URL is not usable
  bool https_{false};
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<httplib::Client>> idle_;
};

Client::Client(std::string base_url, ClientOptions options)
    : impl_(std::make_unique<Impl>(std::move(base_url), std::move(options))) {}
Client::~Client() = default;
Client::Client(Client&&) noexcept = default;
Client& Client::operator=(Client&&) noexcept = default;

Result<json> Client::Plan(const json& body) { return Post("/plan", body); }
Result<json> Client::Check(const json& body) { return Post("/check", body); }
Result<json> Client::Simulate(const json& body) {
  return Post("/simulate", body);
}
Result<json> Client::Equivalent(const json& body) {
  return Post("/equivalent", body);
}
Result<json> Client::Automaton(const json& body) {
  return Post("/automaton", body);
}
Result<json> Client::Vote(const json& body) { return Post("/vote", body); }
Result<json> Client::Translate(const json& body) {
  return Post("/translate", body);
}
Result<json> Client::Backends() { return Get("/backends"); }
Result<json> Client::Healthz() { return Get("/healthz"); }

Result<json> Client::Post(std::string_view path, const json& body) {
  return impl_->Send("POST", path, &body);
}

Result<json> Client::Get(std::string_view path) {
  return impl_->Send("GET", path, nullptr);
}

bool Client::is_valid() const { return impl_->valid(); }
const std::string& Client::base_url() const { return impl_->base_url(); }

}  // namespace selp
