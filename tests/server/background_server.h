// Serves an in-process HttpServer on a background thread for a test: binds
// (a free port when the options say 0), waits at most 10 s for it to run,
// and stops and joins it when destroyed.
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include "selp/server/http_server.h"

namespace selp::server::testing {

class BackgroundServer {
 public:
  explicit BackgroundServer(HttpServer& server) : server_(server) {
    const Result<int> port = server_.Bind();
    if (!port) return;
    port_ = *port;
    thread_ = std::thread([this] { served_ok_ = server_.Serve().has_value(); });
    const auto give_up =
        std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!server_.is_running() &&
           std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  ~BackgroundServer() { Stop(); }
  BackgroundServer(const BackgroundServer&) = delete;
  BackgroundServer& operator=(const BackgroundServer&) = delete;

  void Stop() {
    server_.Stop();
    if (thread_.joinable()) thread_.join();
  }
  /// Bound and accepting connections.
  [[nodiscard]] bool started() const {
    return port_ > 0 && server_.is_running();
  }
  [[nodiscard]] int port() const { return port_; }
  /// Serve() returned without an error (after Stop()).
  [[nodiscard]] bool served_ok() const { return served_ok_; }

 private:
  HttpServer& server_;
  int port_{0};
  std::thread thread_;
  std::atomic<bool> served_ok_{false};
};

}  // namespace selp::server::testing
