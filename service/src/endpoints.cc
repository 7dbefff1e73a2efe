#include "selp/service/endpoints.h"

#include <array>
#include <string>
#include <utility>

#include "selp/service/ltl_service.h"
#include "selp/service/plan_service.h"
#include "selp/service/simulate_service.h"
#include "selp/service/translate_service.h"

namespace selp::service {
namespace {

using nlohmann::json;

Result<json> PlanRoute(const EndpointContext& context, const json& body,
                       const StopToken& stop) {
  return PlanJson(body, context.backends(), context.Limits(stop), stop);
}

Result<json> CheckRoute(const EndpointContext& context, const json& body,
                        const StopToken& stop) {
  return CheckJson(body, context.Limits(stop));
}

Result<json> SimulateRoute(const EndpointContext&, const json& body,
                           const StopToken&) {
  // Bounded by the body's max_sim_time_s (and its default), not the clock:
  // a simulation is deterministic and its cost is known up front.
  return SimulateJson(body);
}

Result<json> EquivalentRoute(const EndpointContext& context, const json& body,
                             const StopToken& stop) {
  return LtlEquivalent(body, context.Limits(stop).ltl);
}

Result<json> AutomatonRoute(const EndpointContext& context, const json& body,
                            const StopToken& stop) {
  return LtlAutomaton(body, context.Limits(stop).ltl);
}

Result<json> TranslateRoute(const EndpointContext& context, const json& body,
                            const StopToken& stop) {
  TranslateLimits limits;
  limits.ltl = context.Limits(stop).ltl;
  return TranslateJson(body, limits, &context.backends());
}

Result<json> VoteRoute(const EndpointContext& context, const json& body,
                       const StopToken& stop) {
  return LtlVote(body, context.Limits(stop).ltl);
}

Result<json> BackendsRoute(const EndpointContext& context, const json&,
                           const StopToken&) {
  const BackendRegistry& backends = context.backends();
  json list = json::array();
  for (const std::string& name : backends.names()) {
    const auto backend = backends.Find(name);
    const plan::Capabilities caps = (*backend)->capabilities();
    const plan::BackendInfo info = (*backend)->info();
    json entry = {{"name", name},
                  {"kind", info.kind},
                  {"score", caps.score},
                  {"choose", caps.choose},
                  {"sample", caps.sample}};
    for (const auto& [key, value] : info.details) entry[key] = value;
    list.push_back(std::move(entry));
  }
  return json{{"backends", std::move(list)}};
}

double PlanModelCalls(const json& answer) {
  return answer["decoding"].value("model_calls", 0.0);
}

double TranslateModelCalls(const json& answer) {
  return answer.value("model_calls", 0.0);
}

constexpr std::array kTable{
    Endpoint{"POST", "/plan", &PlanRoute, &PlanModelCalls},
    Endpoint{"POST", "/check", &CheckRoute},
    Endpoint{"POST", "/simulate", &SimulateRoute},
    Endpoint{"POST", "/equivalent", &EquivalentRoute},
    Endpoint{"POST", "/automaton", &AutomatonRoute},
    Endpoint{"POST", "/translate", &TranslateRoute, &TranslateModelCalls},
    Endpoint{"POST", "/vote", &VoteRoute},
    Endpoint{"GET", "/backends", &BackendsRoute},
};

}  // namespace

EndpointContext::EndpointContext(
    const EndpointOptions& options,
    std::shared_ptr<const BackendRegistry> backends)
    : options_(options),
      backends_(std::move(backends)),
      cache_(std::make_unique<automata::DfaCache>(
          options.automaton_cache_entries, options.automaton_cache_bytes)) {
  options_.limits.ltl.cache = cache_.get();
}

PlanLimits EndpointContext::Limits(const StopToken& stop) const {
  PlanLimits limits = options_.limits;
  limits.ltl.budget.stop = stop;
  return limits;
}

std::span<const Endpoint> EndpointTable() { return kTable; }

const Endpoint* FindEndpoint(std::string_view method, std::string_view path) {
  for (const Endpoint& endpoint : kTable) {
    if (endpoint.method == method && endpoint.path == path) return &endpoint;
  }
  return nullptr;
}

Result<json> CallEndpoint(const EndpointContext& context,
                          const Endpoint& endpoint, const json& body,
                          const StopToken& stop) {
  return endpoint.handler(
      context, body,
      stop.Tightened(StopToken::Clock::now() + context.deadline()));
}

}  // namespace selp::service
