/// @file
/// The HTTP front end of selpd: a small JSON server with exact-path routes,
/// RFC 9457 `application/problem+json` for every non-2xx response, request
/// ids and one access-log line per request. One I/O thread frames requests
/// strictly (RFC 9112) under deadlines and hands them to a fixed pool of
/// compute workers through a bounded queue; health probes never wait for
/// that pool. Nothing in core/ depends on this module.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "selp/common/error.h"
#include "selp/common/stop_token.h"
#include "selp/server/metrics.h"

namespace selp::server {

/// The service version reported by `/healthz` (the CMake project version).
std::string_view Version();

/// Transport settings of an HttpServer. Defaults match ServerConfig's.
struct HttpServerOptions {
  /// Address to bind; "127.0.0.1" keeps the service local.
  std::string host{"127.0.0.1"};
  /// TCP port; 0 binds any free port (see HttpServer::port()).
  int port{8080};
  /// Compute workers: POST handlers run on these (GET routes on two
  /// separate workers, /healthz and /readyz on the I/O thread).
  int http_threads{8};
  /// Pending connections the kernel queues before accept().
  int listen_backlog{1024};
  /// Open connections; more are closed on accept.
  std::size_t max_connections{4096};
  /// Largest accepted request body; larger ones get 413.
  std::size_t max_body_bytes{std::size_t{16} << 20};
  /// Request bodies held at once, from head to answer; a body that would
  /// pass it gets 503 with Retry-After before it is read.
  std::uint64_t max_buffered_body_bytes{std::uint64_t{256} << 20};
  /// The whole request head, from its first byte (408 past it).
  std::chrono::milliseconds head_timeout{std::chrono::seconds(10)};
  /// The whole request body (408 past it).
  std::chrono::milliseconds body_timeout{std::chrono::seconds(60)};
  /// The longest silence while a request arrives (408 past it).
  std::chrono::milliseconds read_timeout{std::chrono::seconds(5)};
  /// The longest a response write may make no progress.
  std::chrono::milliseconds write_timeout{std::chrono::seconds(5)};
  std::chrono::milliseconds keep_alive_timeout{std::chrono::seconds(5)};
  /// After Stop(): how long requests in flight may still finish.
  std::chrono::milliseconds shutdown_grace{std::chrono::seconds(10)};
  /// Most POST requests running or queued; more get 429 with Retry-After.
  /// 0: 4 x http_threads. GET routes are never counted.
  int max_in_flight{0};
  /// Accepted bearer API keys. Empty: no authentication. Otherwise every
  /// route but /healthz and /readyz needs `Authorization: Bearer <key>`
  /// (401 problem with `WWW-Authenticate` if absent or wrong).
  std::vector<std::string> api_keys;
  /// PEM certificate (chain) and private key: both set, the server speaks
  /// HTTPS only; both empty, plain HTTP.
  std::string tls_cert_file;
  std::string tls_key_file;
};

/// A request as route handlers see it (no httplib types).
struct HttpRequest {
  std::string method;
  std::string path;
  std::string body;
  /// The request's headers in arrival order, names as sent.
  std::vector<std::pair<std::string, std::string>> headers;
  /// The client's valid `X-Request-Id`, or a generated one.
  std::string request_id;
  /// Cancelled when the client disconnects; handlers pass it on.
  StopToken stop;

  /// The first value of header `name` (case-insensitive), or "" if absent.
  [[nodiscard]] std::string_view Header(std::string_view name) const;
};

/// A successful response. Errors are returned as `selp::Error` instead and
/// become problem+json (see Handler).
struct HttpResponse {
  int status{200};
  std::string content_type{"application/json"};
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

/// A 200 (or `status`) response whose body is `body` serialised compactly;
/// invalid UTF-8 in strings is replaced rather than thrown on.
HttpResponse JsonResponse(const nlohmann::json& body, int status = 200);

/// A route handler. A returned Error becomes a problem+json response built by
/// selp::service::ProblemJson (the CLI's shape: type
/// `urn:selp:problem:<reason>`, status `HttpStatusFor(error.code)`, `code`,
/// `reason`, one `errors` entry per violation); kInternal errors get a
/// generic detail and their message is logged with the request id. 429 and
/// 503 add `Retry-After`. Exceptions become a generic 500.
using Handler = std::function<Result<HttpResponse>(const HttpRequest&)>;

/// An HTTP/1.1 server for JSON routes.
///
/// Built-in routes: `GET /healthz` → `{"status":"ok","version":…}`,
/// `GET /readyz` → `{"ready":true}` and `GET /metrics` (Prometheus text). Every
/// non-2xx response, including those of the HTTP layer (400 bad framing,
/// 404, 408, 411, 413, 414, 431), is problem+json with `type`, `title`,
/// `status`, `detail`, `instance`, `code`, `reason` and `request_id`. A known
/// path requested with another method gets 405 with `Allow`. Request bodies
/// need a `Content-Length` (411 otherwise; no chunked bodies). Every response
/// carries `X-Request-Id`: the client's if it is 1–128 characters of
/// `[A-Za-z0-9._:-]`, else a generated one. POST bodies must be JSON
/// (`Content-Type: application/json` or `…+json`; 415 otherwise), and at
/// most `max_in_flight` POST requests run or wait at once (429 beyond).
///
/// Thread safety: Route() must be called before Serve(). Serve() runs on one
/// thread; Stop(), is_running() and port() may be called from any thread.
class HttpServer {
 public:
  explicit HttpServer(HttpServerOptions options);
  /// Stops serving if needed. @pre Serve() has returned or was never called
  /// (join the thread running Serve() first).
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Registers `handler` for requests with exactly this method ("GET",
  /// "POST", …) and path. `GET` routes also answer `HEAD`.
  /// @throws std::exception if called after Bind() or for a duplicate route.
  void Route(std::string method, std::string path, Handler handler);
  /// Route() for a path that needs no API key even when keys are configured
  /// (the console's static files: a browser cannot send a bearer token when
  /// it loads a page, and they hold no data).
  void PublicRoute(std::string method, std::string path, Handler handler);

  /// Binds the listening socket (any free port when options.port is 0).
  /// @returns the bound port, or kUnavailable ("server.bind_failed").
  [[nodiscard]] Result<int> Bind();

  /// Serves requests until Stop() is called. Binds first if Bind() was not
  /// called. @returns kUnavailable if binding or accepting failed.
  [[nodiscard]] Result<void> Serve();

  /// Makes Serve() stop accepting, close idle connections, let requests in
  /// flight finish for up to `shutdown_grace`, and return. Safe to call
  /// before or during Serve(), repeatedly, and from any thread (not from a
  /// signal handler).
  void Stop();

  /// True while Serve() accepts connections.
  [[nodiscard]] bool is_running() const;
  /// The bound port, or 0 before Bind().
  [[nodiscard]] int port() const;
  /// The metrics served at GET /metrics; handlers may add counters.
  [[nodiscard]] Metrics& metrics();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace selp::server
