// The only place selpd touches cpp-httplib (0.11.4, Debian 12). The
// fail-safes below exist because of how that version behaves:
// an exception handler that always sets 500 (otherwise e.what() leaks in a
// header, or a 200 goes out), an error handler that only fills empty bodies
// (it runs for every status >= 400), 405 from the pre-routing handler (0.11.4
// answers 404), and 411 for bodies without Content-Length (0.11.4 applies
// the payload limit to Content-Length bodies only).
#include "selp/server/http_server.h"

#include <httplib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <exception>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <openssl/crypto.h>
#include <openssl/evp.h>

#include "selp/common/check.h"
#include "selp/common/log.h"
#include "selp/service/problem.h"

#ifndef SELP_VERSION
#error "SELP_VERSION must be defined by the build"
#endif

namespace selp::server {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

constexpr std::string_view kProblemContentType = "application/problem+json";
constexpr std::string_view kRequestIdHeader = "X-Request-Id";
constexpr std::size_t kMaxRequestIdLength = 128;

// Start of the request this worker thread is handling; set by the
// pre-routing handler and consumed by the access logger, which httplib calls
// on the same thread. Requests httplib rejects before routing have none.
thread_local std::optional<Clock::time_point> t_request_start;

std::string Dump(const Json& json) {
  return json.dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view ReasonPhrase(int status) {
  switch (status) {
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
    case 416:
      return "Range Not Satisfiable";
    case 429:
      return "Too Many Requests";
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
      return status < 500 ? "Client Error" : "Server Error";
  }
}

// google.rpc code and reason token for statuses the transport layer
// produces itself (not from a handler's Error).
struct TransportProblem {
  std::string_view code;
  std::string_view reason;
  std::string detail;
};

TransportProblem TransportProblemFor(int status, std::size_t max_body_bytes) {
  switch (status) {
    case 400:
      return {"INVALID_ARGUMENT", "http.bad_request",
              "the request is not valid HTTP/1.1"};
    case 404:
      return {"NOT_FOUND", "http.not_found", "no such resource"};
    case 413:
      return {"INVALID_ARGUMENT", "http.payload_too_large",
              "the request body exceeds the limit of " +
                  std::to_string(max_body_bytes) + " bytes"};
    case 414:
      return {"INVALID_ARGUMENT", "http.uri_too_long",
              "the request line exceeds the server's limit"};
    case 416:
      return {"INVALID_ARGUMENT", "http.range_not_satisfiable",
              "the requested range cannot be served"};
    default:
      if (status < 500) {
        return {"INVALID_ARGUMENT", "http.client_error",
                "the request was rejected"};
      }
      return {"INTERNAL", "internal", "internal server error"};
  }
}

bool IsValidRequestId(std::string_view id) {
  if (id.empty() || id.size() > kMaxRequestIdLength) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' ||
           c == '_' || c == ':' || c == '-';
  });
}

std::string NewRequestId() {
  thread_local std::mt19937_64 engine{[] {
    std::random_device device;
    return (static_cast<std::uint64_t>(device()) << 32) ^ device();
  }()};
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id(32, '0');
  for (std::size_t i = 0; i < id.size(); i += 16) {
    std::uint64_t bits = engine();
    for (std::size_t j = 0; j < 16; ++j, bits >>= 4)
      id[i + j] = kHex[bits & 15];
  }
  return id;
}

// The request id of the current exchange: the one the pre-routing handler
// put on the response, else the client's (if valid), else a new one; it is
// stored on the response so that every path echoes the same id.
std::string EnsureRequestId(const httplib::Request& req,
                            httplib::Response& res) {
  std::string id = res.get_header_value(std::string(kRequestIdHeader));
  if (!id.empty()) return id;
  id = req.get_header_value(std::string(kRequestIdHeader));
  if (!IsValidRequestId(id)) id = NewRequestId();
  res.set_header(std::string(kRequestIdHeader), id);
  return id;
}

// A transport-level problem (not from a handler's Error): RFC 9457's
// about:blank type, whose title is the HTTP reason phrase.
void SetProblem(httplib::Response& res, int status, std::string_view code,
                std::string_view reason, std::string_view detail,
                const std::string& request_id) {
  const Json body = {
      {"type", "about:blank"},
      {"title", ReasonPhrase(status)},
      {"status", status},
      {"detail", detail},
      {"instance", "urn:selp:request:" + request_id},
      {"code", code},
      {"reason", reason},
      {"request_id", request_id},
      {"errors", Json::array()},
  };
  res.status = status;
  res.set_content(Dump(body), std::string(kProblemContentType));
}

