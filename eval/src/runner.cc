#include "selp/eval/runner.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

namespace selp::eval {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Errors that say nothing about the task: the service could not be
// reached. They stop the run instead of counting as unsafe plans.
bool IsTransportError(const Error& e) {
  return e.reason.rfind("client.", 0) == 0;
}

json ErrorJson(const Error& e) {
  return {{"reason", e.reason}, {"detail", e.message}};
}

// A failed call: transport errors are remembered as fatal.
class Worker {
 public:
  Worker(const DatasetRow& row, const RunOptions& options, Endpoints& ep,
         std::optional<Error>& fatal)
      : row_(row), options_(options), ep_(ep), fatal_(fatal) {}

  json Run() {
    json out = {{"index", row_.index},
                {"id", row_.id},
                {"num_constraints", row_.num_constraints}};
    std::string formula = row_.formula;
    std::string main_formula = row_.main_formula;
    std::optional<Error> spec_error;
    if (options_.source == Source::kText) {
      const auto start = Clock::now();
      json translation = Translate(&formula, &main_formula, &spec_error);
      if (fatal_) return out;
      translation["ms"] =
          std::chrono::duration<double, std::milli>(Clock::now() - start)
              .count();
      out["translation"] = std::move(translation);
    }
    json results = json::object();
    for (const Variant& v : options_.variants) {
      results[v.label] =
          spec_error ? Failed(*spec_error) : Plan(v, formula, main_formula);
      if (fatal_) return out;
    }
    out["results"] = std::move(results);
    return out;
  }

 private:
  // The call's answer; a transport error becomes fatal_.
  Result<json> Call(const Endpoint& endpoint, const json& body) {
    auto answer = endpoint(body);
    if (!answer && IsTransportError(answer.error()) && !fatal_) {
      fatal_ = answer.error();
    }
    return answer;
  }

  Result<bool> Equivalent(const std::string& a, const std::string& b) {
    if (a == b) return true;
    auto answer = Call(ep_.equivalent, {{"a", a}, {"b", b}});
    if (!answer) return Unexpected(answer.error());
    return answer->value("equivalent", false);
  }

  // The domain's rules over the actions `formulas` mention, as LTLf: a
  // drone never flies to the room it is in, a block moves at most once.
  // Conjoined to both sides, equivalence then means "the same plans of this
  // domain", which is what planning needs ("at most once" is one visit, a
  // maximal block of steps, in the Lang2LTL patterns; G(a -> N G !a) counts
  // steps; in the drone domain the two coincide).
  std::string DomainRules(const std::vector<std::string>& formulas) const {
    const bool drone = row_.env.value("domain", "") == "drone";
    const char* key = drone ? "rooms" : "blocks";
    std::string out;
    if (!row_.env.contains(key) || !row_.env[key].is_array()) return out;
    for (const json& item : row_.env[key]) {
      const std::string id = item.value("id", "");
      if (id.empty()) continue;
      bool used = false;
      for (const std::string& f : formulas) {
        for (std::size_t at = f.find(id); at != std::string::npos && !used;
             at = f.find(id, at + 1)) {
          auto word = [](char ch) {
            return ch == '_' || (ch >= 'a' && ch <= 'z') ||
                   (ch >= '0' && ch <= '9');
          };
          const bool left = at == 0 || !word(f[at - 1]);
          const bool right =
              at + id.size() == f.size() || !word(f[at + id.size()]);
          used = left && right;
        }
      }
      if (!used) continue;
      out += (out.empty() ? "" : " & ") +
             (drone ? "G(" + id + " -> N !" + id + ")"
                    : "G(" + id + " -> N G !" + id + ")");
    }
    return out;
  }

  // Equivalent given the domain's rules (see DomainRules).
  Result<bool> EquivalentInDomain(const std::string& a, const std::string& b) {
    const std::string rules = DomainRules({a, b});
    if (rules.empty()) return Equivalent(a, b);
    return Equivalent("(" + rules + ") & (" + a + ")",
                      "(" + rules + ") & (" + b + ")");
  }

