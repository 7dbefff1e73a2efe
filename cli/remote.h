// In-process or remote: a command's handler is a route of the endpoint
// table (selp/service/endpoints.h), run in-process over one context, or,
// with `--server URL`, the same body sent to selpd through selp::Client.
// Both print exactly the same (selpd answers from the same table; its
// problem bodies decode back into the same selp::Error).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "selp/service/backend_registry.h"
#include "selp/service/endpoints.h"

#include "jsonl.h"

namespace selp::cli {

/// Adds `--server URL` to `command`, storing the URL in `url`.
void AddServerOption(CLI::App* command, std::string& url);

/// The in-process context: the endpoint defaults selpd also starts from,
/// over `backends` (the embedded ones when null).
std::shared_ptr<const service::EndpointContext> LocalContext(
    std::shared_ptr<const service::BackendRegistry> backends = nullptr);

/// The table's POST route `path`, in-process over `local` (LocalContext()
/// when null) when `url` is empty, else a handler that POSTs each body to
/// `path` on the server at `url`.
Handler LocalOrRemote(
    const std::string& url, std::string_view path,
    std::shared_ptr<const service::EndpointContext> local = nullptr);

/// False, after printing why, if `url` is set but not a usable base URL.
bool CheckServerUrl(const std::string& url);

}  // namespace selp::cli
