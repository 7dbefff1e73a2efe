#include "selp/service/plan_service.h"

#include <chrono>

#include "selp/common/json_request.h"
#include "selp/domain/environment.h"
#include "selp/ltl/nnf.h"
#include "selp/ltl/printer.h"
#include "selp/plan/embedded_planner.h"
#include "selp/plan/plan_checker.h"
#include "selp/plan/planner.h"
#include "selp/service/translate_service.h"
#include "selp/translate/lifting.h"

namespace selp::service {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

Result<ltl::Formula> Parse(ltl::FormulaFactory& factory,
                           const std::string& text, const std::string& pointer,
                           const ltl::ParseOptions& options) {
  auto f = ltl::ParseFormula(factory, text, options);
  if (!f) return Unexpected(f.error().WithPointer(pointer));
  return f;
}

json ViolationJson(const plan::PlanViolation& v) {
  json out = {{"step", v.step}, {"action", v.action}, {"reason", v.reason}};
  if (!v.conjunct.empty()) out["conjunct"] = v.conjunct;
  return out;
}

json CheckResultJson(const plan::CheckResult& r) {
  json out = {{"accepted", r.accepted}};
  if (r.violation) out["violation"] = ViolationJson(*r.violation);
  if (r.completion) out["completion"] = *r.completion;
  return out;
}

std::string VerdictReason(const plan::CheckResult& whole,
                          const plan::CheckResult& main) {
  if (whole.accepted) {
    return main.accepted ? "the plan satisfies the specification"
                         : "the plan satisfies the specification but does "
                           "not complete the main task";
  }
  if (whole.violation) {
    const plan::PlanViolation& v = *whole.violation;
    if (v.reason == "domain_rule") {
      return "step " + std::to_string(v.step) + " (" + v.action +
             ") breaks the domain's rules";
    }
    return "step " + std::to_string(v.step) + " (" + v.action + ") " +
           (v.reason == "domain"
                ? "leaves no way to satisfy the specification in this "
                  "environment"
                : "violates " + v.conjunct);
  }
  if (!main.accepted) return "the main task is not complete";
  return "the plan stops before the specification is satisfied";
}

// Most natural-language constraints one /plan request may carry.
constexpr std::size_t kMaxConstraints = 64;

// The specification translated from language: SELP translates the task and
// each constraint separately (each with its own equivalence vote) and
// conjoins them.
struct TranslatedSpec {
  std::string formula;
  std::string main_formula;
  json translation;
};

// A translation error re-pointed at the request field the text came from.
Error PointAt(Error error, const std::string& pointer) {
  if (error.violations.empty()) return error.WithPointer(pointer);
  for (Violation& v : error.violations) {
    if (v.pointer == "/text") v.pointer = pointer;
  }
  // The message names the field too.
  for (std::size_t at = error.message.find("/text"); at != std::string::npos;
       at = error.message.find("/text", at)) {
    error.message.replace(at, 5, pointer);
    at += pointer.size();
  }
  return error;
}

Result<TranslatedSpec> TranslateSpec(
    const domain::Environment& env, const std::optional<std::string>& task,
    const std::vector<std::string>& constraints, std::uint64_t seed,
    const std::string& backend, const BackendRegistry& backends,
    const PlanLimits& limits, const StopToken& stop) {
  TranslateLimits translate_limits;
  translate_limits.ltl = limits.ltl;
  translate_limits.ltl.budget.stop = stop;
  const std::vector<translate::Landmark> landmarks =
      translate::LandmarksFromEnvironment(env);
  int model_calls = 0;
  // Each part through /translate's typed function (its defaults but seed
  // and backend).
  auto translate_one = [&](const std::string& text,
                           const std::string& pointer) -> Result<json> {
    TranslateRequest request;
    request.text = text;
    request.landmarks = landmarks;
    request.seed = seed;
    request.backend = backend;
    auto answer = Translate(request, translate_limits, &backends);
    if (!answer) return Unexpected(PointAt(answer.error(), pointer));
    model_calls += answer->model_calls;
    json groundings = json::array();
    for (const translate::Grounding& g : answer->groundings) {
      groundings.push_back(
          {{"text", g.text}, {"prop", g.prop}, {"score", g.score}});
    }
    return json{{"text", text},
                {"formula", answer->formula},
                {"confidence", answer->confidence},
                {"groundings", std::move(groundings)}};
  };

  TranslatedSpec spec;
  std::vector<std::string> parts;
  if (task) {
    auto t = translate_one(*task, "/task");
    if (!t) return Unexpected(t.error());
    spec.main_formula = (*t)["formula"].get<std::string>();
    parts.push_back(spec.main_formula);
    spec.translation["task"] = std::move(*t);
  }
  json translated_constraints = json::array();
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    auto c = translate_one(constraints[i], "/constraints/" + std::to_string(i));
    if (!c) return Unexpected(c.error());
    parts.push_back((*c)["formula"].get<std::string>());
    translated_constraints.push_back(std::move(*c));
  }
  spec.translation["constraints"] = std::move(translated_constraints);
  spec.translation["backend"] = backend;
  spec.translation["model_calls"] = model_calls;
  for (const std::string& part : parts) {
    spec.formula += (spec.formula.empty() ? "(" : " & (") + part + ")";
  }
  return spec;
}

}  // namespace

