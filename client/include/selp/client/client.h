/// @file
/// The typed C++ client of the selpd HTTP API (schemas/). It sends the same
/// JSON bodies the `selp … --jsonl` modes read and returns the same answers;
/// a problem+json error response comes back as the `selp::Error` the server
/// reported (code, reason, message, located violations). It depends only on
/// selp::common (the Error type) and, privately, on cpp-httplib; nothing in
/// core's planning modules.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "selp/common/error.h"

namespace selp {

/// Transport settings of a Client.
struct ClientOptions {
  /// Time allowed to establish the TCP (and TLS) connection.
  std::chrono::milliseconds connect_timeout{std::chrono::seconds(10)};
  /// Time allowed between bytes of the response. Planning can take a while,
  /// so this is far above cpp-httplib's 5 s default.
  std::chrono::milliseconds read_timeout{std::chrono::seconds(120)};
  /// Time allowed to send the request.
  std::chrono::milliseconds write_timeout{std::chrono::seconds(120)};
  /// How often a request answered with 429 or 503 is sent again. Each retry
  /// waits for the response's `Retry-After` (1 s when absent), at most
  /// `max_retry_wait`. 0 disables retries.
  int max_retries{3};
  /// Upper bound of one wait between retries.
  std::chrono::milliseconds max_retry_wait{std::chrono::seconds(30)};
  /// When not empty, sent as `Authorization: Bearer <api_key>`.
  std::string api_key;
  /// Extra headers sent with every request (e.g. `X-Request-Id`).
  std::vector<std::pair<std::string, std::string>> headers;
  /// For https: verify the server's certificate (against `ca_cert_path`, or
  /// the system's trust store when that is empty).
  bool verify_tls{true};
  std::string ca_cert_path;
};

/// A connection to one selpd, e.g. `Client client("http://127.0.0.1:8080")`.
///
/// Every call returns the response body, or an Error:
/// - the server's problem+json decoded: `code` from its "code" member
///   (google.rpc name), `reason`, `message` = "detail", and one Violation per
///   "errors" entry (pointer, detail, span from "span" or "position");
/// - a non-2xx response without a problem body: a code derived from the HTTP
///   status, reason "client.http_error";
/// - a transport failure: kUnavailable "client.unreachable" (connection
///   refused or broken), kDeadlineExceeded "client.timeout" (connect or read
///   timeout), kUnavailable "client.tls" (TLS handshake or certificate);
/// - kInternal "client.bad_response" for a 2xx body that is not JSON;
/// - kInvalidArgument "client.bad_url" when the base URL is not
///   `http[s]://host[:port][/prefix]`.
///
/// Connections: one per request (selpd gives each open connection a worker
/// thread); concurrent calls do not wait for each other.
/// Thread safety: every call may be made from several threads at once.
class Client {
 public:
  /// `base_url` is `http://host[:port]` or `https://host[:port]`, optionally
  /// followed by a path prefix that is put in front of every request path.
  /// An invalid URL does not throw; every call then returns
  /// "client.bad_url" (see is_valid()).
  explicit Client(std::string base_url, ClientOptions options = {});
  ~Client();
  Client(Client&&) noexcept;
  Client& operator=(Client&&) noexcept;
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// POST /plan: `{env, formula?, planner?, …}` → `{plan, verdict, …}`.
  /// POST /translate: `{text, env?|props?, samples?, …}` → `{formula,
  /// lifted, votes, confidence, …}`.
  [[nodiscard]] Result<nlohmann::json> Translate(const nlohmann::json& body);
  [[nodiscard]] Result<nlohmann::json> Plan(const nlohmann::json& body);
  /// POST /check: `{formula, plan, env?|props?}` → `{accepted, …}`.
  [[nodiscard]] Result<nlohmann::json> Check(const nlohmann::json& body);
  /// POST /simulate: `{env, plan, render?, trajectory?}` → `{success, …}`.
  [[nodiscard]] Result<nlohmann::json> Simulate(const nlohmann::json& body);
  /// POST /equivalent: `{a, b, semantics?}` → `{equivalent, witness?}`.
  [[nodiscard]] Result<nlohmann::json> Equivalent(const nlohmann::json& body);
  /// POST /automaton: `{formula, props?, alphabet?, format?}` → the DFA.
  [[nodiscard]] Result<nlohmann::json> Automaton(const nlohmann::json& body);
  /// POST /vote: `{candidates, semantics?}` → `{formula, votes, …}`.
  [[nodiscard]] Result<nlohmann::json> Vote(const nlohmann::json& body);
  /// GET /backends → `{backends: [{name, kind, …}]}`.
  [[nodiscard]] Result<nlohmann::json> Backends();
  /// GET /healthz → `{status: "ok", version}`.
  [[nodiscard]] Result<nlohmann::json> Healthz();

  /// POSTs `body` as JSON to `path` (e.g. "/plan") and returns the answer.
  [[nodiscard]] Result<nlohmann::json> Post(std::string_view path,
                                            const nlohmann::json& body);
  /// GETs `path` and returns the JSON answer.
  [[nodiscard]] Result<nlohmann::json> Get(std::string_view path);

  /// False when the base URL could not be parsed.
  [[nodiscard]] bool is_valid() const;
  /// The base URL as given.
  [[nodiscard]] const std::string& base_url() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// The Error a problem+json body (RFC 9457, the selpd shape) describes;
/// `http_status` is used when the body has no recognised "code".
[[nodiscard]] Error ErrorFromProblem(const nlohmann::json& problem,
                                     int http_status);

/// The ErrorCode whose google.rpc name is `name` ("INVALID_ARGUMENT"), or
/// kInternal if there is none.
[[nodiscard]] ErrorCode ErrorCodeFromName(std::string_view name);

}  // namespace selp
