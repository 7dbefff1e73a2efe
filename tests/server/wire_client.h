// A minimal raw-socket HTTP/1.1 client for the server tests, so that they
// see exactly what goes over the wire and do not need httplib. Every
// network wait is bounded.
#pragma once

#include <poll.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>

namespace selp::server::wire {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

struct WireResponse {
  int status{0};
  std::multimap<std::string, std::string> headers;  // names lower-cased
  std::string body;

  std::string Header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
  bool HasHeader(const std::string& name) const {
    return headers.contains(name);
  }
  Json BodyJson() const { return Json::parse(body, nullptr, false); }
};

inline std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(c));
  return text;
}

// Parses one response from the front of `buffer`, removing it; nullopt if
// it is incomplete. A response to HEAD has no body whatever its headers say.
inline std::optional<WireResponse> ParseResponse(std::string& buffer,
                                                 bool head) {
  const std::size_t end_of_headers = buffer.find("\r\n\r\n");
  if (end_of_headers == std::string::npos) return std::nullopt;
  WireResponse response;
  std::size_t line_start = buffer.find("\r\n");
  const std::string status_line = buffer.substr(0, line_start);
  // "HTTP/1.1 200 OK"
  const std::size_t space = status_line.find(' ');
  if (space == std::string::npos) throw std::runtime_error(status_line);
  response.status = std::stoi(status_line.substr(space + 1, 3));
  line_start += 2;
  while (line_start < end_of_headers) {
    const std::size_t line_end = buffer.find("\r\n", line_start);
    const std::string line = buffer.substr(line_start, line_end - line_start);
    const std::size_t colon = line.find(':');
    std::string value = line.substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.erase(0, 1);
    response.headers.emplace(Lower(line.substr(0, colon)), value);
    line_start = line_end + 2;
  }
  const std::size_t body_start = end_of_headers + 4;
  const std::string length = response.Header("content-length");
  const std::size_t body_length =
      head || length.empty() ? 0 : std::stoul(length);
  if (buffer.size() < body_start + body_length) return std::nullopt;
  response.body = buffer.substr(body_start, body_length);
  buffer.erase(0, body_start + body_length);
  return response;
}

// One client connection to 127.0.0.1:port; every read is bounded.
class Connection {
 public:
  explicit Connection(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ =
        fd_ >= 0 && ::connect(fd_, reinterpret_cast<sockaddr*>(&address),
                              sizeof address) == 0;
  }
  ~Connection() {
    if (fd_ >= 0) ::close(fd_);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  bool connected() const { return connected_; }

  void Send(const std::string& data) {
    std::size_t sent = 0;
    while (connected_ && sent < data.size()) {
      const ssize_t n =
          ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return;
      sent += static_cast<std::size_t>(n);
    }
  }

  std::optional<WireResponse> Read(bool head = false,
                                   std::chrono::milliseconds timeout = 10s) {
    const auto deadline = Clock::now() + timeout;
    char chunk[65536];
    while (connected_) {
      if (std::optional<WireResponse> parsed = ParseResponse(buffer_, head)) {
        return parsed;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - Clock::now());
      if (left.count() <= 0) break;
      pollfd pfd{fd_, POLLIN, 0};
      if (::poll(&pfd, 1, static_cast<int>(left.count())) <= 0) break;
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) break;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
    return std::nullopt;
  }

 private:
  int fd_;
  bool connected_{false};
  std::string buffer_;
};

// Sends one request on a new connection and reads its response.
inline std::optional<WireResponse> TryRequest(
    int port, const std::string& request, bool head = false,
    std::chrono::milliseconds timeout = 10s) {
  Connection connection(port);
  if (!connection.connected()) return std::nullopt;
  connection.Send(request);
  return connection.Read(head, timeout);
}

inline WireResponse Request(int port, const std::string& request,
                            bool head = false) {
  std::optional<WireResponse> response = TryRequest(port, request, head);
  if (!response) {
    ADD_FAILURE() << "no response to:\n" << request;
    return {};
  }
  return *response;
}

inline std::string Get(const std::string& path, const std::string& extra = "") {
  return "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra +
         "Connection: close\r\n\r\n";
}

inline std::string WithBody(const std::string& method, const std::string& path,
                            const std::string& body, bool keep_alive = false) {
  return method + " " + path +
         " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
         "Content-Length: " +
         std::to_string(body.size()) + "\r\n" +
         (keep_alive ? "" : "Connection: close\r\n") + "\r\n" + body;
}

// The problem+json shape every non-2xx response must have.
inline void ExpectProblem(const WireResponse& response, int status,
                          const std::string& reason) {
  EXPECT_EQ(response.status, status);
  EXPECT_EQ(response.Header("content-type"), "application/problem+json");
  const Json body = response.BodyJson();
  ASSERT_TRUE(body.is_object()) << response.body;
  EXPECT_EQ(body.value("status", 0), status);
  EXPECT_TRUE(body["type"].is_string());
  EXPECT_TRUE(body["title"].is_string());
  EXPECT_FALSE(body.value("title", "").empty());
  EXPECT_TRUE(body["detail"].is_string());
  EXPECT_TRUE(body["errors"].is_array());
  EXPECT_TRUE(body["code"].is_string());
  EXPECT_EQ(body.value("reason", ""), reason);
  const std::string id = response.Header("x-request-id");
  EXPECT_FALSE(id.empty());
  EXPECT_EQ(body.value("request_id", ""), id);
  EXPECT_EQ(body.value("instance", ""), "urn:selp:request:" + id);
}

}  // namespace selp::server::wire
