// selpd: the SELP planning daemon.
//
//   selpd [--config FILE] [--host H] [--port P] [--print-config] ...
//
// Configuration precedence: defaults < --config JSON file < SELP_*
// environment variables < flags (server/CONFIG.md). Exit codes: 0 after a
// clean shutdown (SIGINT/SIGTERM), 1 when the server cannot start or fails,
// 2 for invalid configuration or usage.
#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "selp/backends/backend_config.h"
#include "selp/common/allocator.h"
#include "selp/common/log.h"
#include "selp/server/console.h"
#include "selp/server/http_server.h"
#include "selp/server/openapi.h"
#include "selp/service/plan_service.h"

#include "config.h"

namespace selp::server {
namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

int ConfigFailure(const Error& error) {
  std::cerr << "selpd: " << error.message << '\n';
  return kExitUsage;
}

// Waits for SIGINT/SIGTERM (blocked in every thread) and stops the server;
// returns once that happened or `done` is set.
void WaitForSignals(const sigset_t& signals, const std::atomic<bool>& done,
                    HttpServer& server) {
  const timespec period{0, 100'000'000};
  while (!done.load()) {
    const int signal = sigtimedwait(&signals, nullptr, &period);
    if (signal > 0) {
      log()->info("received {}, shutting down", strsignal(signal));
      server.Stop();
      return;
    }
  }
}

int Run(int argc, char** argv) {
  // Block the stop signals before any thread exists, so that all threads
  // inherit the mask and only WaitForSignals() sees them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

  CLI::App app{
      "selpd: the SELP planning service (LTL-constrained robot task planning "
      "over HTTP)"};
  app.set_version_flag("--version", std::string(Version()));
  std::string config_path;
  app.add_option("--config", config_path,
                 "JSON configuration file (keys in server/CONFIG.md)")
      ->type_name("FILE");
  bool print_config = false;
  app.add_flag("--print-config", print_config,
               "print the effective configuration as JSON and exit");
  bool no_console = false;
  app.add_flag("--no-console", no_console,
               "no web console at GET / (same as --console off)");
  std::map<std::string_view, std::string> flag_values;
  std::map<std::string_view, CLI::Option*> flag_options;
  for (const ConfigKey& key : ConfigKeys()) {
    flag_options[key.key] =
        app.add_option(
               std::string(key.flag), flag_values[key.key],
               std::string(key.help) + " (env " + std::string(key.env) + ")")
            ->type_name(std::string(key.value_name));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }

  ServerConfig config;
  if (!config_path.empty()) {
    if (Result<void> r = ApplyConfigFile(config_path, config); !r) {
      return ConfigFailure(r.error());
    }
  }
  if (Result<void> r = ApplyEnvironment(
          [](const char* name) { return std::getenv(name); }, config);
      !r) {
    return ConfigFailure(r.error());
  }
  for (const ConfigKey& key : ConfigKeys()) {
    if (flag_options.at(key.key)->count() == 0) continue;
    if (Result<void> r =
            ApplySetting(key, flag_values.at(key.key), key.flag, config);
        !r) {
      return ConfigFailure(r.error());
    }
  }
  if (no_console) config.console = "off";
  if (print_config) {
    std::cout << ToJson(config).dump(2) << '\n';
    return 0;
  }
  SetLogLevel(config.log_level);
  log()->info("selpd {} starting; config {}", Version(), ToJson(config).dump());

  Result<HttpServerOptions> options = ToHttpServerOptions(config);
  if (!options) return ConfigFailure(options.error());
  HttpServer server(*options);
  auto backends = std::make_shared<service::BackendRegistry>(
      service::BackendRegistry::WithEmbedded());
  if (!config.backends_file.empty()) {
    auto extra = backends::LoadBackendsFile(config.backends_file);
    if (!extra) return ConfigFailure(extra.error());
    for (auto& [name, backend] : *extra) {
      // Learn what the model server supports; on failure the backend tries
      // again on its first call.
      if (auto ready = backend->Prepare(
              StopToken::WithTimeout(std::chrono::seconds(10)));
          !ready) {
        log()->warn("backend {}: {}", name, ready.error().ToString());
      }
      backends->Add(name, std::move(backend));
    }
  }
  AddApiRoutes(server, ToApiOptions(config), std::move(backends));
  AddOpenApiRoute(server);
  if (config.console == "on") AddConsoleRoutes(server);
  const Result<int> port = server.Bind();
  if (!port) {
    log()->error("{}", port.error().ToString());
    return kExitFailure;
  }
  log()->info("listening on {}://{}:{}",
              config.tls_cert_file.empty() ? "http" : "https", config.host,
              *port);

  std::atomic<bool> done{false};
  std::thread signal_thread([&] { WaitForSignals(signals, done, server); });
  const Result<void> served = server.Serve();
  done = true;
  signal_thread.join();
  if (!served) {
    log()->error("{}", served.error().ToString());
    return kExitFailure;
  }
  log()->info("stopped");
  return 0;
}

}  // namespace
}  // namespace selp::server

int main(int argc, char** argv) {
  selp::RetainFreedMemory();
  try {
    return selp::server::Run(argc, argv);
  } catch (const std::exception& e) {
    selp::log()->critical("fatal: {}", e.what());
  } catch (...) {
    selp::log()->critical("fatal: unknown exception");
  }
  return 1;
}
