#include "simulate_command.h"

#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>

#include "selp/common/json_request.h"

#include "jsonl.h"
#include "remote.h"

namespace selp::cli {
namespace {

using nlohmann::json;

struct SimulateFlags {
  bool jsonl{false};
  bool trajectory{false};
  std::string render;
  double max_sim_time_s{0};
  std::string file;
  ServerFlags server;
};

}  // namespace

void AddSimulateCommand(CLI::App& app, int& exit_code) {
  auto flags = std::make_shared<SimulateFlags>();
  auto* simulate = app.add_subcommand(
      "simulate",
      "Execute a plan in physics: {env, plan, render?, trajectory?, "
      "max_sim_time_s?} -> {success, execution_steps, legs, ...}");
  simulate->add_flag("--jsonl", flags->jsonl,
                     "one /simulate body per stdin line, one answer per line");
  simulate->add_option("--render", flags->render, "svg: include a picture")
      ->check(CLI::IsMember({"svg"}));
  simulate->add_flag("--trajectory", flags->trajectory,
                     "include the decimated trajectory");
  simulate->add_option("--max-sim-time", flags->max_sim_time_s,
                       "simulated-time budget in seconds (default 120)");
  simulate->add_option("body", flags->file,
                       "a file holding one /simulate body ('-' = stdin)");
  AddServerOption(simulate, flags->server);
  simulate->callback([flags, &exit_code] {
    if (!CheckServerUrl(flags->server.url)) {
      exit_code = 2;
      return;
    }
    Handler run = LocalOrRemote(flags->server, "/simulate");
    // Flags fill in the fields a body leaves out.
    Handler handler = [flags, run](const json& body) -> Result<json> {
      if (!body.is_object()) return run(body);
      json merged = body;
      if (!flags->render.empty() && !merged.contains("render")) {
        merged["render"] = flags->render;
      }
      if (flags->trajectory && !merged.contains("trajectory")) {
        merged["trajectory"] = true;
      }
      if (flags->max_sim_time_s > 0 && !merged.contains("max_sim_time_s")) {
        merged["max_sim_time_s"] = flags->max_sim_time_s;
      }
      return run(merged);
    };
    if (flags->jsonl) {
      exit_code = RunJsonl(std::cin, std::cout, handler);
      return;
    }
    if (flags->file.empty()) {
      std::cerr << "selp: usage: selp simulate BODY.json (or - for stdin, "
                   "or --jsonl to read JSON lines)\n";
      exit_code = 2;
      return;
    }
    std::string text;
    if (flags->file == "-") {
      text.assign(std::istreambuf_iterator<char>(std::cin), {});
    } else {
      std::ifstream in(flags->file, std::ios::binary);
      if (!in) {
        std::cerr << "selp: cannot read " << flags->file << "\n";
        exit_code = 2;
        return;
      }
      text.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto body = ParseJsonBody(text);
    if (!body) {
      std::cerr << "selp: " << body.error().ToString() << "\n";
      exit_code = 2;
      return;
    }
    exit_code = RunOnce(*body, handler);
  });
}

}  // namespace selp::cli
