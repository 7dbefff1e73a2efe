#include "selp/server/openapi.h"

#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "selp/common/check.h"

#include "openapi_document.h"

namespace selp::server {

std::string_view OpenApiJson() { return internal::OpenApiDocument(); }

void AddOpenApiRoute(HttpServer& server) {
  const nlohmann::json document =
      nlohmann::json::parse(OpenApiJson(), nullptr, /*allow_exceptions=*/false);
  SELP_THROW_UNLESS(document.is_object() && document.contains("openapi"),
                    "the bundled OpenAPI document");
  HttpResponse response = JsonResponse(document);
  server.Route("GET", "/openapi.json",
               [response = std::move(response)](const HttpRequest&)
                   -> Result<HttpResponse> { return response; });
}

}  // namespace selp::server
