#include "selp/service/simulate_service.h"

#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "selp/common/json_request.h"
#include "selp/sim/runner.h"

namespace selp::service {

using sim::LegResult;
using sim::Simulate;
using sim::SimulationOptions;
using sim::SimulationResult;
using sim::TrajectorySample;

namespace {

using nlohmann::json;

// Trajectory numbers are rounded to micro-units: plenty for plots, and the
// output stays compact. Rounding is deterministic.
double Round6(double x) { return std::round(x * 1e6) / 1e6; }

json Vec(const domain::Vec3& v) {
  return json::array({Round6(v[0]), Round6(v[1]), Round6(v[2])});
}

}  // namespace

json SimulationResultToJson(const SimulationResult& result,
                            domain::DomainKind kind) {
  // The domain's runner writes its own sample members.
  const sim::SimRunner* runner = sim::FindSimRunner(kind.name());
  json out = json::object();
  out["success"] = result.success;
  if (!result.success) {
    out["failure_reason"] = result.failure_reason;
    out["failure_detail"] = result.failure_detail;
    if (result.failed_step >= 0) out["failed_step"] = result.failed_step;
  }
  out["execution_steps"] = result.execution_steps;
  out["control_hz"] = result.control_hz;
  out["physics_hz"] = result.physics_hz;
  out["sim_time_s"] = result.sim_time_s;
  json legs = json::array();
  for (const LegResult& leg : result.legs) {
    json entry = {{"to", leg.to}, {"steps", leg.steps}};
    if (!leg.phases.empty()) entry["phases"] = leg.phases;
    legs.push_back(std::move(entry));
  }
  out["legs"] = std::move(legs);
  if (!result.trajectory.empty()) {
    json samples = json::array();
    for (const TrajectorySample& s : result.trajectory) {
      json sample = {{"t", Round6(s.t)}, {"position", Vec(s.position)}};
      if (runner != nullptr) runner->SampleToJson(s, sample);
      samples.push_back(std::move(sample));
    }
    out["trajectory"] = std::move(samples);
  }
  if (!result.svg.empty()) out["svg"] = result.svg;
  return out;
}

Result<json> SimulateJson(const json& body) {
  ObjectReader reader(body, "");
  const json* env_value = reader.Raw("env", true);
  auto plan = reader.StringArray("plan", true);
  auto render = reader.String("render", false);
  auto trajectory = reader.Bool("trajectory");
  auto budget = reader.Number("max_sim_time_s", 1e-3, sim::kMaxSimTimeLimit);
  if (render && *render != "svg") reader.Fail("render", "must be \"svg\"");
  auto finished = reader.Finish();
  std::optional<Result<domain::Environment>> env;
  if (env_value != nullptr) env = domain::ParseEnvironment(*env_value, "/env");
  if (!finished || (env && !*env)) {
    if (finished) return Unexpected(env->error());  // environment only
    if (!env || *env) return Unexpected(finished.error());
    Error error = finished.error();  // both: one error with every violation
    for (const Violation& v : env->error().violations) {
      error.violations.push_back(v);
    }
    error.message += "; " + env->error().message;
    return Unexpected(std::move(error));
  }
  SimulationOptions options;
  options.render_svg = render.has_value();
  options.trajectory = trajectory.value_or(false);
  if (budget) options.max_sim_time_s = *budget;
  auto result = Simulate(**env, *plan, options);
  if (!result) return Unexpected(result.error());
  return SimulationResultToJson(*result, (*env)->kind);
}

}  // namespace selp::service