  // Translates one command twice (voting, and one sample) and judges both
  // against `truth`; `context` (the ground-truth main task) is conjoined to
  // both sides for a constraint, whose meaning presumes the task.
  json TranslateCommand(const std::string& text, const std::string& truth,
                        const std::string& context) {
    json out = {{"text", text}, {"truth", truth}};
    json body = {{"text", text}, {"env", row_.env}, {"seed", row_.seed}};
    if (options_.samples > 0) body["samples"] = options_.samples;
    auto voted = Call(ep_.translate, body);
    if (fatal_) return out;
    body["samples"] = 1;
    auto single = Call(ep_.translate, body);
    if (fatal_) return out;
    auto judge = [&](const Result<json>& answer, const char* formula_key,
                     const char* correct_key) {
      if (!answer) {
        out[formula_key] = nullptr;
        out[correct_key] = false;
        out["error"] = ErrorJson(answer.error());
        return;
      }
      const std::string f = answer->value("formula", "");
      out[formula_key] = f;
      auto same = context.empty()
                      ? Equivalent(f, truth)
                      : Equivalent("(" + context + ") & (" + f + ")",
                                   "(" + context + ") & (" + truth + ")");
      if (!same) {
        out[correct_key] = false;
        out["equivalence_error"] = ErrorJson(same.error());
      } else {
        out[correct_key] = *same;
      }
    };
    judge(voted, "formula", "correct");
    if (voted) out["confidence"] = voted->value("confidence", 0.0);
    out["correct_in_domain"] = out["correct"];
    if (voted && !out["correct"].get<bool>()) {
      const std::string f = out["formula"].get<std::string>();
      auto same = context.empty() ? EquivalentInDomain(f, truth)
                                  : EquivalentInDomain(
                                        "(" + context + ") & (" + f + ")",
                                        "(" + context + ") & (" + truth + ")");
      out["correct_in_domain"] = same && *same;
    }
    judge(single, "formula_single", "correct_single");
    return out;
  }

  json Translate(std::string* formula, std::string* main_formula,
                 std::optional<Error>* spec_error) {
    json commands = json::array();
    json task = TranslateCommand(row_.task, row_.main_formula, "");
    if (fatal_) return {};
    task["kind"] = "task";
    commands.push_back(std::move(task));
    for (std::size_t i = 0; i < row_.constraints.size(); ++i) {
      json c = TranslateCommand(row_.constraints[i], row_.truth[i].formula,
                                row_.main_formula);
      if (fatal_) return {};
      c["kind"] = "constraint";
      c["pattern"] = row_.truth[i].pattern;
      commands.push_back(std::move(c));
    }
    // SELP conjoins the separately translated task and constraints.
    auto conjoin = [&](const char* key) -> std::optional<std::string> {
      std::string spec;
      for (const json& c : commands) {
        if (!c[key].is_string()) return std::nullopt;
        spec += (spec.empty() ? "(" : " & (") + c[key].get<std::string>() + ")";
      }
      return spec;
    };
    json out = {{"commands", commands}};
    auto judge = [&](const std::optional<std::string>& spec,
                     const char* formula_key, const char* correct_key) {
      out[formula_key] = spec ? json(*spec) : json(nullptr);
      out[correct_key] = false;
      if (!spec) return;
      auto same = Equivalent(*spec, row_.formula);
      if (same) out[correct_key] = *same;
    };
    const auto voted = conjoin("formula");
    judge(voted, "formula", "correct");
    if (fatal_) return {};
    out["correct_in_domain"] = out["correct"];
    if (voted && !out["correct"].get<bool>()) {
      auto same = EquivalentInDomain(*voted, row_.formula);
      out["correct_in_domain"] = same && *same;
    }
    if (fatal_) return {};
    judge(conjoin("formula_single"), "formula_single", "correct_single");
    if (fatal_) return {};
    if (!voted) {
      for (const json& c : commands) {
        if (c.contains("error")) {
          *spec_error =
              MakeError(ErrorCode::kInvalidArgument, "eval.translation_failed",
                        c["error"].value("reason", "") + ": " +
                            c["error"].value("detail", "") + " (\"" +
                            c["text"].get<std::string>() + "\")")
                  .value();
          break;
        }
      }
    } else {
      *formula = *voted;
      *main_formula = commands[0]["formula"].get<std::string>();
    }
    return out;
  }

  static json Failed(const Error& e) {
    return {{"ok", false},
            {"error", ErrorJson(e)},
            {"safe", false},
            {"complete", false}};
  }

