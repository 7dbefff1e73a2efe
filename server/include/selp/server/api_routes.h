/// @file
/// selpd's API routes: the JSON endpoints of schemas/ over the service
/// functions the CLI's --jsonl modes use, so both take and return the same
/// bodies. Each request gets a deadline (504 when it passes) that long
/// computations poll.
#pragma once

#include <chrono>
#include <memory>

#include "selp/server/http_server.h"
#include "selp/service/plan_service.h"

namespace selp::server {

struct ApiOptions {
  service::PlanLimits limits{};
  /// Wall-clock budget of one request's computation.
  std::chrono::milliseconds deadline{std::chrono::seconds(30)};
  /// Entries of the shared automaton cache (0: no cache).
  std::size_t automaton_cache_entries{1024};
};

/// Registers POST /translate, /plan, /check, /simulate, /equivalent,
/// /automaton and /vote, and GET /backends, on `server`; the routes share
/// `backends`.
void AddApiRoutes(HttpServer& server, const ApiOptions& options,
                  std::shared_ptr<const service::BackendRegistry> backends);

}  // namespace selp::server
