// selpd's connection layer, in the shape of llama.cpp's server: one I/O
// thread runs an epoll loop over every connection (accepting, TLS, reading
// and framing request heads and bodies, writing answers, all non-blocking),
// and hands complete requests to fixed worker pools through bounded queues.
// An idle or slow connection costs a buffer of at most one request head and
// no thread; every phase has a deadline. HttpServer (http_server.cc) adds
// routing, authentication, problem+json and logs on top.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "selp/common/error.h"
#include "selp/common/stop_token.h"

#include "http_framing.h"

namespace selp::server::internal {

using Clock = std::chrono::steady_clock;

struct TransportOptions {
  std::string host{"127.0.0.1"};
  int port{8080};
  int listen_backlog{1024};
  std::size_t max_connections{4096};
  HeadLimits head_limits{};
  std::uint64_t max_body_bytes{std::uint64_t{16} << 20};
  // The request bodies held at once, from their head until their answer
  // (being received, queued or running); a body that would pass it gets the
  // `overloaded` answer before it is read.
  std::uint64_t max_buffered_body_bytes{std::uint64_t{256} << 20};
  // The whole request head (from its first byte), the whole body, and the
  // longest silence while either arrives.
  std::chrono::milliseconds head_timeout{std::chrono::seconds(10)};
  std::chrono::milliseconds body_timeout{std::chrono::seconds(60)};
  std::chrono::milliseconds read_timeout{std::chrono::seconds(5)};
  // The longest a response write may make no progress.
  std::chrono::milliseconds write_timeout{std::chrono::seconds(5)};
  std::chrono::milliseconds keep_alive_timeout{std::chrono::seconds(5)};
  std::chrono::milliseconds shutdown_grace{std::chrono::seconds(10)};
  // Compute lane: workers, and requests admitted at once (running plus
  // queued); beyond it the `overloaded` answer.
  int compute_workers{8};
  int max_in_flight{32};
  // Light lane (cheap GET routes), separate so that saturated compute does
  // not starve it.
  int light_workers{2};
  int light_queue{256};
  // PEM files; both set: TLS.
  std::string tls_cert_file;
  std::string tls_key_file;
};

// A response as bytes to frame; `close` ends the connection after it.
struct Reply {
  int status{200};
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  bool close{false};
};

struct Request {
  RequestHead head;
  std::string body;
  Clock::time_point start;  // when the head was complete
  StopToken stop;           // cancelled when the client goes away
};

enum class Lane { kInline, kLight, kCompute };

// What to do with a request whose head has arrived.
struct Admission {
  Lane lane{Lane::kCompute};
  // Set: answer this without running a handler; `after_body` first reads
  // (and drops) the body so that the connection stays usable, otherwise the
  // body is left unread and the connection closes.
  std::optional<Reply> answer;
  bool after_body{false};
};

struct TransportHandlers {
  // On the I/O thread, for every well-framed head; must be cheap.
  std::function<Admission(const RequestHead&, Clock::time_point start)> admit;
  // The answer to a complete request: on a worker of its lane, or on the I/O
  // thread for Lane::kInline.
  std::function<Reply(Request&&)> handle;
  // A problem the transport answers itself (bad framing, timeouts,
  // overload); `head` is null when no head was parsed.
  std::function<Reply(int status, std::string_view reason, std::string detail,
                      const RequestHead* head, Clock::time_point start)>
      problem;
};

// Thread safety: Bind() and Serve() from one thread; Stop(), is_running(),
// port() and in_flight() from any.
class Transport {
 public:
  Transport(TransportOptions options, TransportHandlers handlers);
  ~Transport();
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  // The TLS context's state: an error if the certificate or key is bad.
  [[nodiscard]] Result<void> CheckTls() const;
  [[nodiscard]] Result<int> Bind();
  // Runs the loop until Stop(): then stops accepting, closes idle and
  // partial connections, lets in-flight requests finish for up to
  // shutdown_grace, cancels the rest, closes everything and returns.
  [[nodiscard]] Result<void> Serve();
  void Stop();

  [[nodiscard]] bool is_running() const;
  [[nodiscard]] int port() const;
  // Compute requests admitted and not yet answered.
  [[nodiscard]] int in_flight() const;

 private:
  class Loop;
  std::unique_ptr<Loop> loop_;
};

}  // namespace selp::server::internal
