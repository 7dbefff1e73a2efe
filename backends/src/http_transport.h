/// @file
/// JSON over HTTP for the model backends: timeouts bounded by the call's
/// StopToken, retries with exponential backoff, a per-backend concurrency
/// limit and the error mapping of http_options.h. Private to backends/; the
/// httplib types stay in http_transport.cc.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "selp/backends/http_options.h"
#include "selp/common/error.h"
#include "selp/common/stop_token.h"

namespace selp::backends::internal {

/// A counting semaphore whose Acquire gives up at a StopToken's deadline or
/// cancellation.
class Semaphore {
 public:
  explicit Semaphore(int count) : count_(count) {}
  /// False if `stop` stopped before a unit was free.
  [[nodiscard]] bool Acquire(const StopToken& stop);
  void Release();

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  int count_;
};

/// The shape errors of the backends: kUnavailable "backend.bad_response".
tl::unexpected<Error> BadResponse(const std::string& backend,
                                  const std::string& what);

class HttpTransport {
 public:
  /// Validates the base URL and reads the API key from its variable.
  static Result<std::unique_ptr<HttpTransport>> Create(
      const HttpBackendOptions& options);
  ~HttpTransport();

  /// POSTs `body` to prefix+path and parses the JSON reply (an object).
  [[nodiscard]] Result<nlohmann::json> PostJson(std::string_view path,
                                                const nlohmann::json& body,
                                                const StopToken& stop);
  /// GETs prefix+path; `retry` false makes one attempt only.
  [[nodiscard]] Result<nlohmann::json> GetJson(std::string_view path,
                                               const StopToken& stop,
                                               bool retry);

  [[nodiscard]] const std::string& name() const { return options_.name; }

 private:
  struct Url {
    std::string scheme_host_port;
    std::string prefix;
  };
  HttpTransport(HttpBackendOptions options, Url url, std::string api_key);
  Result<nlohmann::json> Call(const char* method, std::string_view path,
                              const std::string* body, const StopToken& stop,
                              int max_retries);

  HttpBackendOptions options_;
  Url url_;
  std::string api_key_;  // never logged
  Semaphore in_flight_;
};

}  // namespace selp::backends::internal
