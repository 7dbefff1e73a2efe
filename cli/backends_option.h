// `--backends-file FILE` for commands that use model backends in-process:
// the same strict JSON file selpd reads (server/CONFIG.md), so a batch run
// through llama.cpp or an OpenAI-compatible server needs no daemon.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "selp/service/backend_registry.h"

namespace selp::cli {

/// Adds `--backends-file FILE` to `command`, storing the path in `path`.
void AddBackendsFileOption(CLI::App* command, std::string& path);

/// The embedded backends plus those of `path` (none when empty); null after
/// printing why when the file is bad.
std::shared_ptr<const service::BackendRegistry> LoadBackends(
    const std::string& path);

}  // namespace selp::cli
