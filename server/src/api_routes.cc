#include "selp/server/api_routes.h"

#include <functional>
#include <utility>

#include <nlohmann/json.hpp>

#include "selp/common/json_request.h"
#include "selp/service/ltl_service.h"
#include "selp/service/translate_service.h"
#include "selp/sim/simulate_json.h"

namespace selp::server {
namespace {

using nlohmann::json;

// A service function: the request body and this request's deadline.
using JsonHandler =
    std::function<Result<json>(const json& body, const StopToken& stop)>;

Handler JsonRoute(std::chrono::milliseconds deadline, JsonHandler handler) {
  return [deadline, handler = std::move(handler)](
             const HttpRequest& request) -> Result<HttpResponse> {
    // The deadline starts before parsing: a huge body counts against it.
    const StopToken stop = StopToken::WithTimeout(deadline);
    Result<json> body = ParseJsonBody(request.body);
    if (!body) return Unexpected(body.error());
    Result<json> answer = handler(*body, stop);
    if (!answer) return Unexpected(answer.error());
    return JsonResponse(*answer);
  };
}

service::LtlLimits WithStop(service::LtlLimits limits, const StopToken& stop) {
  limits.budget.stop = stop;
  return limits;
}

}  // namespace

void AddApiRoutes(HttpServer& server, const ApiOptions& options,
                  std::shared_ptr<const service::BackendRegistry> backends) {
  // One automaton cache for all routes; the lambdas below keep it alive.
  auto cache =
      std::make_shared<automata::DfaCache>(options.automaton_cache_entries);
  server.metrics().AddCallback(
      "selp_automaton_cache_hits_total", "Automata served from the cache",
      "counter", [cache] { return static_cast<double>(cache->hits()); });
  server.metrics().AddCallback(
      "selp_automaton_cache_misses_total", "Automata built on a cache miss",
      "counter", [cache] { return static_cast<double>(cache->misses()); });
  service::PlanLimits limits = options.limits;
  limits.ltl.cache = cache.get();
  const auto post = [&](const char* path, JsonHandler handler) {
    server.Route("POST", path, JsonRoute(options.deadline, std::move(handler)));
  };
  Metrics* metrics = &server.metrics();
  // Model calls by backend, and backend failures by reason.
  const auto count_backend_calls = [metrics](const Result<json>& answer,
                                             double calls) {
    if (answer) {
      metrics->Add("selp_backend_calls_total", "Model backend calls",
                   {{"backend", answer->value("backend", "")}}, calls);
    } else if (answer.error().reason.starts_with("backend.") &&
               answer.error().reason != "backend.unknown") {
      metrics->Add("selp_backend_errors_total", "Model backend failures",
                   {{"reason", answer.error().reason}});
    }
  };
  post("/plan", [limits, backends, count_backend_calls](const json& body,
                                                        const StopToken& stop) {
    service::PlanLimits bounded = limits;
    bounded.ltl = WithStop(limits.ltl, stop);
    Result<json> answer = service::PlanJson(body, *backends, bounded, stop);
    count_backend_calls(
        answer, answer ? (*answer)["decoding"].value("model_calls", 0.0) : 0);
    return answer;
  });
  post("/check", [limits](const json& body, const StopToken& stop) {
    service::PlanLimits bounded = limits;
    bounded.ltl = WithStop(limits.ltl, stop);
    return service::CheckJson(body, bounded);
  });
  post("/simulate", [](const json& body, const StopToken&) {
    // Bounded by the body's max_sim_time_s (and its default), not the clock:
    // a simulation is deterministic and its cost is known up front.
    return sim::SimulateJson(body);
  });
  post("/equivalent", [limits](const json& body, const StopToken& stop) {
    return service::LtlEquivalent(body, WithStop(limits.ltl, stop));
  });
  post("/automaton", [limits](const json& body, const StopToken& stop) {
    return service::LtlAutomaton(body, WithStop(limits.ltl, stop));
  });
  post("/translate", [limits, backends, count_backend_calls](
                         const json& body, const StopToken& stop) {
    service::TranslateLimits bounded;
    bounded.ltl = WithStop(limits.ltl, stop);
    Result<json> answer = service::TranslateJson(body, bounded, &*backends);
    count_backend_calls(answer, answer ? answer->value("model_calls", 0.0) : 0);
    return answer;
  });
  post("/vote", [limits](const json& body, const StopToken& stop) {
    return service::LtlVote(body, WithStop(limits.ltl, stop));
  });
  server.Route("GET", "/backends",
               [backends](const HttpRequest&) -> Result<HttpResponse> {
                 json list = json::array();
                 for (const std::string& name : backends->names()) {
                   const auto backend = backends->Find(name);
                   const plan::Capabilities caps = (*backend)->capabilities();
                   const plan::BackendInfo info = (*backend)->info();
                   json entry = {{"name", name},
                                 {"kind", info.kind},
                                 {"score", caps.score},
                                 {"choose", caps.choose},
                                 {"sample", caps.sample}};
                   for (const auto& [key, value] : info.details) {
                     entry[key] = value;
                   }
                   list.push_back(std::move(entry));
                 }
                 return JsonResponse({{"backends", list}});
               });
}

}  // namespace selp::server
