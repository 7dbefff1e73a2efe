// HttpServer: exact-path routing, authentication, problem+json, request ids,
// metrics and the access log, over the connection layer of
// http_transport.cc, which reads, frames and answers requests on its own I/O
// thread and runs handlers on bounded worker pools.
#include "selp/server/http_server.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <exception>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>

#include <nlohmann/json.hpp>
#include <openssl/crypto.h>
#include <openssl/evp.h>

#include "selp/common/allocator.h"
#include "selp/common/check.h"
#include "selp/common/log.h"
#include "selp/common/text.h"
#include "selp/service/problem.h"

#include "http_framing.h"
#include "http_transport.h"

#ifndef SELP_VERSION
#error "SELP_VERSION must be defined by the build"
#endif

namespace selp::server {
namespace {

using internal::Admission;
using internal::Clock;
using internal::Lane;
using internal::Reply;
using internal::RequestHead;
using internal::StatusText;
using Json = nlohmann::json;

constexpr std::string_view kProblemContentType = "application/problem+json";
constexpr std::string_view kRequestIdHeader = "X-Request-Id";
constexpr std::size_t kMaxRequestIdLength = 128;
// Freed heap memory selpd keeps for reuse before handing it back.
constexpr std::size_t kTrimAboveBytes = std::size_t{256} << 20;

// The google.rpc code of a problem the HTTP layer produces itself.
std::string_view TransportCode(int status) {
  switch (status) {
    case 401:
      return "UNAUTHENTICATED";
    case 404:
      return "NOT_FOUND";
    case 408:
      return "DEADLINE_EXCEEDED";
    case 429:
      return "RESOURCE_EXHAUSTED";
    case 503:
      return "UNAVAILABLE";
    default:
      return status < 500 ? "INVALID_ARGUMENT" : "INTERNAL";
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

using Headers = std::vector<std::pair<std::string, std::string>>;

std::string_view FindHeader(const Headers& headers, std::string_view name) {
  for (const auto& [key, value] : headers) {
    if (EqualsIgnoreCase(key, name)) return value;
  }
  return {};
}

// The client's X-Request-Id if valid, else a new one.
std::string RequestIdOf(const RequestHead* head) {
  if (head != nullptr) {
    const std::string_view id = FindHeader(head->headers, kRequestIdHeader);
    if (IsValidRequestId(id)) return std::string(id);
  }
  return NewRequestId();
}

Reply MakeReply(int status, std::string_view content_type, std::string body,
                const std::string& request_id) {
  Reply reply;
  reply.status = status;
  reply.headers = {{"Content-Type", std::string(content_type)},
                   {std::string(kRequestIdHeader), request_id}};
  reply.body = std::move(body);
  return reply;
}

// A problem of the HTTP layer (not from a handler's Error): RFC 9457's
// about:blank type, whose title is the HTTP reason phrase.
Reply ProblemReply(int status, std::string_view reason, std::string_view detail,
                   const std::string& request_id) {
  const Json body = {
      {"type", "about:blank"},
      {"title", StatusText(status)},
      {"status", status},
      {"detail", detail},
      {"instance", "urn:selp:request:" + request_id},
      {"code", TransportCode(status)},
      {"reason", reason},
      {"request_id", request_id},
      {"errors", Json::array()},
  };
  Reply reply =
      MakeReply(status, kProblemContentType, DumpJson(body), request_id);
  if (status == 429 || status == 503)
    reply.headers.emplace_back("Retry-After", "1");
  return reply;
}

// The problem for a handler's Error, in the shape the CLI shares
// (selp::service::ProblemJson). Internal errors are logged, not sent.
Reply ErrorReply(const Error& error, const std::string& request_id) {
  const Json body = service::ProblemJson(error, request_id);
  const int status = body.value("status", 500);
  if (status == 500) {
    log()->error("request {}: {}", request_id, error.ToString());
  }
  Reply reply =
      MakeReply(status, kProblemContentType, DumpJson(body), request_id);
  if (status == 429 || status == 503)
    reply.headers.emplace_back("Retry-After", "1");
  return reply;
}

// A generic 500 for an exception; the caller has logged what() already.
Reply InternalErrorReply(const std::string& request_id) {
  return ErrorReply(
      Error{ErrorCode::kInternal, "unhandled exception", "internal", {}},
      request_id);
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

// application/json or any structured +json type, parameters allowed.
bool IsJsonMediaType(std::string_view value) {
  std::string type(value.substr(0, value.find(';')));
  while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) {
    type.pop_back();
  }
  type = ToLowerAscii(type);
  return type == "application/json" ||
         (type.starts_with("application/") && type.ends_with("+json"));
}

bool IsProbe(std::string_view path) {
  return path == "/healthz" || path == "/readyz";
}

}  // namespace

std::string_view Version() { return SELP_VERSION; }

std::string_view HttpRequest::Header(std::string_view name) const {
  return FindHeader(headers, name);
}

HttpResponse JsonResponse(const nlohmann::json& body, int status) {
  HttpResponse response;
  response.status = status;
  response.body = DumpJson(body);
  return response;
}

class HttpServer::Impl {
 public:
  explicit Impl(HttpServerOptions options) : options_(std::move(options)) {
    SELP_THROW_UNLESS(options_.http_threads > 0, options_.http_threads);
    for (const std::string& key : options_.api_keys) {
      SELP_THROW_UNLESS(!key.empty(), "empty API key");
      key_digests_.push_back(Sha256(key));
    }
    internal::TransportOptions transport;
    transport.host = options_.host;
    transport.port = options_.port;
    transport.listen_backlog = options_.listen_backlog;
    transport.max_connections = options_.max_connections;
    transport.max_body_bytes = options_.max_body_bytes;
    transport.max_buffered_body_bytes = options_.max_buffered_body_bytes;
    transport.head_timeout = options_.head_timeout;
    transport.body_timeout = options_.body_timeout;
    transport.read_timeout = options_.read_timeout;
    transport.write_timeout = options_.write_timeout;
    transport.keep_alive_timeout = options_.keep_alive_timeout;
    transport.shutdown_grace = options_.shutdown_grace;
    transport.max_in_flight = options_.max_in_flight > 0
                                  ? options_.max_in_flight
                                  : 4 * options_.http_threads;
    // More workers than requests admitted would never run.
    transport.compute_workers =
        std::min(options_.http_threads, transport.max_in_flight);
    transport.tls_cert_file = options_.tls_cert_file;
    transport.tls_key_file = options_.tls_key_file;
    max_in_flight_ = transport.max_in_flight;
    transport_ = std::make_unique<internal::Transport>(
        std::move(transport),
        internal::TransportHandlers{
            [this](const RequestHead& head, Clock::time_point start) {
              return Admit(head, start);
            },
            [this](internal::Request&& request) {
              return Handle(std::move(request));
            },
            [this](int status, std::string_view reason, std::string detail,
                   const RequestHead* head, Clock::time_point start) {
              const std::string id = RequestIdOf(head);
              Reply reply = ProblemReply(status, reason, detail, id);
              LogAccess(head, reply, start);
              return reply;
            }});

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
          {{"selp_http_in_flight", "POST requests running or queued",
            transport_->in_flight()},
           {"selp_http_max_in_flight", "limit of POST requests in flight",
            max_in_flight_}});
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
    Result<int> port = transport_->Bind();
    if (port) bound_ = true;
    return port;
  }

  Result<void> Serve() {
    bound_ = true;
    return transport_->Serve();
  }
  void Stop() { transport_->Stop(); }
  bool is_running() const { return transport_->is_running(); }
  Metrics& metrics() { return metrics_; }
  int port() const { return transport_->port(); }

 private:
  // On the I/O thread, before the body is read: everything that can be
  // decided from the head (route, method, authentication, media type).
  Admission Admit(const RequestHead& head, Clock::time_point start) {
    Admission admission;
    const auto answer = [&](int status, std::string_view reason,
                            std::string detail, bool after_body) {
      const std::string id = RequestIdOf(&head);
      Reply reply = ProblemReply(status, reason, detail, id);
      if (status == 401) {
        reply.headers.emplace_back("WWW-Authenticate",
                                   "Bearer realm=\"selpd\"");
      }
      LogAccess(&head, reply, start);
      admission.answer = std::move(reply);
      admission.after_body = after_body;
      return admission;
    };
    const auto route = routes_.find(head.path);
    if (route == routes_.end()) {
      return answer(404, "http.not_found",
                    "no route for " + head.method + " " + head.path, true);
    }
    if (!Allows(route->second, head.method)) {
      Admission refused =
          answer(405, "http.method_not_allowed",
                 head.method + " is not allowed on " + head.path, true);
      refused.answer->headers.emplace_back("Allow", AllowHeader(route->second));
      return refused;
    }
    if (!key_digests_.empty() && !IsProbe(head.path) &&
        !public_paths_.contains(head.path) && !Authorized(head)) {
      // Before the body is read: unauthenticated bodies cost nothing.
      return answer(401, "auth.unauthenticated",
                    "this server needs 'Authorization: Bearer <API key>'",
                    false);
    }
    if (head.method == "POST" &&
        !IsJsonMediaType(FindHeader(head.headers, "Content-Type"))) {
      return answer(415, "http.unsupported_media_type",
                    "request bodies must be JSON (Content-Type: "
                    "application/json)",
                    true);
    }
    admission.lane = IsProbe(head.path) ? Lane::kInline
                     : head.method == "GET" || head.method == "HEAD"
                         ? Lane::kLight
                         : Lane::kCompute;
    return admission;
  }

  // On a worker (or the I/O thread for probes): runs the route's handler.
  // The one place where handler failures turn into responses.
  Reply Handle(internal::Request&& incoming) {
    const RequestHead& head = incoming.head;
    const std::string id = RequestIdOf(&head);
    const std::string method = head.method == "HEAD" ? "GET" : head.method;
    const Handler& handler = routes_.at(head.path).at(method);
    HttpRequest request{head.method,  head.path, std::move(incoming.body),
                        head.headers, id,        incoming.stop};
    Reply reply;
    try {
      Result<HttpResponse> result = handler(request);
      if (result) {
        reply = MakeReply(result->status, result->content_type,
                          std::move(result->body), id);
        for (auto& header : result->headers) {
          reply.headers.push_back(std::move(header));
        }
      } else {
        reply = ErrorReply(result.error(), id);
      }
    } catch (const std::exception& e) {
      log()->error("request {}: {} {} threw: {}", id, head.method, head.path,
                   e.what());
      reply = InternalErrorReply(id);
    } catch (...) {
      log()->error("request {}: {} {} threw a non-standard exception", id,
                   head.method, head.path);
      reply = InternalErrorReply(id);
    }
    LogAccess(&head, reply, incoming.start);
    // After a peak (a large automaton), give the memory back rather than
    // keep the resident size at its high-water mark for good.
    TrimFreedMemoryAbove(kTrimAboveBytes);
    return reply;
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
  bool Authorized(const RequestHead& head) const {
    const std::string_view header = FindHeader(head.headers, "Authorization");
    constexpr std::string_view kScheme = "Bearer ";
    if (header.size() <= kScheme.size() ||
        !EqualsIgnoreCase(header.substr(0, kScheme.size()), kScheme)) {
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

  // One metrics observation and one access-log line per answer.
  void LogAccess(const RequestHead* head, const Reply& reply,
                 Clock::time_point start) {
    try {
      const std::string_view path =
          head != nullptr ? std::string_view(head->path) : "";
      const std::string_view method =
          head != nullptr ? std::string_view(head->method) : "";
      // Unknown paths share one label, so that scanners cannot grow the
      // series without bound.
      const bool known = routes_.contains(std::string(path));
      const double seconds =
          std::chrono::duration<double>(Clock::now() - start).count();
      metrics_.ObserveRequest(known ? path : "unmatched",
                              known || method.size() <= 8 ? method : "other",
                              reply.status, seconds);
      if (path == "/healthz" && reply.status < 400) return;
      const Json line = {
          {"request_id", RequestIdHeader(reply)},
          {"method", method},
          {"path", path},
          {"status", reply.status},
          {"bytes", reply.body.size()},
          {"duration_ms", seconds * 1000.0},
      };
      log()->info("{}", DumpJson(line));
    } catch (...) {
      // Logging must never fail a request.
    }
  }

  static std::string_view RequestIdHeader(const Reply& reply) {
    return FindHeader(reply.headers, kRequestIdHeader);
  }

  HttpServerOptions options_;
  Metrics metrics_;
  // SHA-256 digests of the accepted API keys; empty: no authentication.
  std::vector<std::array<unsigned char, 32>> key_digests_;
  // path -> method -> handler; written only before Bind(), then read-only.
  std::map<std::string, std::map<std::string, Handler>> routes_;
  std::set<std::string> public_paths_;  // served without an API key
  std::atomic<bool> bound_{false};
  int max_in_flight_{0};
  std::unique_ptr<internal::Transport> transport_;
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
