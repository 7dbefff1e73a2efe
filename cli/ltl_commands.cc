#include "ltl_commands.h"

#include <iostream>
#include <memory>

#include "selp/service/ltl_service.h"

#include "jsonl.h"
#include "remote.h"

namespace selp::cli {
namespace {

using nlohmann::json;

struct LtlFlags {
  bool jsonl{false};
  std::string syntax;
  std::string semantics{"ltlf"};
  std::string alphabet{"full"};
  std::string format{"json"};
  bool stats{false};
  std::vector<std::string> props;
  std::vector<std::string> args;
  ServerFlags server;
};

// In --jsonl mode, flags fill in the fields a line leaves out.
Handler WithDefaults(Handler handler, json defaults) {
  return [handler = std::move(handler),
          defaults = std::move(defaults)](const json& body) {
    if (!body.is_object()) return handler(body);
    json merged = body;
    for (const auto& [key, value] : defaults.items()) {
      if (!merged.contains(key)) merged[key] = value;
    }
    return handler(merged);
  };
}

int Run(const LtlFlags& flags, Handler handler, json defaults,
        const std::function<std::optional<json>()>& body_from_args,
        const std::string& usage) {
  if (!CheckServerUrl(flags.server.url)) return 2;
  handler = WithDefaults(std::move(handler), std::move(defaults));
  if (flags.jsonl) return RunJsonl(std::cin, std::cout, handler);
  std::optional<json> body = body_from_args();
  if (!body) {
    std::cerr << "selp: " << usage << " (or --jsonl to read JSON lines)\n";
    return 2;
  }
  return RunOnce(*body, handler);
}

}  // namespace

void AddLtlCommands(CLI::App& app, int& exit_code) {
  auto* ltl = app.add_subcommand("ltl", "LTL formulas, automata and voting");
  ltl->require_subcommand(1);
  auto flags = std::make_shared<LtlFlags>();
  service::LtlLimits limits;

  auto* parse = ltl->add_subcommand(
      "parse", "Parse a formula: {formula, syntax?} -> {formula, props}");
  parse->add_flag("--jsonl", flags->jsonl, "one JSON body per stdin line");
  parse->add_option("--syntax", flags->syntax, "auto | infix | prefix")
      ->check(CLI::IsMember({"auto", "infix", "prefix"}));
  parse->add_option("formula", flags->args, "the formula");
  parse->callback([flags, limits, &exit_code] {
    json defaults = json::object();
    if (!flags->syntax.empty()) defaults["syntax"] = flags->syntax;
    exit_code = Run(
        *flags,
        [limits](const json& b) { return service::LtlParse(b, limits); },
        defaults,
        [&]() -> std::optional<json> {
          if (flags->args.size() != 1) return std::nullopt;
          return json{{"formula", flags->args[0]}};
        },
        "usage: selp ltl parse FORMULA");
  });

  auto* equiv = ltl->add_subcommand(
      "equiv", "Equivalence: {a, b, semantics?} -> {equivalent, witness}");
  equiv->add_flag("--jsonl", flags->jsonl, "one JSON body per stdin line");
  equiv->add_option("--semantics", flags->semantics, "ltlf (default) | ltl");
  equiv->add_option("formulas", flags->args, "two formulas");
  AddServerOption(equiv, flags->server);
  equiv->callback([flags, &exit_code] {
    exit_code = Run(
        *flags, LocalOrRemote(flags->server, "/equivalent"),
        {{"semantics", flags->semantics}},
        [&]() -> std::optional<json> {
          if (flags->args.size() != 2) return std::nullopt;
          return json{{"a", flags->args[0]}, {"b", flags->args[1]}};
        },
        "usage: selp ltl equiv A B");
  });

  auto* dfa = ltl->add_subcommand(
      "dfa",
      "Minimal DFA: {formula, props?} -> {states, accepting, transitions} "
      "(--semantics ltl: the generalised Büchi automaton)");
  dfa->add_flag("--jsonl", flags->jsonl, "one JSON body per stdin line");
  dfa->add_option("--alphabet", flags->alphabet, "full (default) | onehot")
      ->check(CLI::IsMember({"full", "onehot"}));
  dfa->add_option("--format", flags->format,
                  "json (default) | hoa | dot | svg | stats")
      ->check(CLI::IsMember({"json", "hoa", "dot", "svg", "stats"}));
  dfa->add_flag("--stats", flags->stats,
                "sizes and build time only (same as --format stats)");
  dfa->add_option("--semantics", flags->semantics,
                  "ltlf (default: the minimal DFA) | ltl (infinite traces: "
                  "the generalised Büchi automaton)")
      ->check(CLI::IsMember({"ltlf", "ltl"}));
  dfa->add_option("--props", flags->props,
                  "the alphabet's propositions (default: the formula's)")
      ->delimiter(',')
      ->allow_extra_args(false);  // the formula is not a proposition
  dfa->add_option("formula", flags->args, "the formula");
  AddServerOption(dfa, flags->server);
  dfa->callback([flags, &exit_code] {
    if (!CheckServerUrl(flags->server.url)) {
      exit_code = 2;
      return;
    }
    if (flags->stats && flags->format != "json" && flags->format != "stats") {
      std::cerr << "selp: --stats prints the sizes only; it does not go "
                   "with --format "
                << flags->format << "\n";
      exit_code = 2;
      return;
    }
    const std::string format = flags->stats ? "stats" : flags->format;
    json defaults = {{"alphabet", flags->alphabet}, {"format", format}};
    // Only when asked for, so that --jsonl lines and older servers see the
    // bodies they always did.
    if (flags->semantics != "ltlf") defaults["semantics"] = flags->semantics;
    if (!flags->props.empty()) defaults["props"] = flags->props;
    Handler handler = LocalOrRemote(flags->server, "/automaton");
    if (!flags->jsonl && format != "json" && format != "stats" &&
        flags->args.size() == 1) {
      // A single automaton in HOA or DOT is printed as the raw text.
      json body = defaults;
      body["formula"] = flags->args[0];
      auto out = handler(body);
      if (out) {
        std::cout << (*out)[format].get<std::string>();
        exit_code = 0;
        return;
      }
    }
    exit_code = Run(
        *flags, handler, defaults,
        [&]() -> std::optional<json> {
          if (flags->args.size() != 1) return std::nullopt;
          return json{{"formula", flags->args[0]}};
        },
        "usage: selp ltl dfa FORMULA");
  });

  auto* vote = ltl->add_subcommand(
      "vote",
      "Equivalence voting: {candidates} -> {formula, votes, confidence}");
  vote->add_flag("--jsonl", flags->jsonl, "one JSON body per stdin line");
  vote->add_option("--semantics", flags->semantics, "ltlf (default) | ltl");
  vote->add_option("candidates", flags->args, "candidate formulas");
  AddServerOption(vote, flags->server);
  vote->callback([flags, &exit_code] {
    exit_code = Run(
        *flags, LocalOrRemote(flags->server, "/vote"),
        {{"semantics", flags->semantics}},
        [&]() -> std::optional<json> {
          if (flags->args.empty()) return std::nullopt;
          return json{{"candidates", flags->args}};
        },
        "usage: selp ltl vote CANDIDATE...");
  });
}

}  // namespace selp::cli