// The problem for a handler's Error, in the shape the CLI shares
// (selp::service::ProblemJson). Internal errors are logged, not sent.
void SetErrorProblem(httplib::Response& res, const Error& error,
                     const std::string& request_id) {
  const Json body = service::ProblemJson(error, request_id);
  const int status = body.value("status", 500);
  if (status == 500) {
    log()->error("request {}: {}", request_id, error.ToString());
  }
  if (status == 429 || status == 503) res.set_header("Retry-After", "1");
  res.status = status;
  res.set_content(Dump(body), std::string(kProblemContentType));
}

// A generic 500 for an exception; the caller has logged what() already.
void SetInternalError(httplib::Response& res, const std::string& request_id) {
  const Error error{
      ErrorCode::kInternal, "unhandled exception", "internal", {}};
  const Json body = service::ProblemJson(error, request_id);
  res.status = body.value("status", 500);
  res.set_content(Dump(body), std::string(kProblemContentType));
}

std::array<unsigned char, 32> Sha256(std::string_view text) {
  std::array<unsigned char, 32> digest{};
  unsigned int length = 0;
  SELP_THROW_UNLESS(EVP_Digest(text.data(), text.size(), digest.data(), &length,
                               EVP_sha256(), nullptr) == 1 &&
                        length == digest.size(),
                    "SHA-256 failed");
  return digest;
}

bool ExpectsBody(const std::string& method) {
  // The methods for which httplib 0.11.4 reads a body.
  return method == "POST" || method == "PUT" || method == "PATCH" ||
         method == "DELETE" || method == "PRI";
}

}  // namespace

std::string_view Version() { return SELP_VERSION; }

std::string_view HttpRequest::Header(std::string_view name) const {
  for (const auto& [key, value] : headers) {
    if (EqualsIgnoreCase(key, name)) return value;
  }
  return {};
}

HttpResponse JsonResponse(const nlohmann::json& body, int status) {
  HttpResponse response;
  response.status = status;
  response.body = Dump(body);
  return response;
}

class HttpServer::Impl {
 public:
  explicit Impl(HttpServerOptions options) : options_(std::move(options)) {
    SELP_THROW_UNLESS(options_.http_threads > 0, options_.http_threads);
    SELP_THROW_UNLESS(
        options_.tls_cert_file.empty() == options_.tls_key_file.empty(),
        "TLS needs both a certificate and a key");
    if (options_.tls_cert_file.empty()) {
      server_ = std::make_unique<httplib::Server>();
    } else {
      server_ = std::make_unique<httplib::SSLServer>(
          options_.tls_cert_file.c_str(), options_.tls_key_file.c_str());
    }
    for (const std::string& key : options_.api_keys) {
      SELP_THROW_UNLESS(!key.empty(), "empty API key");
      key_digests_.push_back(Sha256(key));
    }
    const auto threads = static_cast<std::size_t>(options_.http_threads);
    server_->new_task_queue = [threads] {
      return new httplib::ThreadPool(threads);
    };
    server_->set_payload_max_length(options_.max_body_bytes);
    server_->set_read_timeout(options_.read_timeout);
    server_->set_write_timeout(options_.write_timeout);
    // httplib takes whole seconds here; round up.
    server_->set_keep_alive_timeout(std::max<time_t>(
        1, static_cast<time_t>((options_.keep_alive_timeout.count() + 999) /
                               1000)));

    // httplib's default also sets SO_REUSEPORT, which lets a second selpd
    // bind the same port and silently share its traffic.
    server_->set_socket_options([](::socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });

    // Without it a response written in two pieces (headers, body) waits
    // for the client's delayed ACK: ~40 ms per keep-alive request.
    server_->set_tcp_nodelay(true);
    // httplib closes a keep-alive connection after 5 requests by default;
    // the reconnect storms that causes overflow its listen backlog of 5.
    server_->set_keep_alive_max_count(10000);

    server_->set_pre_routing_handler(
        [this](const httplib::Request& req, httplib::Response& res) {
          return PreRoute(req, res);
        });
    // Every method goes through one dispatcher that matches exact paths;
    // httplib's regex routing is not used.
    const httplib::Server::Handler dispatch =
        [this](const httplib::Request& req, httplib::Response& res) {
          Dispatch(req, res);
        };
    server_->Get(".*", dispatch);
    server_->Post(".*", dispatch);
    server_->Put(".*", dispatch);
    server_->Patch(".*", dispatch);
    server_->Delete(".*", dispatch);
    server_->Options(".*", dispatch);
    server_->set_exception_handler([](const httplib::Request& req,
                                      httplib::Response& res,
                                      std::exception_ptr error) {
      const std::string id = EnsureRequestId(req, res);
      try {
        if (error) std::rethrow_exception(error);
      } catch (const std::exception& e) {
        log()->error("request {}: unhandled exception: {}", id, e.what());
      } catch (...) {
        log()->error("request {}: unhandled non-standard exception", id);
      }
      SetInternalError(res, id);
    });
    server_->set_error_handler(httplib::Server::HandlerWithResponse(
        [max_body = options_.max_body_bytes](const httplib::Request& req,
                                             httplib::Response& res) {
          const std::string id = EnsureRequestId(req, res);
          if (!res.body.empty()) {
            return httplib::Server::HandlerResponse::Unhandled;
          }
          const TransportProblem problem =
              TransportProblemFor(res.status, max_body);
          SetProblem(res, res.status, problem.code, problem.reason,
                     problem.detail, id);
          return httplib::Server::HandlerResponse::Handled;
        }));
    server_->set_logger(
        [this](const httplib::Request& req, const httplib::Response& res) {
          LogAccess(req, res);
        });

    AddRoute("GET", "/healthz", [](const HttpRequest&) -> Result<HttpResponse> {
      return JsonResponse({{"status", "ok"}, {"version", Version()}});
    });
    AddRoute("GET", "/readyz", [](const HttpRequest&) -> Result<HttpResponse> {
      return JsonResponse({{"ready", true}});
    });
    AddRoute("GET", "/metrics", [this](const HttpRequest&) {
      HttpResponse response;
      response.content_type = "text/plain; version=0.0.4; charset=utf-8";
      response.body = metrics_.Render(
          {{"selp_http_in_flight", "POST requests being handled",
            in_flight_.load()},
           {"selp_http_max_in_flight", "limit of POST requests in flight",
            options_.max_in_flight}});
      return Result<HttpResponse>(std::move(response));
    });
  }

