/// @file
/// selpd's `GET /openapi.json`: the OpenAPI 3.1 description of the HTTP API,
/// bundled at build time from schemas/ (cmake/SelpBundleOpenApi.cmake) so
/// that the served document is self-contained and matches the schema files
/// of the same build.
#pragma once

#include <string_view>

#include "selp/server/http_server.h"

namespace selp::server {

/// The bundled OpenAPI document as built into this binary (JSON text).
std::string_view OpenApiJson();

/// Registers `GET /openapi.json` (content type application/json) on
/// `server`. The document is parsed once here and served compactly.
/// @throws std::exception if the embedded document is not valid JSON (a
/// build defect).
void AddOpenApiRoute(HttpServer& server);

}  // namespace selp::server
