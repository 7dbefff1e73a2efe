/// @file
/// Settings shared by the HTTP model backends (llama.cpp, OpenAI-compatible)
/// and the error reasons they return. No httplib types: only backends/src
/// sees httplib.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace selp::backends {

/// Error reasons of the HTTP backends (`selp::Error::reason`).
/// Connection refused, or 5xx/429 still failing after the retries:
/// kUnavailable.
inline constexpr std::string_view kReasonUnavailable = "backend.unavailable";
/// A read timeout, or the call's StopToken deadline passed: kDeadlineExceeded.
inline constexpr std::string_view kReasonTimeout = "backend.timeout";
/// The call's StopToken was cancelled: kCancelled.
inline constexpr std::string_view kReasonCancelled = "backend.cancelled";
/// Malformed JSON, a wrong shape, an answer outside the choices, an
/// oversized body: kUnavailable.
inline constexpr std::string_view kReasonBadResponse = "backend.bad_response";
/// The server refused the request with a 4xx other than 408/429 (bad
/// grammar, unsupported parameter, wrong API key): kUnavailable, not retried.
inline constexpr std::string_view kReasonRejected = "backend.rejected";
/// The server could not turn what the model wrote into an answer (llama.cpp:
/// HTTP 500 "... does not match the expected ... format", e.g. a lone byte of
/// a byte-fallback token): kUnavailable, not retried (the same seed writes
/// the same text). Sample turns it into an empty sample.
inline constexpr std::string_view kReasonBadOutput = "backend.bad_output";
/// The server lacks what a call needs (found by the capability probe):
/// kFailedPrecondition.
inline constexpr std::string_view kReasonUnsupported = "backend.unsupported";
/// Invalid backend options (base URL, missing API key variable):
/// kInvalidArgument, returned by the factories.
inline constexpr std::string_view kReasonConfig = "backend.config";

/// Transport settings of one HTTP backend.
struct HttpBackendOptions {
  /// Name reported by ModelBackend::name() (the config's backend name).
  std::string name;
  /// "http[s]://host[:port][/prefix]", e.g. "http://127.0.0.1:8080".
  /// https goes through OpenSSL with certificate verification.
  std::string base_url;
  /// Model name sent to OpenAI-compatible servers (llama.cpp ignores it).
  std::string model;
  std::chrono::milliseconds connect_timeout{std::chrono::seconds(5)};
  /// Longest wait for the next bytes of a response.
  std::chrono::milliseconds read_timeout{std::chrono::seconds(120)};
  /// Longest time one attempt may take in total (also bounded by the call's
  /// StopToken deadline).
  std::chrono::milliseconds request_timeout{std::chrono::seconds(600)};
  /// Retries after a refused connection, 5xx or 429 (not after a timeout).
  int max_retries{2};
  /// Backoff before retry k (0-based): initial_backoff * 2^k, at most
  /// max_backoff, never past the call's deadline; a 429/503 Retry-After in
  /// seconds is honoured up to max_backoff.
  std::chrono::milliseconds initial_backoff{std::chrono::milliseconds(200)};
  std::chrono::milliseconds max_backoff{std::chrono::seconds(5)};
  /// Most requests this backend has in flight at once; further calls wait
  /// (until their deadline).
  int max_concurrency{4};
  /// Name of the environment variable holding the API key (sent as
  /// `Authorization: Bearer <key>`, never logged). Empty: no key.
  std::string api_key_env;
  /// PEM CA bundle for https; empty: the system's default store.
  std::string ca_cert_file;
  /// Verify the server's certificate (https only).
  bool verify_tls{true};
  /// Largest accepted response body.
  std::size_t max_response_bytes{std::size_t{64} << 20};
  /// Stop strings for Sample (free text).
  std::vector<std::string> stop;
};

}  // namespace selp::backends
