// Remote mode: with `--server URL` a command sends each request body to
// selpd through selp::Client instead of running it in-process, and prints
// exactly what local mode prints (the server answers with the same service
// functions; its problem bodies decode back into the same selp::Error).
#pragma once

#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "jsonl.h"

namespace selp::cli {

/// Adds `--server URL` to `command`, storing the URL in `url`.
void AddServerOption(CLI::App* command, std::string& url);

/// `local` when `url` is empty, else a handler that POSTs each body to
/// `path` on the server at `url`.
Handler LocalOrRemote(const std::string& url, std::string_view path,
                      Handler local);

/// False, after printing why, if `url` is set but not a usable base URL.
bool CheckServerUrl(const std::string& url);

}  // namespace selp::cli
