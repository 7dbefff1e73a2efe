#include "http_transport.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <optional>
#include <thread>
#include <utility>

#include "selp/common/text.h"

namespace selp::backends::internal {
namespace {

using Clock = StopToken::Clock;
using std::chrono::milliseconds;

constexpr milliseconds kPollSlice{20};
constexpr std::size_t kMaxDetail = 300;

// Printable ASCII only, at most kMaxDetail characters: server text goes into
// error messages and logs.
std::string Sanitize(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= kMaxDetail) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : ' ';
  }
  return out;
}

// The human part of an error body: error.message, message or detail, else
// the start of the body.
std::string ServerMessage(const std::string& body) {
  const nlohmann::json parsed = nlohmann::json::parse(body, nullptr, false);
  if (parsed.is_object()) {
    if (const auto error = parsed.find("error"); error != parsed.end()) {
      if (error->is_string()) return Sanitize(error->get<std::string>());
      if (error->is_object()) {
        const auto message = error->find("message");
        if (message != error->end() && message->is_string()) {
          return Sanitize(message->get<std::string>());
        }
      }
    }
    for (const char* key : {"message", "detail"}) {
      const auto it = parsed.find(key);
      if (it != parsed.end() && it->is_string()) {
        return Sanitize(it->get<std::string>());
      }
    }
  }
  return Sanitize(body);
}

Error StopErrorFor(const StopToken& stop, const std::string& backend) {
  if (stop.cancelled()) {
    return Error{ErrorCode::kCancelled,
                 "model backend '" + backend + "': the call was cancelled",
                 std::string(kReasonCancelled),
                 {}};
  }
  return Error{ErrorCode::kDeadlineExceeded,
               "model backend '" + backend +
                   "': the call did not finish before its deadline",
               std::string(kReasonTimeout),
               {}};
}

// Sleeps `wait`, waking early on cancellation. False if `stop` stopped.
bool SleepFor(milliseconds wait, const StopToken& stop) {
  const auto until = Clock::now() + wait;
  while (true) {
    if (stop.ShouldStop()) return false;
    const auto now = Clock::now();
    if (now >= until) return true;
    std::this_thread::sleep_for(
        std::min<Clock::duration>(until - now, kPollSlice));
  }
}

std::optional<milliseconds> RetryAfter(const std::string& value) {
  long seconds = 0;
  const char* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, seconds);
  if (ec != std::errc() || ptr != end || seconds < 0) return std::nullopt;
  return milliseconds(std::min<long>(seconds, 3600) * 1000);
}

// The outcome of one attempt.
struct Attempt {
  std::optional<nlohmann::json> value;
  std::optional<Error> error;
  bool retryable{false};
  std::optional<milliseconds> retry_after;
};

Attempt Fail(ErrorCode code, std::string_view reason, std::string message,
             bool retryable) {
  Attempt attempt;
  attempt.error = Error{code, std::move(message), std::string(reason), {}};
  attempt.retryable = retryable;
  return attempt;
}

}  // namespace

bool Semaphore::Acquire(const StopToken& stop) {
  std::unique_lock lock(mutex_);
  while (count_ <= 0) {
    if (stop.ShouldStop()) return false;
    auto until = Clock::now() + kPollSlice;
    if (const auto deadline = stop.deadline(); deadline && *deadline < until) {
      until = *deadline;
    }
    cv_.wait_until(lock, until);
  }
  --count_;
  return true;
}

void Semaphore::Release() {
  {
    std::lock_guard lock(mutex_);
    ++count_;
  }
  cv_.notify_one();
}

tl::unexpected<Error> BadResponse(const std::string& backend,
                                  const std::string& what) {
  return MakeError(ErrorCode::kUnavailable, std::string(kReasonBadResponse),
                   "model backend '" + backend + "': " + what);
}

