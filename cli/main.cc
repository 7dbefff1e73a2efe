// selp: the command-line tool. Every command works in-process; with --jsonl
// it reads one request body per line and writes one answer per line.
#include <CLI/CLI.hpp>

#include "selp/common/allocator.h"

#include "dataset_command.h"
#include "eval_command.h"
#include "ltl_commands.h"
#include "plan_commands.h"
#include "simulate_command.h"
#include "translate_command.h"
#include "translator_commands.h"

int main(int argc, char** argv) {
  selp::RetainFreedMemory();
  CLI::App app{"selp: safe and efficient LTL-constrained robot task planning"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "selp 0.1.0");
  int exit_code = 0;
  selp::cli::AddLtlCommands(app, exit_code);
  selp::cli::AddSimulateCommand(app, exit_code);
  selp::cli::AddPlanCommands(app, exit_code);
  selp::cli::AddTranslateCommand(app, exit_code);
  selp::cli::AddDatasetCommand(app, exit_code);
  selp::cli::AddEvalCommand(app, exit_code);
  selp::cli::AddTranslatorCommands(*app.get_subcommand("train"),
                                   *app.get_subcommand("eval"), exit_code);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
