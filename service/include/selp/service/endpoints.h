/// @file
/// The one endpoint table of the HTTP API: each route's method, path and
/// JSON handler, over one context holding what the handlers share (limits,
/// the automaton cache, the model backends and the per-request deadline).
/// selpd (server/src/api_routes.cc), the CLI's in-process mode and `selp
/// eval`'s in-process endpoints all register from this table, so a route is
/// one entry here plus its schemas (schemas/).
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

#include "selp/automata/dfa_cache.h"
#include "selp/common/error.h"
#include "selp/common/stop_token.h"
#include "selp/service/backend_registry.h"
#include "selp/service/plan_service.h"

namespace selp::service {

/// How the endpoints are bounded; the same defaults in every process (selpd
/// overrides them from its configuration, server/CONFIG.md).
struct EndpointOptions {
  PlanLimits limits{};
  /// Wall-clock budget of one request's computation (parsing included when
  /// the body arrives as text).
  std::chrono::milliseconds deadline{std::chrono::seconds(30)};
  /// Entries of the shared automaton cache (0: no cache).
  std::size_t automaton_cache_entries{1024};
  /// Bytes the cached automata may hold (least recently used evicted).
  std::size_t automaton_cache_bytes{std::size_t{256} << 20};
};

/// What every handler of one process shares.
/// Thread safety: read-only after construction but for the cache, which is
/// thread-safe; handlers may run concurrently.
class EndpointContext {
 public:
  EndpointContext(const EndpointOptions& options,
                  std::shared_ptr<const BackendRegistry> backends);

  [[nodiscard]] const EndpointOptions& options() const { return options_; }
  [[nodiscard]] const BackendRegistry& backends() const { return *backends_; }
  [[nodiscard]] const automata::DfaCache& cache() const { return *cache_; }
  [[nodiscard]] std::chrono::milliseconds deadline() const {
    return options_.deadline;
  }
  /// The limits with the shared cache, stopped by `stop`.
  [[nodiscard]] PlanLimits Limits(const StopToken& stop) const;

 private:
  EndpointOptions options_;
  std::shared_ptr<const BackendRegistry> backends_;
  std::unique_ptr<automata::DfaCache> cache_;
};

/// One route. `handler` computes the answer of a body (null for a route
/// without a body); `stop` carries the request's deadline.
struct Endpoint {
  std::string_view method;  // "POST" or "GET"
  std::string_view path;    // "/plan", ...
  Result<nlohmann::json> (*handler)(const EndpointContext& context,
                                    const nlohmann::json& body,
                                    const StopToken& stop);
  /// The model calls an answer made, for selpd's backend metrics (null: the
  /// route calls no model).
  double (*model_calls)(const nlohmann::json& answer){nullptr};

  [[nodiscard]] bool has_body() const { return method == "POST"; }
};

/// Every JSON route of the API, in the order of schemas/openapi.json:
/// POST /plan, /check, /simulate, /equivalent, /automaton, /translate,
/// /vote and GET /backends. (/healthz, /readyz, /metrics, /openapi.json and
/// the console are selpd's own.)
[[nodiscard]] std::span<const Endpoint> EndpointTable();

/// The route `method path`, or null.
[[nodiscard]] const Endpoint* FindEndpoint(std::string_view method,
                                           std::string_view path);

/// Runs `endpoint` in-process on `body` under the context's deadline (and
/// `stop`): what selpd answers, without the transport.
[[nodiscard]] Result<nlohmann::json> CallEndpoint(
    const EndpointContext& context, const Endpoint& endpoint,
    const nlohmann::json& body, const StopToken& stop = {});

}  // namespace selp::service