  void AddRoute(std::string method, std::string path, Handler handler) {
    SELP_THROW_UNLESS(!bound_.load(), method, path);
    SELP_THROW_UNLESS(handler != nullptr, method, path);
    SELP_THROW_UNLESS(!path.empty() && path.front() == '/', path);
    const bool inserted =
        routes_[path].emplace(method, std::move(handler)).second;
    SELP_THROW_UNLESS(inserted, method, path);
  }

  void AddPublicRoute(std::string method, std::string path, Handler handler) {
    public_paths_.insert(path);
    AddRoute(std::move(method), std::move(path), std::move(handler));
  }

  Result<int> Bind() {
    if (bound_.load()) return port_.load();
    if (!server_->is_valid()) {
      return MakeError(ErrorCode::kUnavailable, "server.tls_invalid",
                       "cannot serve TLS with certificate '" +
                           options_.tls_cert_file + "' and key '" +
                           options_.tls_key_file +
                           "' (unreadable, malformed or not a pair)");
    }
    errno = 0;
    int port = -1;
    if (options_.port == 0) {
      port = server_->bind_to_any_port(options_.host);
    } else if (server_->bind_to_port(options_.host, options_.port)) {
      port = options_.port;
    }
    if (port <= 0) {
      const int saved = errno;
      return MakeError(
          ErrorCode::kUnavailable, "server.bind_failed",
          "cannot listen on " + options_.host + ":" +
              std::to_string(options_.port) +
              (saved != 0 ? std::string(": ") + std::strerror(saved)
                          : std::string()));
    }
    port_ = port;
    bound_ = true;
    return port;
  }

  Result<void> Serve() {
    if (!bound_.load()) {
      Result<int> bound = Bind();
      if (!bound) return Unexpected(bound.error());
    }
    // Dekker-style handshake with Stop(): either Stop() sees serving_ and
    // waits for the listener to run, or this sees stop_requested_.
    serving_ = true;
    bool ok = true;
    if (!stop_requested_.load()) ok = server_->listen_after_bind();
    serving_ = false;
    if (!ok && !stop_requested_.load()) {
      return MakeError(ErrorCode::kUnavailable, "server.accept_failed",
                       "the listening socket failed");
    }
    return {};
  }

