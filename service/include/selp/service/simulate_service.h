/// @file
/// The /simulate request and response bodies, shared by the CLI (`selp
/// simulate --jsonl`) and the daemon; their schemas are
/// schemas/simulate.*.schema.json. Request: `{env, plan, render?: "svg",
/// trajectory?: bool, max_sim_time_s?}`, read strictly (unknown fields and
/// wrong types are errors located by JSON Pointer).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "selp/common/error.h"
#include "selp/sim/simulate.h"

namespace selp::service {

/// Parses a /simulate body, runs the simulation and returns the response:
/// `{success, failure_reason?, failure_detail?, failed_step?,
/// execution_steps, control_hz, physics_hz, sim_time_s, legs: [{to, steps}],
/// trajectory?, svg?}`.
[[nodiscard]] Result<nlohmann::json> SimulateJson(const nlohmann::json& body);

/// The response body of a result.
nlohmann::json SimulationResultToJson(const sim::SimulationResult& result,
                                      domain::DomainKind kind);

}  // namespace selp::service
