#include "remote.h"

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <utility>

#include "selp/client/client.h"

namespace selp::cli {

double ServerFlags::DefaultRequestDeadlineSeconds() {
  return std::chrono::duration<double>(service::EndpointOptions{}.deadline)
      .count();
}

void AddServerOption(CLI::App* command, ServerFlags& flags) {
  CLI::Option* server =
      command
          ->add_option("--server", flags.url,
                       "send the requests to selpd at this URL (e.g. "
                       "http://127.0.0.1:8080) instead of running in-process")
          ->type_name("URL");
  // selpd's --request-deadline-s, with its range; a server applies its own.
  command
      ->add_option("--request-deadline-s", flags.request_deadline_s,
                   "wall-clock budget of one in-process request, in (0, "
                   "3600] seconds (selpd's setting of the same name)")
      ->type_name("S")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double seconds = 0;
            if (!CLI::detail::lexical_cast(text, seconds) || !(seconds > 0) ||
                seconds > 3600) {
              return "must be a number of seconds in (0, 3600], got " + text;
            }
            return {};
          },
          "(0, 3600]"))
      ->excludes(server);
}

std::shared_ptr<const service::EndpointContext> LocalContext(
    const ServerFlags& flags,
    std::shared_ptr<const service::BackendRegistry> backends) {
  if (backends == nullptr) {
    backends = std::make_shared<const service::BackendRegistry>(
        service::BackendRegistry::WithEmbedded());
  }
  service::EndpointOptions options;
  // Rounded up to whole milliseconds, as selpd does.
  options.deadline = std::chrono::ceil<std::chrono::milliseconds>(
      std::chrono::duration<double>(flags.request_deadline_s));
  return std::make_shared<const service::EndpointContext>(options,
                                                          std::move(backends));
}

Handler LocalOrRemote(const ServerFlags& flags, std::string_view path,
                      std::shared_ptr<const service::EndpointContext> local) {
  const std::string& url = flags.url;
  if (url.empty()) {
    const service::Endpoint* endpoint = service::FindEndpoint("POST", path);
    if (endpoint == nullptr) {
      // A command naming a route the table lacks is a bug of the CLI.
      std::cerr << "selp: internal error: no endpoint POST " << path << "\n";
      std::abort();
    }
    if (local == nullptr) local = LocalContext(flags);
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