  void Stop() {
    stop_requested_ = true;
    while (serving_.load()) {
      if (server_->is_running()) {
        server_->stop();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  bool is_running() const { return server_->is_running(); }
  Metrics& metrics() { return metrics_; }
  int port() const { return port_.load(); }

 private:
  httplib::Server::HandlerResponse PreRoute(const httplib::Request& req,
                                            httplib::Response& res) {
    using httplib::Server;
    t_request_start = Clock::now();
    const std::string id = EnsureRequestId(req, res);

    // httplib 0.11.4 enforces the payload limit only on Content-Length
    // bodies and reads a body-less POST until the read timeout.
    if (req.has_header("Transfer-Encoding")) return LengthRequired(res, id);

    const auto route = routes_.find(req.path);
    if (route != routes_.end() && !Allows(route->second, req.method)) {
      // Answering here leaves any body unread, and httplib would parse it as
      // the next request on the connection; requests with a body get their
      // 405 from Dispatch() instead, after httplib has consumed the body.
      const std::string length = req.get_header_value("Content-Length");
      if (length.empty() || length == "0") {
        SetMethodNotAllowed(req, res, route->second, id);
        return Server::HandlerResponse::Handled;
      }
      return Server::HandlerResponse::Unhandled;
    }
    if (ExpectsBody(req.method) && !req.has_header("Content-Length")) {
      return LengthRequired(res, id);
    }
    return Server::HandlerResponse::Unhandled;
  }

  static httplib::Server::HandlerResponse LengthRequired(
      httplib::Response& res, const std::string& id) {
    // The body stays unread and the connection unusable: ask the client to
    // close it.
    res.set_header("Connection", "close");
    SetProblem(res, 411, "INVALID_ARGUMENT", "http.length_required",
               "request bodies must be sent with a Content-Length header", id);
    return httplib::Server::HandlerResponse::Handled;
  }

  static void SetMethodNotAllowed(const httplib::Request& req,
                                  httplib::Response& res,
                                  const std::map<std::string, Handler>& methods,
                                  const std::string& id) {
    res.set_header("Allow", AllowHeader(methods));
    SetProblem(res, 405, "INVALID_ARGUMENT", "http.method_not_allowed",
               req.method + " is not allowed on " + req.path, id);
  }

  void Dispatch(const httplib::Request& req, httplib::Response& res) {
    const std::string id = EnsureRequestId(req, res);
    const auto route = routes_.find(req.path);
    if (route == routes_.end()) {
      SetProblem(res, 404, "NOT_FOUND", "http.not_found",
                 "no route for " + req.method + " " + req.path, id);
      return;
    }
    if (!Allows(route->second, req.method)) {
      SetMethodNotAllowed(req, res, route->second, id);
      return;
    }
    const std::string method = req.method == "HEAD" ? "GET" : req.method;
    if (!key_digests_.empty() && req.path != "/healthz" &&
        req.path != "/readyz" && !public_paths_.contains(req.path) &&
        !Authorized(req)) {
      res.set_header("WWW-Authenticate", "Bearer realm=\"selpd\"");
      SetProblem(res, 401, "UNAUTHENTICATED", "auth.unauthenticated",
                 "this server needs 'Authorization: Bearer <API key>'", id);
      return;
    }
    std::optional<InFlight> in_flight;
    if (method == "POST") {
      if (!IsJsonMediaType(req.get_header_value("Content-Type"))) {
        SetProblem(res, 415, "INVALID_ARGUMENT", "http.unsupported_media_type",
                   "request bodies must be JSON (Content-Type: "
                   "application/json)",
                   id);
        return;
      }
      in_flight.emplace(in_flight_);
      if (options_.max_in_flight > 0 &&
          in_flight->count() > options_.max_in_flight) {
        res.set_header("Retry-After", "1");
        SetProblem(res, 429, "RESOURCE_EXHAUSTED", "server.overloaded",
                   "the server is at its limit of " +
                       std::to_string(options_.max_in_flight) +
                       " requests in flight; retry later",
                   id);
        return;
      }
    }
    HttpRequest request{req.method, req.path, req.body, {}, id};
    request.headers.assign(req.headers.begin(), req.headers.end());

    // The one place where handler failures turn into responses.
    try {
      Result<HttpResponse> result = route->second.at(method)(request);
      if (result) {
        res.status = result->status;
        for (const auto& [name, value] : result->headers) {
          res.set_header(name, value);
        }
        res.set_content(std::move(result->body), result->content_type);
      } else {
        SetErrorProblem(res, result.error(), id);
      }
    } catch (const std::exception& e) {
      log()->error("request {}: {} {} threw: {}", id, req.method, req.path,
                   e.what());
      SetInternalError(res, id);
    } catch (...) {
      log()->error("request {}: {} {} threw a non-standard exception", id,
                   req.method, req.path);
      SetInternalError(res, id);
    }
  }

  // Counts a request as in flight for its lifetime.
  class InFlight {
   public:
    explicit InFlight(std::atomic<int>& counter)
        : counter_(counter), count_(++counter) {}
    ~InFlight() { --counter_; }
    InFlight(const InFlight&) = delete;
    InFlight& operator=(const InFlight&) = delete;
    [[nodiscard]] int count() const { return count_; }

   private:
    std::atomic<int>& counter_;
    int count_;
  };

  // application/json or any structured +json type, parameters allowed.
  static bool IsJsonMediaType(std::string_view value) {
    std::string type(value.substr(0, value.find(';')));
    while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) {
      type.pop_back();
    }
    std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) {
      return static_cast<char>(std::tolower(c));
    });
    return type == "application/json" ||
           (type.starts_with("application/") && type.ends_with("+json"));
  }