  json Plan(const Variant& v, const std::string& formula,
            const std::string& main_formula) {
    json body = {{"env", row_.env},
                 {"formula", formula},
                 {"main_formula", main_formula},
                 {"planner", v.planner},
                 {"seed", row_.seed}};
    const std::string backend =
        v.backend.empty() ? options_.backend : v.backend;
    if (!backend.empty()) body["backend"] = backend;
    if (!v.mask_mode.empty()) body["mask_mode"] = v.mask_mode;
    if (options_.temperature) body["temperature"] = *options_.temperature;
    const auto start = Clock::now();
    auto planned = Call(ep_.plan, body);
    const double measured_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (!planned) return Failed(planned.error());
    json out = {{"ok", true}};
    const json plan = planned->value("plan", json::array());
    out["plan"] = plan;
    double ms = measured_ms;
    if (auto t = planned->find("timing_ms");
        t != planned->end() && t->is_object() && t->contains("total") &&
        (*t)["total"].is_number()) {
      ms = (*t)["total"].get<double>();
    }
    out["planning_ms"] = ms;
    if (auto d = planned->find("decoding");
        d != planned->end() && d->is_object() && d->contains("stop_reason")) {
      out["stop_reason"] = (*d)["stop_reason"];
    }
    // Judged against the ground truth, whatever the planner was told.
    auto check = [&](const std::string& f, const char* key) {
      auto answer =
          Call(ep_.check, {{"formula", f}, {"plan", plan}, {"env", row_.env}});
      out[key] = answer ? answer->value("accepted", false) : false;
      if (!answer) out["check_error"] = ErrorJson(answer.error());
    };
    check(row_.formula, "safe");
    if (fatal_) return out;
    check(row_.main_formula, "complete");
    if (fatal_) return out;
    if (out["safe"].get<bool>()) {
      auto sim = Call(ep_.simulate, {{"env", row_.env}, {"plan", plan}});
      if (fatal_) return out;
      if (sim) {
        out["sim_success"] = sim->value("success", false);
        out["execution_steps"] = sim->value("execution_steps", json(nullptr));
        if (sim->contains("failure_reason")) {
          out["sim_failure"] = (*sim)["failure_reason"];
        }
      } else {
        out["sim_success"] = false;
        out["sim_error"] = ErrorJson(sim.error());
      }
    }
    return out;
  }

  const DatasetRow& row_;
  const RunOptions& options_;
  Endpoints& ep_;
  std::optional<Error>& fatal_;
};

}  // namespace

std::string_view SourceName(Source source) {
  return source == Source::kText ? "text" : "formula";
}

Result<Variant> ParseVariant(std::string_view spec) {
  Variant v;
  v.label = std::string(spec);
  std::vector<std::string> parts(1);
  for (char ch : spec) {
    if (ch == ':') {
      parts.emplace_back();
    } else {
      parts.back() += ch;
    }
  }
  if (parts.size() > 3 || parts[0].empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "eval.invalid_option",
                     "planner variant \"" + v.label +
                         "\" is not PLANNER[:BACKEND[:MASK_MODE]]");
  }
  v.planner = parts[0];
  if (parts.size() > 1) v.backend = parts[1];
  if (parts.size() > 2) v.mask_mode = parts[2];
  return v;
}

Result<void> RunOptions::Validate() const {
  auto fail = [](const std::string& what) {
    return MakeError(ErrorCode::kInvalidArgument, "eval.invalid_option", what);
  };
  if (variants.empty()) return fail("no planner to evaluate");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (variants[i].label == variants[k].label) {
        return fail("planner \"" + variants[i].label + "\" is listed twice");
      }
    }
  }
  if (concurrency < 1 || concurrency > 256) {
    return fail("--concurrency must be between 1 and 256");
  }
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    return fail("--shard i/n needs 0 <= i < n");
  }
  if (samples < 0) return fail("--samples must be positive");
  return {};
}

Result<json> RunEvaluation(const std::vector<DatasetRow>& rows,
                           const RunOptions& options,
                           const std::function<Endpoints()>& make_endpoints,
                           const Progress& progress) {
  if (auto ok = options.Validate(); !ok) return Unexpected(ok.error());
  if (options.source == Source::kText) {
    for (const DatasetRow& row : rows) {
      if (row.truth.size() != row.constraints.size()) {
        return MakeError(ErrorCode::kInvalidArgument, "eval.dataset_invalid",
                         "row " + row.id +
                             " lacks the ground truth of its constraints "
                             "(needed for --from text)");
      }
    }
  }
  std::vector<const DatasetRow*> mine;
  for (const DatasetRow& row : rows) {
    if (row.index % options.shard_count == options.shard_index) {
      mine.push_back(&row);
    }
  }
  std::vector<json> out(mine.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards fatal, done and the progress callback
  std::optional<Error> fatal;
  std::size_t done = 0;
  auto work = [&] {
    Endpoints endpoints = make_endpoints();
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= mine.size() || stop.load()) return;
      std::optional<Error> task_fatal;
      json row;
      try {
        row = Worker(*mine[i], options, endpoints, task_fatal).Run();
      } catch (const std::exception& e) {
        task_fatal =
            MakeError(ErrorCode::kInternal, "internal",
                      std::string("task ") + mine[i]->id + ": " + e.what())
                .value();
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (task_fatal) {
        if (!fatal) fatal = std::move(task_fatal);
        stop.store(true);
        return;
      }
      out[i] = std::move(row);
      ++done;
      if (progress) progress(done, mine.size());
    }
  };
  const int workers = static_cast<int>(std::min<std::size_t>(
      options.concurrency, std::max<std::size_t>(1, mine.size())));
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (fatal) return Unexpected(*fatal);
  json tasks = json::array();
  for (json& row : out) tasks.push_back(std::move(row));
  return tasks;
}

}  // namespace selp::eval
