/// @file
/// Running an evaluation: for each dataset row (of this shard), translate
/// the task and its constraints (`--from text`) or take the ground-truth
/// formulas (`--from formula`), plan with every variant, check the plan
/// against the ground truth and simulate it. All work goes through
/// JSON endpoints with the HTTP API's bodies (/translate, /equivalent,
/// /plan, /check, /simulate), in-process or remote; a pool of workers runs
/// tasks concurrently, each worker with endpoints of its own. Results are
/// JSON task rows (docs/eval.md), independent of the worker count.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/eval/dataset.h"

namespace selp::eval {

/// One endpoint: a request body in, a response body (or the problem) out.
using Endpoint = std::function<Result<nlohmann::json>(const nlohmann::json&)>;

/// The endpoints one worker uses (one HTTP client each when remote).
struct Endpoints {
  Endpoint translate;
  Endpoint equivalent;
  Endpoint plan;
  Endpoint check;
  Endpoint simulate;
};

/// A planner configuration to evaluate: `PLANNER[:BACKEND[:MASK_MODE]]`,
/// e.g. "selp", "selp:embedded_untrained", "selp:embedded:resample".
struct Variant {
  std::string label;      // as written
  std::string planner;    // /plan "planner"
  std::string backend;    // /plan "backend" ("" = the run's default)
  std::string mask_mode;  // /plan "mask_mode" ("" = server default)
};

/// Parses a variant; the planner name itself is checked by /plan.
[[nodiscard]] Result<Variant> ParseVariant(std::string_view spec);

enum class Source { kText, kFormula };

struct RunOptions {
  std::vector<Variant> variants;
  Source source{Source::kText};
  /// Backend for variants that do not name one ("" = /plan's default).
  std::string backend;
  int concurrency{1};
  /// /translate `samples` for the voted translation (0 = its default).
  int samples{0};
  /// /plan `temperature` (unset = /plan's default).
  std::optional<double> temperature;
  /// Evaluate rows whose index % shard_count == shard_index.
  int shard_index{0};
  int shard_count{1};

  [[nodiscard]] Result<void> Validate() const;
};

/// Called after each finished task (from worker threads, serialised).
using Progress = std::function<void(std::size_t done, std::size_t total)>;

/// Evaluates the shard's rows and returns their task rows in dataset order.
/// `make_endpoints` is called once per worker. Planning and translation
/// errors are results (the task counts as unsafe and incomplete); a
/// transport error (reason "client.*": the server is down or timed out)
/// stops the run and is returned.
[[nodiscard]] Result<nlohmann::json> RunEvaluation(
    const std::vector<DatasetRow>& rows, const RunOptions& options,
    const std::function<Endpoints()>& make_endpoints,
    const Progress& progress = {});

/// "text" / "formula".
std::string_view SourceName(Source source);

}  // namespace selp::eval
