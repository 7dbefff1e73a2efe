#include "selp/server/api_routes.h"

#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "selp/common/json_request.h"

namespace selp::server {
namespace {

using nlohmann::json;

// One table entry over HTTP; the context is shared by all routes.
Handler TableRoute(std::shared_ptr<const service::EndpointContext> context,
                   const service::Endpoint& endpoint, Metrics* metrics) {
  return [context = std::move(context), &endpoint,
          metrics](const HttpRequest& request) -> Result<HttpResponse> {
    // The deadline starts before parsing: a huge body counts against it.
    // The request's own token stops it early if the client goes away.
    const StopToken stop =
        request.stop.Tightened(StopToken::Clock::now() + context->deadline());
    json body;
    if (endpoint.has_body()) {
      Result<json> parsed = ParseJsonBody(request.body, 64, stop);
      if (!parsed) return Unexpected(parsed.error());
      body = std::move(*parsed);
    }
    Result<json> answer = endpoint.handler(*context, body, stop);
    if (endpoint.model_calls != nullptr) {
      // Model calls by backend, and backend failures by reason.
      if (answer) {
        metrics->Add("selp_backend_calls_total", "Model backend calls",
                     {{"backend", answer->value("backend", "")}},
                     endpoint.model_calls(*answer));
      } else if (answer.error().reason.starts_with("backend.") &&
                 answer.error().reason != "backend.unknown") {
        metrics->Add("selp_backend_errors_total", "Model backend failures",
                     {{"reason", answer.error().reason}});
      }
    }
    if (!answer) return Unexpected(answer.error());
    return JsonResponse(*answer);
  };
}

}  // namespace

void AddApiRoutes(HttpServer& server, const ApiOptions& options,
                  std::shared_ptr<const service::BackendRegistry> backends) {
  auto context = std::make_shared<const service::EndpointContext>(
      options, std::move(backends));
  // One automaton cache for all routes; the callbacks keep it alive.
  server.metrics().AddCallback(
      "selp_automaton_cache_hits_total", "Automata served from the cache",
      "counter",
      [context] { return static_cast<double>(context->cache().hits()); });
  server.metrics().AddCallback(
      "selp_automaton_cache_misses_total", "Automata built on a cache miss",
      "counter",
      [context] { return static_cast<double>(context->cache().misses()); });
  server.metrics().AddCallback(
      "selp_automaton_cache_bytes", "Bytes held by cached automata", "gauge",
      [context] { return static_cast<double>(context->cache().bytes()); });
  for (const service::Endpoint& endpoint : service::EndpointTable()) {
    server.Route(std::string(endpoint.method), std::string(endpoint.path),
                 TableRoute(context, endpoint, &server.metrics()));
  }
}

}  // namespace selp::server