Result<std::unique_ptr<HttpTransport>> HttpTransport::Create(
    const HttpBackendOptions& options) {
  const auto config_error = [&](const std::string& what) {
    return MakeError(ErrorCode::kInvalidArgument, std::string(kReasonConfig),
                     "model backend '" + options.name + "': " + what);
  };
  const std::string_view url = options.base_url;
  const std::size_t colon_slashes = url.find("://");
  if (colon_slashes == std::string_view::npos) {
    return config_error("base_url must be http[s]://host[:port][/prefix]");
  }
  const std::string scheme = ToLowerAscii(url.substr(0, colon_slashes));
  if (scheme != "http" && scheme != "https") {
    return config_error("base_url must use http or https");
  }
  const std::string_view rest = url.substr(colon_slashes + 3);
  const std::size_t slash = rest.find('/');
  const std::string_view authority = rest.substr(0, slash);
  std::string_view prefix =
      slash == std::string_view::npos ? std::string_view() : rest.substr(slash);
  while (!prefix.empty() && prefix.back() == '/') prefix.remove_suffix(1);
  if (authority.empty() ||
      authority.find_first_of("@ \t\r\n?#") != std::string_view::npos ||
      prefix.find_first_of(" \t\r\n?#") != std::string_view::npos) {
    return config_error("base_url has an invalid host or path");
  }
  if (const std::size_t colon = authority.rfind(':');
      colon != std::string_view::npos &&
      authority.find(']', colon) == std::string_view::npos) {
    const std::string_view port_text = authority.substr(colon + 1);
    int port = 0;
    const auto [end, ec] = std::from_chars(
        port_text.data(), port_text.data() + port_text.size(), port);
    if (ec != std::errc() || end != port_text.data() + port_text.size() ||
        port < 1 || port > 65535 || colon == 0) {
      return config_error("base_url has an invalid port");
    }
  }
  if (options.max_concurrency < 1 || options.max_retries < 0) {
    return config_error("max_concurrency must be >= 1, max_retries >= 0");
  }
  std::string api_key;
  if (!options.api_key_env.empty()) {
    const char* value = std::getenv(options.api_key_env.c_str());
    if (value == nullptr || *value == '\0') {
      return config_error("environment variable " + options.api_key_env +
                          " (the API key) is not set");
    }
    api_key = value;
  }
  Url parsed{scheme + "://" + std::string(authority), std::string(prefix)};
  return std::unique_ptr<HttpTransport>(
      new HttpTransport(options, std::move(parsed), std::move(api_key)));
}

HttpTransport::HttpTransport(HttpBackendOptions options, Url url,
                             std::string api_key)
    : options_(std::move(options)),
      url_(std::move(url)),
      api_key_(std::move(api_key)),
      in_flight_(options_.max_concurrency) {}

HttpTransport::~HttpTransport() = default;

Result<nlohmann::json> HttpTransport::PostJson(std::string_view path,
                                               const nlohmann::json& body,
                                               const StopToken& stop) {
  const std::string text = DumpJson(body);
  return Call("POST", path, &text, stop, options_.max_retries);
}

Result<nlohmann::json> HttpTransport::GetJson(std::string_view path,
                                              const StopToken& stop,
                                              bool retry) {
  return Call("GET", path, nullptr, stop, retry ? options_.max_retries : 0);
}

