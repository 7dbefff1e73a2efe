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

/// Where a command's requests run: selpd at `url`, or in-process (`url`
/// empty) with each request bounded by `request_deadline_s`, the setting of
/// the same name that selpd applies to its own requests.
struct ServerFlags {
  std::string url;
  double request_deadline_s{DefaultRequestDeadlineSeconds()};

  [[nodiscard]] static double DefaultRequestDeadlineSeconds();
};

/// Adds `--server URL` and `--request-deadline-s S` (in-process only, so
/// the two exclude each other) to `command`.
void AddServerOption(CLI::App* command, ServerFlags& flags);

/// The in-process context: the endpoint defaults selpd also starts from,
/// with the deadline of `flags`, over `backends` (the embedded ones when
/// null).
std::shared_ptr<const service::EndpointContext> LocalContext(
    const ServerFlags& flags,
    std::shared_ptr<const service::BackendRegistry> backends = nullptr);

/// The table's POST route `path`, in-process over `local` (LocalContext(
/// flags) when null) when `flags.url` is empty, else a handler that POSTs
/// each body to `path` on the server at `flags.url`.
Handler LocalOrRemote(
    const ServerFlags& flags, std::string_view path,
    std::shared_ptr<const service::EndpointContext> local = nullptr);

/// False, after printing why, if `url` is set but not a usable base URL.
bool CheckServerUrl(const std::string& url);

}  // namespace selp::cli
