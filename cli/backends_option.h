// `--backends-file FILE` for commands that use model backends in-process:
// the same strict JSON file selpd reads (server/CONFIG.md), so a batch run
// through llama.cpp or an OpenAI-compatible server needs no daemon.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "selp/service/backend_registry.h"

#include "jsonl.h"
#include "remote.h"

namespace selp::cli {

/// Adds `--backends-file FILE` to `command`, storing the path in `path`.
void AddBackendsFileOption(CLI::App* command, std::string& path);

/// The table's route `path` in-process over the embedded backends plus
/// those of `backends_file` (none when empty), or, with a server URL in
/// `server`, a handler that POSTs to `path` there (LocalOrRemote). Null
/// after printing why when the URL or the file is bad.
std::optional<Handler> HandlerWithBackends(const ServerFlags& server,
                                           const std::string& backends_file,
                                           std::string_view path);

}  // namespace selp::cli
