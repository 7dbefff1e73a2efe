#include "remote.h"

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

Handler LocalOrRemote(const std::string& url, std::string_view path,
                      Handler local) {
  if (url.empty()) return local;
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
