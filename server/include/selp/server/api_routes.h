/// @file
/// selpd's API routes: every entry of the endpoint table
/// (selp/service/endpoints.h) over HTTP, so selpd answers exactly what the
/// CLI's in-process mode answers. Each request gets a deadline (504 when it
/// passes) that long computations poll.
#pragma once

#include <memory>

#include "selp/server/http_server.h"
#include "selp/service/endpoints.h"

namespace selp::server {

/// The limits, deadline and automaton cache of the routes.
using ApiOptions = service::EndpointOptions;

/// Registers every route of service::EndpointTable() (POST /translate,
/// /plan, /check, /simulate, /equivalent, /automaton and /vote, and GET
/// /backends) on `server`, over one context sharing `backends`.
void AddApiRoutes(HttpServer& server, const ApiOptions& options,
                  std::shared_ptr<const service::BackendRegistry> backends);

}  // namespace selp::server