Result<nlohmann::json> HttpTransport::Call(const char* method,
                                           std::string_view path,
                                           const std::string* body,
                                           const StopToken& stop,
                                           int max_retries) {
  const std::string& backend = options_.name;
  const std::string where =
      std::string(method) + " " + url_.prefix + std::string(path);
  for (int attempt_index = 0;; ++attempt_index) {
    if (stop.ShouldStop()) return Unexpected(StopErrorFor(stop, backend));
    if (!in_flight_.Acquire(stop)) {
      return Unexpected(StopErrorFor(stop, backend));
    }
    Attempt attempt = [&] {
      // Timeouts of this attempt, bounded by the call's deadline.
      const auto start = Clock::now();
      Clock::duration budget = options_.request_timeout;
      if (const auto deadline = stop.deadline()) {
        budget = std::min<Clock::duration>(budget, *deadline - start);
      }
      const auto attempt_end = start + budget;
      const auto bounded = [&](milliseconds limit) {
        return std::max<std::chrono::microseconds>(
            std::chrono::duration_cast<std::chrono::microseconds>(
                std::min<Clock::duration>(limit, budget)),
            std::chrono::microseconds(1000));
      };
      const auto read_timeout = bounded(options_.read_timeout);

      httplib::Client client(url_.scheme_host_port);
      client.set_connection_timeout(bounded(options_.connect_timeout));
      client.set_read_timeout(read_timeout);
      client.set_write_timeout(read_timeout);
      client.set_keep_alive(false);
      client.set_follow_location(false);
#ifdef CPPHTTPLIB_OPENSSL_SUPPORT
      client.enable_server_certificate_verification(options_.verify_tls);
      if (!options_.ca_cert_file.empty()) {
        client.set_ca_cert_path(options_.ca_cert_file);
      }
#endif
      if (!api_key_.empty()) client.set_bearer_token_auth(api_key_.c_str());

      httplib::Request request;
      request.method = method;
      request.path = url_.prefix + std::string(path);
      request.headers.emplace("Accept", "application/json");
      request.headers.emplace("User-Agent", "selp-backends/0.1.0");
      if (body != nullptr) {
        request.headers.emplace("Content-Type", "application/json");
        request.body = *body;
      }
      std::string received;
      bool too_big = false;
      bool overtime = false;
      request.content_receiver = [&](const char* data, std::size_t size,
                                     std::uint64_t, std::uint64_t) {
        if (received.size() + size > options_.max_response_bytes) {
          too_big = true;
          return false;
        }
        if (Clock::now() > attempt_end || stop.cancelled()) {
          overtime = true;
          return false;
        }
        received.append(data, size);
        return true;
      };
      const httplib::Result result = client.send(request);
      if (!result) {
        const httplib::Error error = result.error();
        if (too_big) {
          return Fail(ErrorCode::kUnavailable, kReasonBadResponse,
                      "model backend '" + backend + "': the response to " +
                          where + " is larger than " +
                          std::to_string(options_.max_response_bytes) +
                          " bytes",
                      false);
        }
        const bool timed_out =
            overtime || stop.ShouldStop() ||
            (error == httplib::Error::Read &&
             Clock::now() - start + milliseconds(50) >= read_timeout);
        if (timed_out) {
          if (stop.cancelled()) {
            Attempt cancelled;
            cancelled.error = StopErrorFor(stop, backend);
            return cancelled;
          }
          return Fail(
              ErrorCode::kDeadlineExceeded, kReasonTimeout,
              "model backend '" + backend + "': " + where + " timed out",
              false);
        }
        const bool retryable = error != httplib::Error::SSLServerVerification &&
                               error != httplib::Error::SSLLoadingCerts;
        return Fail(ErrorCode::kUnavailable, kReasonUnavailable,
                    "model backend '" + backend + "': " + where +
                        " failed: " + httplib::to_string(error),
                    retryable);
      }
      const int status = result->status;
      if (status >= 200 && status < 300) {
        nlohmann::json parsed = nlohmann::json::parse(received, nullptr, false);
        if (parsed.is_discarded() || !parsed.is_object()) {
          return Fail(ErrorCode::kUnavailable, kReasonBadResponse,
                      "model backend '" + backend + "': " + where +
                          " answered something other than a JSON object",
                      false);
        }
        Attempt ok;
        ok.value = std::move(parsed);
        return ok;
      }
      const std::string message = ServerMessage(received);
      const std::string detail = "model backend '" + backend + "': " + where +
                                 " answered HTTP " + std::to_string(status) +
                                 ": " + message;
      if (status == 500 &&
          message.find("does not match the expected") != std::string::npos) {
        return Fail(ErrorCode::kUnavailable, kReasonBadOutput, detail, false);
      }
      if (status == 408 || status == 429 || (status >= 500 && status != 501)) {
        Attempt retry = Fail(ErrorCode::kUnavailable, kReasonUnavailable,
                             detail, status < 600);
        if (status == 429 || status == 503) {
          retry.retry_after =
              RetryAfter(result->get_header_value("Retry-After"));
        }
        return retry;
      }
      if (status >= 400) {
        return Fail(ErrorCode::kUnavailable, kReasonRejected, detail, false);
      }
      return Fail(ErrorCode::kUnavailable, kReasonBadResponse, detail, false);
    }();
    in_flight_.Release();

    if (attempt.value) return std::move(*attempt.value);
    if (!attempt.retryable || attempt_index >= max_retries) {
      return Unexpected(std::move(*attempt.error));
    }
    // Exponential backoff, never past the deadline.
    milliseconds wait = options_.initial_backoff;
    for (int i = 0; i < attempt_index && wait < options_.max_backoff; ++i) {
      wait *= 2;
    }
    if (attempt.retry_after) wait = std::max(wait, *attempt.retry_after);
    wait = std::min(wait, options_.max_backoff);
    if (const auto deadline = stop.deadline();
        deadline && Clock::now() + wait >= *deadline) {
      Error error = std::move(*attempt.error);
      error.message += " (no time left to retry)";
      return Unexpected(std::move(error));
    }
    if (!SleepFor(wait, stop)) return Unexpected(StopErrorFor(stop, backend));
  }
}

}  // namespace selp::backends::internal