  static bool Allows(const std::map<std::string, Handler>& methods,
                     const std::string& method) {
    return methods.contains(method == "HEAD" ? "GET" : method);
  }

  static std::string AllowHeader(
      const std::map<std::string, Handler>& methods) {
    std::string allow;
    for (const auto& [method, handler] : methods) {
      if (!allow.empty()) allow += ", ";
      allow += method;
      if (method == "GET") allow += ", HEAD";
    }
    return allow;
  }

  // Whether the request carries one of the API keys. Compares SHA-256
  // digests in constant time and always checks every key, so neither the
  // position of the first wrong byte nor the key's length leaks.
  bool Authorized(const httplib::Request& req) const {
    const std::string header = req.get_header_value("Authorization");
    constexpr std::string_view kScheme = "Bearer ";
    if (header.size() <= kScheme.size() ||
        !EqualsIgnoreCase(std::string_view(header).substr(0, kScheme.size()),
                          kScheme)) {
      return false;
    }
    const auto presented = Sha256(header.substr(kScheme.size()));
    bool match = false;
    for (const auto& digest : key_digests_) {
      match |=
          CRYPTO_memcmp(presented.data(), digest.data(), digest.size()) == 0;
    }
    return match;
  }

  void LogAccess(const httplib::Request& req, const httplib::Response& res) {
    // Not covered by httplib's exception handler, hence the catch-all.
    try {
      const std::optional<Clock::time_point> start = t_request_start;
      t_request_start.reset();
      // Unknown paths share one label, so that scanners cannot grow the
      // series without bound.
      const bool known = routes_.contains(req.path);
      metrics_.ObserveRequest(
          known ? req.path : "unmatched",
          known || req.method.size() <= 8 ? req.method : "other", res.status,
          start ? std::chrono::duration<double>(Clock::now() - *start).count()
                : 0.0);
      if (req.path == "/healthz" && res.status < 400) return;
      Json line = {
          {"request_id", res.get_header_value(std::string(kRequestIdHeader))},
          {"method", req.method},
          {"path", req.path},
          {"status", res.status},
          {"bytes", res.body.size()},
      };
      if (start) {
        line["duration_ms"] =
            std::chrono::duration<double, std::milli>(Clock::now() - *start)
                .count();
      } else {
        line["duration_ms"] = nullptr;
      }
      log()->info("{}", Dump(line));
    } catch (...) {
    }
  }

  HttpServerOptions options_;
  std::unique_ptr<httplib::Server> server_;
  Metrics metrics_;
  // SHA-256 digests of the accepted API keys; empty: no authentication.
  std::vector<std::array<unsigned char, 32>> key_digests_;
  // path -> method -> handler; written only before Bind(), then read-only.
  std::map<std::string, std::map<std::string, Handler>> routes_;
  std::set<std::string> public_paths_;  // served without an API key
  std::atomic<bool> bound_{false};
  std::atomic<int> port_{0};
  std::atomic<bool> serving_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<int> in_flight_{0};
};

HttpServer::HttpServer(HttpServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

HttpServer::~HttpServer() { impl_->Stop(); }

Metrics& HttpServer::metrics() { return impl_->metrics(); }

void HttpServer::Route(std::string method, std::string path, Handler handler) {
  impl_->AddRoute(std::move(method), std::move(path), std::move(handler));
}

void HttpServer::PublicRoute(std::string method, std::string path,
                             Handler handler) {
  impl_->AddPublicRoute(std::move(method), std::move(path), std::move(handler));
}

Result<int> HttpServer::Bind() { return impl_->Bind(); }
Result<void> HttpServer::Serve() { return impl_->Serve(); }
void HttpServer::Stop() { impl_->Stop(); }
bool HttpServer::is_running() const { return impl_->is_running(); }
int HttpServer::port() const { return impl_->port(); }

}  // namespace selp::server
