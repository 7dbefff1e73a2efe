#include "translate_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "selp/common/json_request.h"

#include "backends_option.h"
#include "jsonl.h"
#include "remote.h"

namespace selp::cli {

using nlohmann::json;

void AddTranslateCommand(CLI::App& app, int& exit_code) {
  struct Flags {
    bool jsonl{false};
    std::string text;
    std::vector<std::string> props;
    std::string env_path;
    int samples{0};
    std::int64_t seed{-1};
    double temperature{-1};
    ServerFlags server;
    std::string backends_file;
    std::string backend;
  };
  auto flags = std::make_shared<Flags>();
  auto* cmd = app.add_subcommand(
      "translate",
      "Natural language -> LTL: {text, env?|props?, samples?, seed?, "
      "temperature?, ...} -> {formula, lifted, votes, confidence, ...}");
  cmd->add_flag("--jsonl", flags->jsonl,
                "one /translate body per stdin line, one answer per line");
  cmd->add_option("--props", flags->props,
                  "the landmark vocabulary (proposition ids, comma-separated)")
      ->delimiter(',')
      ->allow_extra_args(false);  // the command text is not a proposition
  cmd->add_option("--env", flags->env_path,
                  "an environment JSON file giving the vocabulary");
  cmd->add_option("--samples", flags->samples, "candidates to vote over");
  cmd->add_option("--seed", flags->seed, "sampling seed");
  cmd->add_option("--temperature", flags->temperature, "sampling temperature");
  cmd->add_option("text", flags->text, "the command to translate");
  cmd->add_option("--backend", flags->backend,
                  "translate with this model backend (default embedded)");
  AddServerOption(cmd, flags->server);
  AddBackendsFileOption(cmd, flags->backends_file);
  cmd->callback([flags, &exit_code] {
    auto maybe_handler =
        HandlerWithBackends(flags->server, flags->backends_file, "/translate");
    if (!maybe_handler) {
      exit_code = 2;
      return;
    }
    const Handler& handler = *maybe_handler;
    if (flags->jsonl) {
      exit_code = RunJsonl(std::cin, std::cout, handler);
      return;
    }
    if (flags->text.empty()) {
      std::cerr << "selp: usage: selp translate TEXT (--props a,b | --env "
                   "FILE) (or --jsonl to read JSON lines)\n";
      exit_code = 2;
      return;
    }
    json body = {{"text", flags->text}};
    if (!flags->props.empty()) body["props"] = flags->props;
    if (!flags->env_path.empty()) {
      std::ifstream in(flags->env_path);
      std::stringstream text;
      text << in.rdbuf();
      auto env = ParseJsonBody(text.str());
      if (!in || !env) {
        std::cerr << "selp: cannot read an environment from " << flags->env_path
                  << "\n";
        exit_code = 2;
        return;
      }
      body["env"] = *env;
    }
    if (!flags->backend.empty()) body["backend"] = flags->backend;
    if (flags->samples > 0) body["samples"] = flags->samples;
    if (flags->seed >= 0) body["seed"] = flags->seed;
    if (flags->temperature >= 0) body["temperature"] = flags->temperature;
    exit_code = RunOnce(body, handler);
  });
}

}  // namespace selp::cli
