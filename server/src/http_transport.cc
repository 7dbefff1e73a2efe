#include "http_transport.h"

#include <netdb.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <unordered_map>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>

#include "selp/common/check.h"
#include "selp/common/log.h"

namespace selp::server::internal {
namespace {

using std::chrono::milliseconds;

constexpr std::uint64_t kWakeId = 0;
constexpr std::uint64_t kListenId = 1;
constexpr std::size_t kReadChunk = 16 * 1024;
// How long a closing connection drains what the client still sends, so that
// the kernel does not reset the connection before the answer is read.
constexpr milliseconds kLingerTime{2000};
constexpr milliseconds kTick{50};
// Compute workers yield the CPU to the I/O thread (about 3:1 by weight).
constexpr int kComputeNice = 5;

// A fixed pool of threads over a bounded queue. `capacity` counts running
// and queued tasks; a task holds its slot until it calls Release().
class WorkerPool {
 public:
  // `nice`: added to the threads' scheduling niceness, so that the I/O
  // thread (and with it /healthz) keeps the CPU when every worker is busy.
  WorkerPool(int threads, std::size_t capacity, int nice)
      : capacity_(capacity) {
    for (int i = 0; i < threads; ++i) {
      threads_.emplace_back([this, nice] {
        // Linux applies PRIO_PROCESS with a thread id to that thread only.
        ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()),
                      ::getpriority(PRIO_PROCESS, 0) + nice);
        Run();
      });
    }
  }
  ~WorkerPool() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (std::thread& thread : threads_) thread.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  bool TrySubmit(std::function<void()> task) {
    {
      std::lock_guard lock(mutex_);
      if (load_ >= capacity_) return false;
      ++load_;
      queue_.push_back(std::move(task));
    }
    ready_.notify_one();
    return true;
  }
  // Frees the slot of a task: called by the task once its result exists,
  // before the client can see it and send the next request.
  void Release() {
    std::lock_guard lock(mutex_);
    --load_;
  }
  std::size_t load() const {
    std::lock_guard lock(mutex_);
    return load_;
  }

 private:
  void Run() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();
    }
  }

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> queue_;
  std::size_t load_{0};
  bool stopping_{false};
  std::vector<std::thread> threads_;
};

enum class Phase { kHandshake, kHead, kBody, kBusy, kWrite, kLinger };

struct Connection {
  std::uint64_t id{0};
  int fd{-1};
  SSL* ssl{nullptr};
  Phase phase{Phase::kHead};
  std::string in;
  std::string out;
  std::size_t out_sent{0};
  bool peer_eof{false};
  bool probed{false};
  bool want_write{false};  // TLS needs the socket writable to go on
  bool close_after_write{false};
  bool keep_alive{true};
  std::uint32_t events{0};  // current epoll interest
  Clock::time_point phase_start;
  Clock::time_point last_io;
  bool head_started{false};
  bool fresh{true};  // no request answered yet
  RequestHead head;
  Admission admission;
  Clock::time_point request_start;
  std::optional<StopSource> cancel;
  std::uint64_t body_reserved{0};  // of the loop's body budget
};

enum class Io { kOk, kAgain, kEof, kError };

std::string Serialize(const Reply& reply, bool head_only, bool close) {
  std::string out = "HTTP/1.1 " + std::to_string(reply.status) + " " +
                    std::string(StatusText(reply.status)) + "\r\n";
  for (const auto& [name, value] : reply.headers) {
    out += name;
    out += ": ";
    out += value;
    out += "\r\n";
  }
  out += "Content-Length: " + std::to_string(reply.body.size()) + "\r\n";
  out += close ? "Connection: close\r\n\r\n" : "Connection: keep-alive\r\n\r\n";
  if (!head_only) out += reply.body;
  return out;
}

}  // namespace

