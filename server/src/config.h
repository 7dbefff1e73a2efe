// selpd's configuration: one aggregate with defaults, filled from a JSON
// file (--config), then SELP_* environment variables, then command-line
// flags, each layer overriding the previous one. Parsing is strict: unknown
// keys, wrong types and out-of-range values are errors whose message says
// where (file and JSON pointer, variable name or flag). server/CONFIG.md
// documents every key; keep the two in sync.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "selp/common/error.h"
#include "selp/server/api_routes.h"
#include "selp/server/http_server.h"

namespace selp::server {

struct ServerConfig {
  std::string host{"127.0.0.1"};
  int port{8080};
  int http_threads{8};
  std::uint64_t max_body_bytes{std::uint64_t{16} << 20};
  std::uint64_t max_buffered_body_bytes{std::uint64_t{256} << 20};
  double read_timeout_s{5.0};
  double write_timeout_s{5.0};
  double keep_alive_timeout_s{5.0};
  double head_timeout_s{10.0};
  double body_timeout_s{60.0};
  double shutdown_grace_s{10.0};
  int listen_backlog{1024};
  int max_connections{4096};
  std::string log_level{"info"};
  double request_deadline_s{30.0};
  int max_in_flight{0};  // 0: 4 x http_threads
  std::uint64_t max_automaton_states{1'000'000};
  int automaton_cache_entries{1024};
  std::uint64_t max_automaton_bytes{std::uint64_t{128} << 20};
  std::uint64_t automaton_cache_bytes{std::uint64_t{256} << 20};
  std::uint64_t max_response_bytes{std::uint64_t{64} << 20};
  std::string backends_file;  // empty: the embedded backends only
  std::string api_key_file;   // empty: no authentication
  std::string tls_cert_file;  // both TLS files empty: plain HTTP
  std::string tls_key_file;
  std::string console{"on"};  // "off": no web console at GET /
};

// One configurable setting, under its three names.
struct ConfigKey {
  std::string_view key;   // JSON key, e.g. "max_body_bytes"
  std::string_view env;   // environment variable, e.g. "SELP_MAX_BODY_BYTES"
  std::string_view flag;  // command-line flag, e.g. "--max-body-bytes"
  std::string_view value_name;  // e.g. "BYTES", for --help
  std::string_view help;
};

// Every setting, in documentation order.
const std::vector<ConfigKey>& ConfigKeys();

// Applies the JSON object in `text` (read from `source`, used in messages).
[[nodiscard]] Result<void> ApplyConfigJson(std::string_view text,
                                           std::string_view source,
                                           ServerConfig& config);

// Reads and applies the JSON file at `path`.
[[nodiscard]] Result<void> ApplyConfigFile(const std::string& path,
                                           ServerConfig& config);

// Applies every SELP_* variable that `getenv` returns a value for.
using GetEnv = std::function<const char*(const char*)>;
[[nodiscard]] Result<void> ApplyEnvironment(const GetEnv& getenv,
                                            ServerConfig& config);

// Applies one setting given as text, e.g. a flag's value; `where` names the
// source in messages (e.g. "--port").
[[nodiscard]] Result<void> ApplySetting(const ConfigKey& key,
                                        std::string_view value,
                                        std::string_view where,
                                        ServerConfig& config);

// The effective configuration as JSON (it holds no secrets yet).
nlohmann::json ToJson(const ServerConfig& config);

// The transport options. Reads the API key file, if one is configured: one
// key per line, blank lines and lines starting with '#' ignored.
[[nodiscard]] Result<HttpServerOptions> ToHttpServerOptions(
    const ServerConfig& config);

// The API's limits and deadline.
ApiOptions ToApiOptions(const ServerConfig& config);

}  // namespace selp::server
