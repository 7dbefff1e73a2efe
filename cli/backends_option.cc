#include "backends_option.h"

#include <iostream>

#include "selp/backends/backend_config.h"

namespace selp::cli {

void AddBackendsFileOption(CLI::App* command, std::string& path) {
  command->add_option("--backends-file", path,
                      "model backends besides the embedded ones (the JSON "
                      "file selpd reads with --backends-file)");
}

std::shared_ptr<const service::BackendRegistry> LoadBackends(
    const std::string& path) {
  auto registry = std::make_shared<service::BackendRegistry>(
      service::BackendRegistry::WithEmbedded());
  if (path.empty()) return registry;
  auto extra = backends::LoadBackendsFile(path);
  if (!extra) {
    std::cerr << "selp: " << extra.error().ToString() << "\n";
    return nullptr;
  }
  for (auto& [name, backend] : *extra) registry->Add(name, std::move(backend));
  return registry;
}

}  // namespace selp::cli