Result<json> PlanJson(const json& body, const BackendRegistry& backends,
                      const PlanLimits& limits, const StopToken& stop) {
  const auto start = Clock::now();
  ObjectReader reader(body);
  const json* env_json = reader.Raw("env", true);
  auto formula_text = reader.String("formula", false);
  auto main_text = reader.String("main_formula", false);
  auto task = reader.String("task", false);
  auto constraints = reader.StringArray("constraints", false);
  auto planner_name = reader.String("planner", false);
  auto backend_name = reader.String("backend", false);
  auto translation_backend = reader.String("translation_backend", false);
  auto seed = reader.Integer("seed", 0, INT64_MAX);
  auto temperature = reader.Number("temperature", 0, 100);
  auto max_steps = reader.Integer("max_steps", 1, limits.max_steps_limit);
  auto mask_mode = reader.String("mask_mode", false);
  auto semantics = reader.String("semantics", false);
  if (semantics && *semantics != "ltlf" && *semantics != "cosafe") {
    reader.Fail("semantics", "must be \"ltlf\" or \"cosafe\"");
  }
  if (mask_mode && *mask_mode != "mask" && *mask_mode != "resample") {
    reader.Fail("mask_mode", "must be \"mask\" or \"resample\"");
  }
  if (constraints && constraints->size() > kMaxConstraints) {
    reader.Fail("constraints",
                "has more than " + std::to_string(kMaxConstraints) + " items");
  }
  if (!formula_text && !task && !(constraints && !constraints->empty())) {
    reader.Fail("formula", "formula, task or constraints is required");
  }
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());

  auto env = domain::ParseEnvironment(*env_json, "/env");
  if (!env) return Unexpected(env.error());
  plan::PlanOptions options;
  if (planner_name) {
    auto kind = plan::ParsePlannerKind(*planner_name);
    if (!kind) return Unexpected(kind.error());
    options.planner = *kind;
  }
  options.seed = seed ? static_cast<std::uint64_t>(*seed) : 0;
  options.temperature = temperature ? *temperature : 0.0;
  options.max_steps = max_steps ? static_cast<int>(*max_steps) : 0;
  options.mask_mode = mask_mode && *mask_mode == "resample"
                          ? plan::MaskMode::kResample
                          : plan::MaskMode::kMask;
  const std::string chosen_backend = backend_name ? *backend_name : "embedded";
  auto backend = backends.Find(chosen_backend);
  if (!backend) return Unexpected(backend.error());

  // `formula` skips translation.
  std::optional<TranslatedSpec> translated;
  if (!formula_text) {
    // SELP uses the model for both stages: the plan's backend translates
    // when it can sample text; otherwise the embedded translator does.
    std::string translator = "embedded";
    if (translation_backend) {
      translator = *translation_backend;
    } else if ((*backend)->capabilities().sample) {
      translator = chosen_backend;
    }
    auto spec = TranslateSpec(
        *env, task, constraints ? *constraints : std::vector<std::string>{},
        options.seed, translator, backends, limits, stop);
    if (!spec && translation_backend) {
      // An unknown or unsuitable translation backend: point at the field.
      Error error = spec.error();
      for (Violation& v : error.violations) {
        if (v.pointer == "/backend") v.pointer = "/translation_backend";
      }
      return Unexpected(std::move(error));
    }
    if (!spec) return Unexpected(spec.error());
    translated = std::move(*spec);
    formula_text = translated->formula;
    if (!main_text && task) main_text = translated->main_formula;
  }
  const auto translated_at = Clock::now();

  ltl::FormulaFactory factory;
  auto formula = Parse(factory, *formula_text, "/formula", limits.ltl.parse);
  if (!formula) return Unexpected(formula.error());
  auto main_formula =
      main_text ? Parse(factory, *main_text, "/main_formula", limits.ltl.parse)
                : Result<ltl::Formula>(*formula);
  if (!main_formula) return Unexpected(main_formula.error());
  const bool cosafe = semantics && *semantics == "cosafe";
  if (cosafe) {
    // A plan must be a good prefix: every infinite continuation satisfies
    // the formula. For a syntactically co-safe formula, the finite traces
    // that satisfy its LTL negation normal form (X strong) are good
    // prefixes, so planning against that form in LTLf is sound.
    for (auto [f, pointer] : {std::pair{&*formula, "/formula"},
                              std::pair{&*main_formula, "/main_formula"}}) {
      if (!ltl::IsSyntacticallyCoSafe(*f)) {
        return MakeError(
            ErrorCode::kInvalidArgument, "plan.not_cosafe",
            "semantics \"cosafe\" needs a syntactically co-safe formula "
            "(in negation normal form only X, F, U, M over literals); '" +
                ltl::ToString(*f) + "' is not",
            {Violation{pointer, "not syntactically co-safe", std::nullopt}});
      }
      *f = ltl::LtlNegationNormalForm(factory, *f);
    }
  }

  automata::Budget budget = limits.ltl.budget;
  budget.stop = stop;
  auto problem =
      plan::PlanningProblem::Create(*env, *formula, budget, limits.ltl.cache);
  if (!problem) return Unexpected(problem.error());
  if (main_text) {
    for (const std::string& p : ltl::Propositions(*main_formula)) {
      if ((*problem)->env().ActionIndex(p) < 0) {
        return MakeError(
            ErrorCode::kInvalidArgument, "planning.unknown_proposition",
            "the main task mentions '" + p +
                "', which is not an action of the environment",
            {Violation{"/main_formula", "unknown proposition", std::nullopt}});
      }
    }
  }
  const auto built = Clock::now();
  const plan::StepCostFn cost = plan::MakeStepCost(*env);
  auto outcome =
      plan::RunPlanner(**problem, backend->get(), cost, options, stop);
  if (!outcome) return Unexpected(outcome.error());
  const auto planned = Clock::now();

  std::vector<std::string> plan_ids;
  for (int a : outcome->plan) plan_ids.push_back((*problem)->actions()[a]);
  auto whole = plan::CheckPlan(*formula, plan_ids, &*env, {}, budget);
  if (!whole) return Unexpected(whole.error());
  auto main = plan::CheckPlan(*main_formula, plan_ids, &*env, {}, budget);
  if (!main) return Unexpected(main.error());

  json out;
  out["plan"] = plan_ids;
  out["formula"] = ltl::ToString(*formula);
  out["main_formula"] = ltl::ToString(*main_formula);
  out["planner"] = std::string(plan::PlannerName(options.planner));
  out["backend"] = chosen_backend;
  out["verdict"] = {{"safe", whole->accepted},
                    {"complete", main->accepted},
                    {"reason", VerdictReason(*whole, *main)}};
  const plan::ProductAutomaton& automaton = (*problem)->automaton();
  if (const automata::Dfa* dfa = (*problem)->full_dfa()) {
    out["automaton"] = {{"construction", "full"},
                        {"states", dfa->num_states()},
                        {"transitions", dfa->num_transitions()},
                        {"explored", automaton.num_states()}};
  } else {
    json sizes = json::array();
    for (std::size_t i = 0; i < automaton.num_components(); ++i) {
      sizes.push_back(automaton.component(i).num_states());
    }
    out["automaton"] = {{"construction", "on_the_fly"},
                        {"states", automaton.num_states()},
                        {"transitions", automaton.num_transitions()},
                        {"explored", automaton.num_states()},
                        {"components", std::move(sizes)}};
  }
  json trace = json::array();
  const auto action_name = [&](int a) {
    return a < 0 ? std::string("DONE") : (*problem)->actions()[a];
  };
  for (std::size_t i = 0; i < outcome->trace.size(); ++i) {
    const plan::DecodeStep& step = outcome->trace[i];
    json masked = json::array();
    for (int a : step.masked) masked.push_back(action_name(a));
    trace.push_back({{"step", i},
                     {"action", action_name(step.action)},
                     {"candidates", step.candidates},
                     {"masked", std::move(masked)}});
  }
  out["decoding"] = {{"steps", outcome->steps},
                     {"masked", outcome->masked},
                     {"model_calls", outcome->model_calls},
                     {"stop_reason", outcome->stop_reason},
                     {"trace", std::move(trace)}};
  if (outcome->gap) out["decoding"]["gap"] = *outcome->gap;
  double estimate = 0;
  for (std::size_t i = 0; i < outcome->plan.size(); ++i) {
    estimate += cost(i == 0 ? -1 : outcome->plan[i - 1], outcome->plan[i]);
  }
  out["estimated_execution_steps"] = estimate;
  out["seed"] = options.seed;
  out["temperature"] = options.temperature;
  out["semantics"] = cosafe ? "cosafe" : "ltlf";
  const auto done = Clock::now();
  if (translated) out["translation"] = std::move(translated->translation);
  out["timing_ms"] = {{"translation", Ms(start, translated_at)},
                      {"automaton", Ms(translated_at, built)},
                      {"planning", Ms(built, planned)},
                      {"total", Ms(start, done)}};
  return out;
}

Result<json> CheckJson(const json& body, const PlanLimits& limits) {
  ObjectReader reader(body);
  auto formula_text = reader.String("formula", true);
  auto plan_ids = reader.StringArray("plan", true);
  const json* env_json = reader.Raw("env", false);
  auto props = reader.StringArray("props", false);
  if (env_json != nullptr && props) {
    reader.Fail("props", "give either env or props, not both");
  }
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());
  std::optional<domain::Environment> env;
  if (env_json != nullptr) {
    auto parsed = domain::ParseEnvironment(*env_json, "/env");
    if (!parsed) return Unexpected(parsed.error());
    env = std::move(*parsed);
  }

  ltl::FormulaFactory factory;
  auto formula = Parse(factory, *formula_text, "/formula", limits.ltl.parse);
  if (!formula) return Unexpected(formula.error());
  auto result = plan::CheckPlan(*formula, *plan_ids, env ? &*env : nullptr,
                                props ? *props : std::vector<std::string>{},
                                limits.ltl.budget);
  if (!result) return Unexpected(result.error());
  return CheckResultJson(*result);
}

}  // namespace selp::service
