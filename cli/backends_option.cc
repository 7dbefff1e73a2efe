#include "backends_option.h"

#include <iostream>
#include <memory>

#include "selp/backends/backend_config.h"

#include "remote.h"

namespace selp::cli {

void AddBackendsFileOption(CLI::App* command, std::string& path) {
  command->add_option("--backends-file", path,
                      "model backends besides the embedded ones (the JSON "
                      "file selpd reads with --backends-file)");
}

std::optional<Handler> HandlerWithBackends(const ServerFlags& server,
                                           const std::string& backends_file,
                                           std::string_view path) {
  if (!CheckServerUrl(server.url)) return std::nullopt;
  auto registry = std::make_shared<service::BackendRegistry>(
      service::BackendRegistry::WithEmbedded());
  if (!backends_file.empty()) {
    auto extra = backends::LoadBackendsFile(backends_file);
    if (!extra) {
      std::cerr << "selp: " << extra.error().ToString() << "\n";
      return std::nullopt;
    }
    for (auto& [name, backend] : *extra) {
      registry->Add(name, std::move(backend));
    }
  }
  // The file is read (and checked) even when the requests go to a server.
  if (!server.url.empty()) return LocalOrRemote(server, path);
  return LocalOrRemote(server, path, LocalContext(server, std::move(registry)));
}

}  // namespace selp::cli