class Transport::Loop {
 public:
  Loop(TransportOptions options, TransportHandlers handlers)
      : options_(std::move(options)), handlers_(std::move(handlers)) {
    SELP_THROW_UNLESS(options_.compute_workers > 0, options_.compute_workers);
    SELP_THROW_UNLESS(options_.max_in_flight >= options_.compute_workers,
                      options_.max_in_flight, options_.compute_workers);
    SELP_THROW_UNLESS(
        options_.tls_cert_file.empty() == options_.tls_key_file.empty(),
        "TLS needs both a certificate and a key");
    if (!options_.tls_cert_file.empty()) tls_ = NewTlsContext();
    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
    SELP_THROW_UNLESS(wake_fd_ >= 0 && epoll_fd_ >= 0, std::strerror(errno));
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.u64 = kWakeId;
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &event);
  }

  ~Loop() {
    for (auto& [id, connection] : connections_) CloseSocket(*connection);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    ::close(epoll_fd_);
    ::close(wake_fd_);
    if (tls_ != nullptr) SSL_CTX_free(tls_);
  }

  Result<void> CheckTls() const {
    if (!options_.tls_cert_file.empty() && tls_ == nullptr) {
      return MakeError(ErrorCode::kUnavailable, "server.tls_invalid",
                       "cannot serve TLS with certificate '" +
                           options_.tls_cert_file + "' and key '" +
                           options_.tls_key_file +
                           "' (unreadable, malformed or not a pair)");
    }
    return {};
  }

  Result<int> Bind() {
    if (listen_fd_ >= 0) return port_.load();
    if (Result<void> tls = CheckTls(); !tls) return Unexpected(tls.error());
    const auto failed = [this](std::string_view what, int error) {
      return MakeError(
          ErrorCode::kUnavailable, "server.bind_failed",
          "cannot listen on " + options_.host + ":" +
              std::to_string(options_.port) + ": " + std::string(what) +
              (error != 0 ? std::string(": ") + std::strerror(error)
                          : std::string()));
    };
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* found = nullptr;
    const std::string service = std::to_string(options_.port);
    if (const int rc = ::getaddrinfo(options_.host.c_str(), service.c_str(),
                                     &hints, &found);
        rc != 0) {
      return failed(::gai_strerror(rc), 0);
    }
    int error = 0;
    for (addrinfo* a = found; a != nullptr && listen_fd_ < 0; a = a->ai_next) {
      const int fd =
          ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
                   a->ai_protocol);
      if (fd < 0) {
        error = errno;
        continue;
      }
      // SO_REUSEADDR only: SO_REUSEPORT would let a second selpd share the
      // port silently.
      const int yes = 1;
      ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
      if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 ||
          ::listen(fd, options_.listen_backlog) != 0) {
        error = errno;
        ::close(fd);
        continue;
      }
      listen_fd_ = fd;
    }
    ::freeaddrinfo(found);
    if (listen_fd_ < 0) return failed("bind", error);
    sockaddr_storage bound{};
    socklen_t length = sizeof bound;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &length);
    port_ = ntohs(bound.ss_family == AF_INET6
                      ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                      : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
    return port_.load();
  }

  Result<void> Serve() {
    if (listen_fd_ < 0) {
      Result<int> bound = Bind();
      if (!bound) return Unexpected(bound.error());
    }
    compute_ = std::make_unique<WorkerPool>(
        options_.compute_workers,
        static_cast<std::size_t>(options_.max_in_flight), kComputeNice);
    light_ = std::make_unique<WorkerPool>(
        options_.light_workers,
        static_cast<std::size_t>(options_.light_workers + options_.light_queue),
        0);
    SetListening(true);
    running_ = true;
    std::optional<Clock::time_point> drain_deadline;
    bool cancelled = false;
    epoll_event events[256];
    for (;;) {
      if (stop_requested_.load() && !drain_deadline) {
        drain_deadline = Clock::now() + options_.shutdown_grace;
        BeginDrain();
      }
      if (drain_deadline && connections_.empty()) break;
      if (drain_deadline && !cancelled && Clock::now() >= *drain_deadline) {
        // Grace is over: cancel what still runs and drop every connection.
        cancelled = true;
        std::vector<std::uint64_t> ids;
        for (auto& [id, connection] : connections_) ids.push_back(id);
        for (std::uint64_t id : ids) Close(id);
        break;
      }
      const int n = ::epoll_wait(epoll_fd_, events, std::size(events),
                                 static_cast<int>(kTick.count()));
      if (n < 0 && errno != EINTR) {
        running_ = false;
        return MakeError(ErrorCode::kUnavailable, "server.accept_failed",
                         std::string("epoll_wait: ") + std::strerror(errno));
      }
      for (int i = 0; i < n; ++i) {
        const std::uint64_t id = events[i].data.u64;
        if (id == kWakeId) {
          std::uint64_t count = 0;
          [[maybe_unused]] const ssize_t r =
              ::read(wake_fd_, &count, sizeof count);
        } else if (id == kListenId) {
          Accept();
        } else {
          OnEvent(id, events[i].events);
        }
      }
      DeliverCompletions();
      Sweep();
    }
    SetListening(false);
    running_ = false;
    // Workers finish their current tasks (cancelled after the grace).
    light_.reset();  // first: its /metrics tasks read compute_
    compute_.reset();
    completions_.clear();
    return {};
  }

  void Stop() {
    stop_requested_ = true;
    Wake();
  }

  bool is_running() const { return running_.load(); }
  int port() const { return port_.load(); }
  int in_flight() const {
    return compute_ != nullptr ? static_cast<int>(compute_->load()) : 0;
  }

 private:
  struct Completion {
    std::uint64_t id;
    Reply reply;
  };

  SSL_CTX* NewTlsContext() const {
    const std::string& cert = options_.tls_cert_file;
    const std::string& key = options_.tls_key_file;
    SSL_CTX* ctx = SSL_CTX_new(TLS_server_method());
    if (ctx == nullptr) return nullptr;
    SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION);
    SSL_CTX_set_mode(ctx, SSL_MODE_ENABLE_PARTIAL_WRITE |
                              SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
    SSL_CTX_set_options(ctx, SSL_OP_IGNORE_UNEXPECTED_EOF);
    if (SSL_CTX_use_certificate_chain_file(ctx, cert.c_str()) != 1 ||
        SSL_CTX_use_PrivateKey_file(ctx, key.c_str(), SSL_FILETYPE_PEM) != 1 ||
        SSL_CTX_check_private_key(ctx) != 1) {
      ERR_clear_error();
      SSL_CTX_free(ctx);
      return nullptr;
    }
    return ctx;
  }

  void Wake() {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t r = ::write(wake_fd_, &one, sizeof one);
  }

  void SetListening(bool on) {
    if (listen_fd_ < 0 || on == listening_) return;
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.u64 = kListenId;
    ::epoll_ctl(epoll_fd_, on ? EPOLL_CTL_ADD : EPOLL_CTL_DEL, listen_fd_,
                &event);
    listening_ = on;
  }

  void Accept() {
    for (;;) {
      const int fd =
          ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS ||
            errno == ENOMEM) {
          // Out of descriptors: pause accepting for a tick instead of
          // spinning on a listener that stays readable.
          SetListening(false);
          accept_paused_until_ = Clock::now() + kTick;
          log()->warn("accept: {}; pausing", std::strerror(errno));
        }
        return;
      }
      if (connections_.size() >= options_.max_connections) {
        ::close(fd);
        continue;
      }
      const int yes = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
      auto connection = std::make_unique<Connection>();
      connection->id = next_id_++;
      connection->fd = fd;
      connection->phase_start = connection->last_io = Clock::now();
      if (tls_ != nullptr) {
        connection->ssl = SSL_new(tls_);
        if (connection->ssl == nullptr) {
          ::close(fd);
          continue;
        }
        SSL_set_fd(connection->ssl, fd);
        SSL_set_accept_state(connection->ssl);
        connection->phase = Phase::kHandshake;
      }
      Connection& c = *connection;
      connections_.emplace(c.id, std::move(connection));
      epoll_event event{};
      event.events = EPOLLIN | EPOLLRDHUP;
      event.data.u64 = c.id;
      c.events = event.events;
      ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &event);
      Pump(c);
    }
  }

  void OnEvent(std::uint64_t id, std::uint32_t events) {
    const auto found = connections_.find(id);
    if (found == connections_.end()) return;
    Connection& c = *found->second;
    if ((events & EPOLLERR) != 0 ||
        ((events & EPOLLHUP) != 0 && c.phase == Phase::kBusy)) {
      // Reset or fully closed: a running request is cancelled.
      Close(id);
      return;
    }
    if ((events & EPOLLRDHUP) != 0 && c.phase == Phase::kBusy) {
      c.peer_eof = true;
      Probe(c);
    }
    Pump(c);
  }

  // The peer sent FIN while its request runs: it may have only half-closed
  // (and still wait for the answer) or be gone. An interim 100 response
  // tells them apart: a closed socket answers it with a reset (EPOLLERR),
  // which cancels the request. RFC 9110 §15.2 obliges HTTP/1.1 clients to
  // skip unexpected 1xx responses.
  void Probe(Connection& c) {
    if (c.probed || c.head.minor_version == 0) return;
    c.probed = true;
    c.out.append("HTTP/1.1 100 Continue\r\n\r\n");
  }

  // Advances `c` as far as its socket and buffers allow, then updates its
  // epoll interest. Iterative, so that many pipelined requests answered on
  // this thread do not recurse.
  void Pump(Connection& c) {
    const std::uint64_t id = c.id;
    for (int round = 0; round < 1024; ++round) {
      bool progressed = false;
      if (c.out_sent < c.out.size() ||
          (c.want_write && c.phase != Phase::kHandshake)) {
        const Io io = Flush(c);
        if (io == Io::kError) return Close(id);
        if (c.out_sent == c.out.size()) {
          c.out.clear();
          c.out_sent = 0;
          if (c.phase == Phase::kWrite) {
            if (!FinishResponse(c)) return;
            progressed = true;
          }
        }
      }
      if (c.phase == Phase::kHandshake) {
        ERR_clear_error();
        const int rc = SSL_do_handshake(c.ssl);
        if (rc == 1) {
          c.phase = Phase::kHead;
          c.phase_start = Clock::now();
          progressed = true;
        } else {
          const int error = SSL_get_error(c.ssl, rc);
          if (error == SSL_ERROR_WANT_READ) {
            c.want_write = false;
          } else if (error == SSL_ERROR_WANT_WRITE) {
            c.want_write = true;
          } else {
            return Close(id);
          }
        }
      }
      if (c.phase == Phase::kHead || c.phase == Phase::kBody ||
          c.phase == Phase::kLinger) {
        const std::size_t before = c.in.size();
        const bool eof_before = c.peer_eof;
        if (Read(c) == Io::kError) return Close(id);
        if (c.phase == Phase::kLinger) {
          c.in.clear();
          if (c.peer_eof) return Close(id);
        } else {
          progressed |= c.in.size() != before || c.peer_eof != eof_before;
          const Phase phase = c.phase;
          if (!Advance(c)) return;  // closed
          progressed |= c.phase != phase;
        }
      }
      if (!progressed) break;
    }
    UpdateInterest(c);
  }

  Io Flush(Connection& c) {
    while (c.out_sent < c.out.size()) {
      const std::size_t left = c.out.size() - c.out_sent;
      const char* data = c.out.data() + c.out_sent;
      ssize_t n = 0;
      if (c.ssl != nullptr) {
        ERR_clear_error();
        const int rc =
            SSL_write(c.ssl, data,
                      static_cast<int>(std::min<std::size_t>(left, 1 << 30)));
        if (rc <= 0) {
          const int error = SSL_get_error(c.ssl, rc);
          if (error == SSL_ERROR_WANT_WRITE || error == SSL_ERROR_WANT_READ) {
            return Io::kAgain;
          }
          return Io::kError;
        }
        n = rc;
      } else {
        n = ::send(c.fd, data, left, MSG_NOSIGNAL);
        if (n < 0) {
          if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
            return Io::kAgain;
          }
          return Io::kError;
        }
      }
      c.out_sent += static_cast<std::size_t>(n);
      c.last_io = Clock::now();
    }
    c.want_write = false;
    return Io::kOk;
  }

  // Reads what is available, up to what the current phase may buffer.
  Io Read(Connection& c) {
    const std::size_t head_cap = options_.head_limits.max_head_bytes + 1;
    const std::size_t cap =
        c.phase == Phase::kBody
            ? static_cast<std::size_t>(c.head.content_length) + head_cap
            : head_cap;
    char buffer[kReadChunk];
    // At most 1 MiB per call, for fairness between connections.
    for (int chunk = 0; chunk < 64 && !c.peer_eof &&
                        (c.phase == Phase::kLinger || c.in.size() < cap);
         ++chunk) {
      const std::size_t want = c.phase == Phase::kLinger
                                   ? sizeof buffer
                                   : std::min(sizeof buffer, cap - c.in.size());
      ssize_t n = 0;
      if (c.ssl != nullptr) {
        ERR_clear_error();
        const int rc = SSL_read(c.ssl, buffer, static_cast<int>(want));
        if (rc <= 0) {
          const int error = SSL_get_error(c.ssl, rc);
          if (error == SSL_ERROR_WANT_READ) return Io::kAgain;
          if (error == SSL_ERROR_WANT_WRITE) {
            c.want_write = true;
            return Io::kAgain;
          }
          if (error == SSL_ERROR_ZERO_RETURN) {
            c.peer_eof = true;
            return Io::kEof;
          }
          return Io::kError;
        }
        n = rc;
      } else {
        n = ::recv(c.fd, buffer, want, 0);
        if (n < 0) {
          if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
            return Io::kAgain;
          }
          return Io::kError;
        }
        if (n == 0) {
          c.peer_eof = true;
          return Io::kEof;
        }
      }
      if (c.phase == Phase::kHead && !c.head_started && n > 0) {
        c.head_started = true;
        c.phase_start = Clock::now();
      }
      c.in.append(buffer, static_cast<std::size_t>(n));
      c.last_io = Clock::now();
    }
    return Io::kOk;
  }

  // Frames what `c` has buffered. Returns false if `c` was closed.
  bool Advance(Connection& c) {
    if (c.phase == Phase::kHead) {
      if (c.in.empty()) {
        if (c.peer_eof || draining_) {
          Close(c.id);
          return false;
        }
        return true;
      }
      HeadParse parsed = ParseRequestHead(c.in, options_.head_limits);
      if (std::holds_alternative<HeadIncomplete>(parsed)) {
        if (c.peer_eof) {
          Close(c.id);  // a partial request that can never complete
          return false;
        }
        return true;
      }
      const Clock::time_point start = Clock::now();
      if (const auto* error = std::get_if<HeadError>(&parsed)) {
        Answer(c,
               handlers_.problem(error->status, error->reason, error->detail,
                                 nullptr, start),
               /*close=*/true);
        return true;
      }
      c.head = std::move(std::get<RequestHead>(parsed));
      c.in.erase(0, c.head.head_bytes);
      c.request_start = start;
      c.keep_alive = c.head.keep_alive;
      if (c.head.has_transfer_encoding) {
        // No chunked bodies: their size is not known up front.
        Answer(c,
               handlers_.problem(
                   411, "http.length_required",
                   "request bodies must be sent with a Content-Length header",
                   &c.head, start),
               true);
        return true;
      }
      if (c.head.content_length > options_.max_body_bytes) {
        Answer(c,
               handlers_.problem(413, "http.payload_too_large",
                                 "the request body exceeds the limit of " +
                                     std::to_string(options_.max_body_bytes) +
                                     " bytes",
                                 &c.head, start),
               true);
        return true;
      }
      const std::string& m = c.head.method;
      if (!c.head.has_content_length &&
          (m == "POST" || m == "PUT" || m == "PATCH")) {
        Answer(c,
               handlers_.problem(
                   411, "http.length_required",
                   "request bodies must be sent with a Content-Length header",
                   &c.head, start),
               true);
        return true;
      }
      c.admission = handlers_.admit(c.head, start);
      if (c.admission.answer && !c.admission.after_body) {
        // The body stays unread, so the connection cannot be reused.
        const bool close = c.head.content_length > 0;
        Answer(c, std::move(*c.admission.answer), close);
        return true;
      }
      if (!ReserveBody(c)) return true;
      if (c.head.expect_continue && c.in.size() < c.head.content_length) {
        c.out.append("HTTP/1.1 100 Continue\r\n\r\n");
      }
      c.phase = Phase::kBody;
      c.phase_start = Clock::now();
    }
    if (c.phase == Phase::kBody) {
      if (c.in.size() < c.head.content_length) {
        if (c.peer_eof) {
          Close(c.id);
          return false;
        }
        return true;
      }
      std::string body = c.in.substr(0, c.head.content_length);
      c.in.erase(0, c.head.content_length);
      if (c.admission.answer) {
        Answer(c, std::move(*c.admission.answer), false);
        return true;
      }
      Dispatch(c, std::move(body));
    }
    return true;
  }

  // Takes the body's bytes from the budget of bodies held at once, or
  // answers `overloaded` and closes (the body stays unread).
  bool ReserveBody(Connection& c) {
    const std::uint64_t size = c.head.content_length;
    if (size <= options_.max_buffered_body_bytes - buffered_body_bytes_) {
      buffered_body_bytes_ += size;
      c.body_reserved = size;
      return true;
    }
    Reply reply = handlers_.problem(
        503, "server.overloaded",
        "request bodies held at once would pass the limit of " +
            std::to_string(options_.max_buffered_body_bytes) +
            " bytes; retry later",
        &c.head, c.request_start);
    reply.headers.emplace_back("Retry-After", "1");
    Answer(c, std::move(reply), /*close=*/true);
    return false;
  }

  void ReleaseBody(Connection& c) {
    buffered_body_bytes_ -= c.body_reserved;
    c.body_reserved = 0;
  }

  void Dispatch(Connection& c, std::string body) {
    c.cancel.emplace();
    Request request{c.head, std::move(body), c.request_start,
                    c.cancel->Token()};
    const Lane lane = c.admission.lane;
    if (lane == Lane::kInline) {
      Answer(c, handlers_.handle(std::move(request)), false);
      return;
    }
    c.phase = Phase::kBusy;
    c.phase_start = Clock::now();
    if (c.peer_eof) Probe(c);
    WorkerPool& pool = lane == Lane::kCompute ? *compute_ : *light_;
    auto shared = std::make_shared<Request>(std::move(request));
    const std::uint64_t id = c.id;
    const bool queued = pool.TrySubmit([this, id, shared, &pool] {
      Reply reply = handlers_.handle(std::move(*shared));
      pool.Release();
      {
        std::lock_guard lock(completions_mutex_);
        completions_.push_back({id, std::move(reply)});
      }
      Wake();
    });
    if (!queued) {
      const std::string detail =
          lane == Lane::kCompute ? "the server is at its limit of " +
                                       std::to_string(options_.max_in_flight) +
                                       " requests in flight; retry later"
                                 : "the server is busy; retry later";
      Reply reply = handlers_.problem(lane == Lane::kCompute ? 429 : 503,
                                      "server.overloaded", detail, &c.head,
                                      c.request_start);
      reply.headers.emplace_back("Retry-After", "1");
      Answer(c, std::move(reply), false);
    }
  }

  void DeliverCompletions() {
    std::deque<Completion> done;
    {
      std::lock_guard lock(completions_mutex_);
      done.swap(completions_);
    }
    for (Completion& completion : done) {
      const auto found = connections_.find(completion.id);
      if (found == connections_.end()) continue;  // the client went away
      Connection& c = *found->second;
      Answer(c, std::move(completion.reply), false);
      Pump(c);
    }
  }

  // Queues `reply` as the answer to the current request.
  void Answer(Connection& c, Reply reply, bool close) {
    ReleaseBody(c);
    c.close_after_write =
        close || reply.close || !c.keep_alive || c.peer_eof || draining_;
    c.out.append(
        Serialize(reply, c.head.method == "HEAD", c.close_after_write));
    c.phase = Phase::kWrite;
    c.phase_start = c.last_io = Clock::now();
    c.cancel.reset();
  }

  // The answer is written: close, or wait for the next request. Returns
  // false if `c` was closed.
  bool FinishResponse(Connection& c) {
    c.fresh = false;
    c.head = RequestHead{};
    c.admission = Admission{};
    if (!c.close_after_write) {
      c.phase = Phase::kHead;
      c.head_started = !c.in.empty();
      c.phase_start = c.last_io = Clock::now();
      return true;
    }
    if (c.peer_eof) {
      Close(c.id);
      return false;
    }
    // Half-close and drain, so that unread request bytes do not make the
    // kernel reset the connection before the client has read the answer.
    if (c.ssl != nullptr) SSL_shutdown(c.ssl);
    ::shutdown(c.fd, SHUT_WR);
    c.in.clear();
    c.phase = Phase::kLinger;
    c.phase_start = Clock::now();
    return true;
  }

  void UpdateInterest(Connection& c) {
    std::uint32_t events = 0;
    switch (c.phase) {
      case Phase::kHandshake:
      case Phase::kHead:
      case Phase::kBody:
      case Phase::kLinger:
        events = c.peer_eof ? 0u : std::uint32_t{EPOLLIN | EPOLLRDHUP};
        break;
      case Phase::kBusy:
        // Only the peer's FIN (once); resets arrive as EPOLLERR.
        events = c.peer_eof ? 0u : std::uint32_t{EPOLLRDHUP};
        break;
      case Phase::kWrite:
        break;
    }
    if (c.out_sent < c.out.size() || c.want_write) events |= EPOLLOUT;
    if (events == c.events) return;
    epoll_event event{};
    event.events = events;
    event.data.u64 = c.id;
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, c.fd, &event);
    c.events = events;
  }

  // Enforces each phase's deadline.
  void Sweep() {
    const Clock::time_point now = Clock::now();
    if (now < next_sweep_) return;
    next_sweep_ = now + kTick;
    if (!listening_ && !draining_ && now >= accept_paused_until_) {
      SetListening(true);
    }
    std::vector<std::uint64_t> expired_silently;
    std::vector<std::uint64_t> timed_out;
    for (auto& [id, connection] : connections_) {
      Connection& c = *connection;
      const auto since = [&](Clock::time_point t, milliseconds limit) {
        return now - t >= limit;
      };
      switch (c.phase) {
        case Phase::kHandshake:
          if (since(c.phase_start, options_.head_timeout)) {
            expired_silently.push_back(id);
          }
          break;
        case Phase::kHead:
          if (!c.head_started) {
            if (since(c.phase_start, c.fresh ? options_.head_timeout
                                             : options_.keep_alive_timeout)) {
              expired_silently.push_back(id);
            }
          } else if (since(c.phase_start, options_.head_timeout) ||
                     since(c.last_io, options_.read_timeout)) {
            timed_out.push_back(id);
          }
          break;
        case Phase::kBody:
          if (since(c.phase_start, options_.body_timeout) ||
              since(c.last_io, options_.read_timeout)) {
            timed_out.push_back(id);
          }
          break;
        case Phase::kWrite:
          if (since(c.last_io, options_.write_timeout)) {
            expired_silently.push_back(id);
          }
          break;
        case Phase::kLinger:
          if (since(c.phase_start, kLingerTime)) {
            expired_silently.push_back(id);
          }
          break;
        case Phase::kBusy:
          break;
      }
    }
    for (std::uint64_t id : expired_silently) Close(id);
    for (std::uint64_t id : timed_out) {
      Connection& c = *connections_.at(id);
      const bool has_head = c.phase == Phase::kBody;
      Answer(c,
             handlers_.problem(408, "http.request_timeout",
                               "the request was not received in time",
                               has_head ? &c.head : nullptr, c.phase_start),
             true);
      Pump(c);
    }
  }

  // Shutdown: no new connections; connections without a request in flight
  // are closed now, the others after their answer.
  void BeginDrain() {
    draining_ = true;
    SetListening(false);
    if (listen_fd_ >= 0) {
      ::close(listen_fd_);
      listen_fd_ = -1;
    }
    std::vector<std::uint64_t> idle;
    for (auto& [id, connection] : connections_) {
      if (connection->phase != Phase::kBusy &&
          connection->phase != Phase::kWrite) {
        idle.push_back(id);
      }
    }
    for (std::uint64_t id : idle) Close(id);
  }

  void CloseSocket(Connection& c) {
    if (c.cancel) c.cancel->Cancel();
    if (c.ssl != nullptr) SSL_free(c.ssl);
    c.ssl = nullptr;
    ::close(c.fd);  // also removes it from the epoll set
  }

  void Close(std::uint64_t id) {
    const auto found = connections_.find(id);
    if (found == connections_.end()) return;
    // A request still running was cancelled with its connection.
    ReleaseBody(*found->second);
    CloseSocket(*found->second);
    connections_.erase(found);
  }

  TransportOptions options_;
  TransportHandlers handlers_;
  SSL_CTX* tls_{nullptr};
  int epoll_fd_{-1};
  int wake_fd_{-1};
  int listen_fd_{-1};
  bool listening_{false};
  bool draining_{false};
  Clock::time_point accept_paused_until_{};
  Clock::time_point next_sweep_{};
  std::atomic<int> port_{0};
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
  std::uint64_t next_id_{kListenId + 1};
  std::unordered_map<std::uint64_t, std::unique_ptr<Connection>> connections_;
  std::unique_ptr<WorkerPool> compute_;
  std::unique_ptr<WorkerPool> light_;
  std::mutex completions_mutex_;
  std::deque<Completion> completions_;
  std::uint64_t buffered_body_bytes_{0};  // I/O thread only
};

Transport::Transport(TransportOptions options, TransportHandlers handlers)
    : loop_(std::make_unique<Loop>(std::move(options), std::move(handlers))) {}
Transport::~Transport() = default;
Result<void> Transport::CheckTls() const { return loop_->CheckTls(); }
Result<int> Transport::Bind() { return loop_->Bind(); }
Result<void> Transport::Serve() { return loop_->Serve(); }
void Transport::Stop() { loop_->Stop(); }
bool Transport::is_running() const { return loop_->is_running(); }
int Transport::port() const { return loop_->port(); }
int Transport::in_flight() const { return loop_->in_flight(); }

}  // namespace selp::server::internal
