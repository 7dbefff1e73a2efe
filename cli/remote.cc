#include "remote.h"

#include <cstdlib>
#include <iostream>
#include <memory>
#include <utility>

#include "selp/client/client.h"

namespace selp::cli {

void AddServerOption(CLI::App* command, std::string& url) {
  command
      ->add_option("--server", url,
                   "send the requests to selpd at this URL (e.g. "
                   "http://127.0.0.1:8080) instead of running in-process")
      ->type_name("URL");
}

std::shared_ptr<const service::EndpointContext> LocalContext(
    std::shared_ptr<const service::BackendRegistry> backends) {
  if (backends == nullptr) {
    backends = std::make_shared<const service::BackendRegistry>(
        service::BackendRegistry::WithEmbedded());
  }
  return std::make_shared<const service::EndpointContext>(
      service::EndpointOptions{}, std::move(backends));
}

Handler LocalOrRemote(const std::string& url, std::string_view path,
                      std::shared_ptr<const service::EndpointContext> local) {
  if (url.empty()) {
    const service::Endpoint* endpoint = service::FindEndpoint("POST", path);
    if (endpoint == nullptr) {
      // A command naming a route the table lacks is a bug of the CLI.
      std::cerr << "selp: internal error: no endpoint POST " << path << "\n";
      std::abort();
    }
    if (local == nullptr) local = LocalContext();
    return [local = std::move(local), endpoint](const nlohmann::json& body) {
      return service::CallEndpoint(*local, *endpoint, body);
    };
  }
  auto client = std::make_shared<Client>(url);
  return [client, path = std::string(path)](const nlohmann::json& body) {
    return client->Post(path, body);
  };
}

bool CheckServerUrl(const std::string& url) {
  if (url.empty() || Client(url).is_valid()) return true;
  std::cerr << "selp: --server: not an http[s]://host[:port] URL: " << url
            << "\n";
  return false;
}

}  // namespace selp::cli
