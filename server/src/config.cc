#include "config.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <variant>

#include <nlohmann/json.hpp>

namespace selp::server {
namespace {

using Json = nlohmann::json;

struct IntField {
  int ServerConfig::*member;
  long long min;
  long long max;
};
struct SizeField {
  std::uint64_t ServerConfig::*member;
  std::uint64_t min;
  std::uint64_t max;
};
struct SecondsField {
  double ServerConfig::*member;
  double max;  // values must be > 0 and <= max
};
struct StringField {
  std::string ServerConfig::*member;
  std::vector<std::string_view> allowed;  // empty: any non-empty string
};
using FieldKind = std::variant<IntField, SizeField, SecondsField, StringField>;

struct Field {
  ConfigKey key;
  FieldKind kind;
};

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = {
      {{"host", "SELP_HOST", "--host", "HOST",
        "address to listen on; 0.0.0.0 for all interfaces"},
       StringField{&ServerConfig::host, {}}},
      {{"port", "SELP_PORT", "--port", "PORT", "TCP port; 0 picks a free one"},
       IntField{&ServerConfig::port, 0, 65535}},
      {{"http_threads", "SELP_HTTP_THREADS", "--http-threads", "N",
        "compute workers running POST requests"},
       IntField{&ServerConfig::http_threads, 1, 1024}},
      {{"max_body_bytes", "SELP_MAX_BODY_BYTES", "--max-body-bytes", "BYTES",
        "largest accepted request body in bytes (larger: 413)"},
       SizeField{&ServerConfig::max_body_bytes, 1, std::uint64_t{1} << 40}},
      {{"max_buffered_body_bytes", "SELP_MAX_BUFFERED_BODY_BYTES",
        "--max-buffered-body-bytes", "BYTES",
        "request bodies held at once in bytes (past it: 503)"},
       SizeField{&ServerConfig::max_buffered_body_bytes, 1,
                 std::uint64_t{1} << 40}},
      {{"read_timeout_s", "SELP_READ_TIMEOUT_S", "--read-timeout-s", "SECONDS",
        "seconds to wait for request data"},
       SecondsField{&ServerConfig::read_timeout_s, 3600}},
      {{"write_timeout_s", "SELP_WRITE_TIMEOUT_S", "--write-timeout-s",
        "SECONDS", "seconds to wait while sending a response"},
       SecondsField{&ServerConfig::write_timeout_s, 3600}},
      {{"keep_alive_timeout_s", "SELP_KEEP_ALIVE_TIMEOUT_S",
        "--keep-alive-timeout-s", "SECONDS",
        "seconds an idle keep-alive connection stays open (whole seconds)"},
       SecondsField{&ServerConfig::keep_alive_timeout_s, 3600}},
      {{"head_timeout_s", "SELP_HEAD_TIMEOUT_S", "--head-timeout-s", "SECONDS",
        "seconds to receive a whole request head (past it: 408)"},
       SecondsField{&ServerConfig::head_timeout_s, 3600}},
      {{"body_timeout_s", "SELP_BODY_TIMEOUT_S", "--body-timeout-s", "SECONDS",
        "seconds to receive a whole request body (past it: 408)"},
       SecondsField{&ServerConfig::body_timeout_s, 3600}},
      {{"shutdown_grace_s", "SELP_SHUTDOWN_GRACE_S", "--shutdown-grace-s",
        "SECONDS",
        "seconds requests in flight may finish after SIGTERM/SIGINT"},
       SecondsField{&ServerConfig::shutdown_grace_s, 3600}},
      {{"listen_backlog", "SELP_LISTEN_BACKLOG", "--listen-backlog", "N",
        "connections the kernel queues before they are accepted"},
       IntField{&ServerConfig::listen_backlog, 1, 65535}},
      {{"max_connections", "SELP_MAX_CONNECTIONS", "--max-connections", "N",
        "open connections (more are closed at once)"},
       IntField{&ServerConfig::max_connections, 1, 1'000'000}},
      {{"log_level", "SELP_LOG_LEVEL", "--log-level", "LEVEL",
        "trace, debug, info, warn, error, critical or off"},
       StringField{
           &ServerConfig::log_level,
           {"trace", "debug", "info", "warn", "error", "critical", "off"}}},
      {{"request_deadline_s", "SELP_REQUEST_DEADLINE_S", "--request-deadline-s",
        "SECONDS",
        "wall-clock budget of one request's computation (past it: 504)"},
       SecondsField{&ServerConfig::request_deadline_s, 3600}},
      {{"max_in_flight", "SELP_MAX_IN_FLIGHT", "--max-in-flight", "N",
        "most POST requests running or queued (more: 429); 0 = 4 x "
        "http_threads"},
       IntField{&ServerConfig::max_in_flight, 0, 1'000'000}},
      {{"max_automaton_states", "SELP_MAX_AUTOMATON_STATES",
        "--max-automaton-states", "N",
        "most states of any automaton a request builds (more: 400)"},
       SizeField{&ServerConfig::max_automaton_states, 1,
                 std::uint64_t{1} << 32}},
      {{"automaton_cache_entries", "SELP_AUTOMATON_CACHE_ENTRIES",
        "--automaton-cache-entries", "N",
        "automata kept for reuse across requests (0: no cache)"},
       IntField{&ServerConfig::automaton_cache_entries, 0, 1'000'000}},
      {{"max_automaton_bytes", "SELP_MAX_AUTOMATON_BYTES",
        "--max-automaton-bytes", "BYTES",
        "most bytes of one automaton's transition table (more: 400)"},
       SizeField{&ServerConfig::max_automaton_bytes, 1024,
                 std::uint64_t{1} << 40}},
      {{"automaton_cache_bytes", "SELP_AUTOMATON_CACHE_BYTES",
        "--automaton-cache-bytes", "BYTES",
        "bytes the automaton cache may hold (least recently used evicted)"},
       SizeField{&ServerConfig::automaton_cache_bytes, 0,
                 std::uint64_t{1} << 40}},
      {{"max_response_bytes", "SELP_MAX_RESPONSE_BYTES", "--max-response-bytes",
        "BYTES", "largest /automaton answer in bytes (more: 400)"},
       SizeField{&ServerConfig::max_response_bytes, 1024,
                 std::uint64_t{1} << 40}},
      {{"backends_file", "SELP_BACKENDS_FILE", "--backends-file", "FILE",
        "JSON file of model backends (llamacpp, openai) besides the "
        "embedded ones"},
       StringField{&ServerConfig::backends_file, {}}},
      {{"api_key_file", "SELP_API_KEY_FILE", "--api-key-file", "FILE",
        "file of accepted bearer API keys, one per line (unset: no auth)"},
       StringField{&ServerConfig::api_key_file, {}}},
      {{"tls_cert_file", "SELP_TLS_CERT_FILE", "--tls-cert-file", "FILE",
        "PEM certificate chain; with tls_key_file, serve HTTPS"},
       StringField{&ServerConfig::tls_cert_file, {}}},
      {{"tls_key_file", "SELP_TLS_KEY_FILE", "--tls-key-file", "FILE",
        "PEM private key of tls_cert_file"},
       StringField{&ServerConfig::tls_key_file, {}}},
      {{"console", "SELP_CONSOLE", "--console", "on|off",
        "serve the web console at GET / (--no-console: off)"},
       StringField{&ServerConfig::console, {"on", "off"}}},
  };
  return fields;
}

Error ConfigError(std::string reason, std::string_view where,
                  std::string_view pointer, const std::string& what) {
  std::string message(where);
  if (!pointer.empty()) message += std::string(": ") + std::string(pointer);
  message += ": " + what;
  return Error{ErrorCode::kInvalidArgument,
               message,
               std::move(reason),
               {{std::string(pointer), what, std::nullopt}}};
}

std::string JoinAllowed(const std::vector<std::string_view>& allowed) {
  std::string out;
  for (std::string_view a : allowed) {
    if (!out.empty()) out += ", ";
    out += a;
  }
  return out;
}

// "<value> is outside [low, high]<unit>".
template <class T, class Bound>
std::string Outside(T value, char open, Bound low, Bound high, char close,
                    std::string_view unit = "") {
  std::ostringstream out;
  out << value << " is outside " << open << low << ", " << high << close
      << unit;
  return out.str();
}

// Parsed but not yet range-checked values.
using Value = std::variant<long long, std::uint64_t, double, std::string>;

Result<void> Store(const Field& field, const Value& value,
                   std::string_view where, std::string_view pointer,
                   ServerConfig& config) {
  auto out_of_range = [&](const std::string& what) {
    return Unexpected(ConfigError("config.out_of_range", where, pointer, what));
  };
  return std::visit(
      [&](const auto& kind) -> Result<void> {
        using Kind = std::decay_t<decltype(kind)>;
        if constexpr (std::is_same_v<Kind, IntField>) {
          const long long v = std::get<long long>(value);
          if (v < kind.min || v > kind.max) {
            return out_of_range(Outside(v, '[', kind.min, kind.max, ']'));
          }
          config.*kind.member = static_cast<int>(v);
        } else if constexpr (std::is_same_v<Kind, SizeField>) {
          const std::uint64_t v = std::get<std::uint64_t>(value);
          if (v < kind.min || v > kind.max) {
            return out_of_range(Outside(v, '[', kind.min, kind.max, ']'));
          }
          config.*kind.member = v;
        } else if constexpr (std::is_same_v<Kind, SecondsField>) {
          const double v = std::get<double>(value);
          if (!(v > 0 && v <= kind.max)) {
            return out_of_range(
                Outside(v, '(', 0.0, kind.max, ']', " seconds"));
          }
          config.*kind.member = v;
        } else {
          const std::string& v = std::get<std::string>(value);
          if (kind.allowed.empty()
                  ? v.empty()
                  : std::find(kind.allowed.begin(), kind.allowed.end(), v) ==
                        kind.allowed.end()) {
            std::ostringstream what;
            if (kind.allowed.empty()) {
              what << "must not be empty";
            } else {
              what << "'" << v << "' is not one of "
                   << JoinAllowed(kind.allowed);
            }
            return out_of_range(what.str());
          }
          config.*kind.member = v;
        }
        return {};
      },
      field.kind);
}

const char* TypeName(const Json& json) { return json.type_name(); }

Result<Value> FromJson(const Field& field, const Json& json,
                       std::string_view where, std::string_view pointer) {
  auto wrong_type = [&](std::string_view expected) {
    return Unexpected(ConfigError(
        "config.wrong_type", where, pointer,
        "expected " + std::string(expected) + ", got " + TypeName(json)));
  };
  return std::visit(
      [&](const auto& kind) -> Result<Value> {
        using Kind = std::decay_t<decltype(kind)>;
        if constexpr (std::is_same_v<Kind, IntField>) {
          if (!json.is_number_integer()) return wrong_type("an integer");
          if (json.is_number_unsigned() &&
              json.get<std::uint64_t>() >
                  static_cast<std::uint64_t>(
                      std::numeric_limits<long long>::max())) {
            return Value{std::numeric_limits<long long>::max()};
          }
          return Value{json.get<long long>()};
        } else if constexpr (std::is_same_v<Kind, SizeField>) {
          if (!json.is_number_integer()) return wrong_type("an integer");
          if (!json.is_number_unsigned() && json.get<long long>() < 0) {
            return Unexpected(ConfigError(
                "config.out_of_range", where, pointer,
                Outside(json.get<long long>(), '[', kind.min, kind.max, ']')));
          }
          return Value{json.get<std::uint64_t>()};
        } else if constexpr (std::is_same_v<Kind, SecondsField>) {
          if (!json.is_number()) return wrong_type("a number of seconds");
          return Value{json.get<double>()};
        } else {
          if (!json.is_string()) return wrong_type("a string");
          return Value{json.get<std::string>()};
        }
      },
      field.kind);
}

Result<Value> FromText(const Field& field, std::string_view text,
                       std::string_view where) {
  auto wrong_type = [&](std::string_view expected) {
    return Unexpected(ConfigError("config.wrong_type", where, "",
                                  "expected " + std::string(expected) +
                                      ", got '" + std::string(text) + "'"));
  };
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  return std::visit(
      [&](const auto& kind) -> Result<Value> {
        using Kind = std::decay_t<decltype(kind)>;
        if constexpr (std::is_same_v<Kind, IntField>) {
          long long v = 0;
          auto [ptr, ec] = std::from_chars(begin, end, v);
          if (text.empty() || ec != std::errc() || ptr != end) {
            return wrong_type("an integer");
          }
          return Value{v};
        } else if constexpr (std::is_same_v<Kind, SizeField>) {
          std::uint64_t v = 0;
          auto [ptr, ec] = std::from_chars(begin, end, v);
          if (text.empty() || ec != std::errc() || ptr != end) {
            return wrong_type("a non-negative integer");
          }
          return Value{v};
        } else if constexpr (std::is_same_v<Kind, SecondsField>) {
          double v = 0;
          auto [ptr, ec] = std::from_chars(begin, end, v);
          if (text.empty() || ec != std::errc() || ptr != end ||
              !std::isfinite(v)) {
            return wrong_type("a number of seconds");
          }
          return Value{v};
        } else {
          return Value{std::string(text)};
        }
      },
      field.kind);
}

const Field* FindField(std::string_view key) {
  for (const Field& field : Fields()) {
    if (field.key.key == key) return &field;
  }
  return nullptr;
}

std::string KnownKeys() {
  std::string out;
  for (const Field& field : Fields()) {
    if (!out.empty()) out += ", ";
    out += field.key.key;
  }
  return out;
}

std::chrono::milliseconds Millis(double seconds) {
  return std::chrono::milliseconds(
      static_cast<long long>(std::ceil(seconds * 1000.0)));
}

}  // namespace

const std::vector<ConfigKey>& ConfigKeys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> out;
    for (const Field& field : Fields()) out.push_back(field.key);
    return out;
  }();
  return keys;
}

Result<void> ApplyConfigJson(std::string_view text, std::string_view source,
                             ServerConfig& config) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L,
    // column C: ..."; keep the located part.
    std::string what = e.what();
    if (const auto pos = what.find("] "); pos != std::string::npos) {
      what = what.substr(pos + 2);
    }
    return Unexpected(ConfigError("config.syntax", source, "", what));
  }
  if (!json.is_object()) {
    return Unexpected(ConfigError(
        "config.wrong_type", source, "",
        std::string("expected a JSON object, got ") + TypeName(json)));
  }
  for (const auto& [key, value] : json.items()) {
    const std::string pointer = Json::json_pointer("/" + key).to_string();
    const Field* field = FindField(key);
    if (field == nullptr) {
      return Unexpected(ConfigError("config.unknown_key", source, pointer,
                                    "unknown key; known keys: " + KnownKeys()));
    }
    Result<Value> parsed = FromJson(*field, value, source, pointer);
    if (!parsed) return Unexpected(parsed.error());
    Result<void> stored = Store(*field, *parsed, source, pointer, config);
    if (!stored) return stored;
  }
  return {};
}

Result<void> ApplyConfigFile(const std::string& path, ServerConfig& config) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Unexpected(
        ConfigError("config.unreadable", path, "", "cannot open the file"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ApplyConfigJson(text.str(), path, config);
}

Result<void> ApplyEnvironment(const GetEnv& getenv, ServerConfig& config) {
  for (const Field& field : Fields()) {
    const std::string name(field.key.env);
    const char* value = getenv(name.c_str());
    if (value == nullptr) continue;
    Result<void> applied = ApplySetting(field.key, value, name, config);
    if (!applied) return applied;
  }
  return {};
}

Result<void> ApplySetting(const ConfigKey& key, std::string_view value,
                          std::string_view where, ServerConfig& config) {
  const Field* field = FindField(key.key);
  if (field == nullptr) {
    return Unexpected(
        ConfigError("config.unknown_key", where, "", "unknown setting"));
  }
  Result<Value> parsed = FromText(*field, value, where);
  if (!parsed) return Unexpected(parsed.error());
  return Store(*field, *parsed, where, "", config);
}

nlohmann::json ToJson(const ServerConfig& config) {
  return {
      {"host", config.host},
      {"port", config.port},
      {"http_threads", config.http_threads},
      {"max_body_bytes", config.max_body_bytes},
      {"max_buffered_body_bytes", config.max_buffered_body_bytes},
      {"read_timeout_s", config.read_timeout_s},
      {"write_timeout_s", config.write_timeout_s},
      {"keep_alive_timeout_s", config.keep_alive_timeout_s},
      {"head_timeout_s", config.head_timeout_s},
      {"body_timeout_s", config.body_timeout_s},
      {"shutdown_grace_s", config.shutdown_grace_s},
      {"listen_backlog", config.listen_backlog},
      {"max_connections", config.max_connections},
      {"log_level", config.log_level},
      {"request_deadline_s", config.request_deadline_s},
      {"max_in_flight", config.max_in_flight},
      {"max_automaton_states", config.max_automaton_states},
      {"automaton_cache_entries", config.automaton_cache_entries},
      {"max_automaton_bytes", config.max_automaton_bytes},
      {"automaton_cache_bytes", config.automaton_cache_bytes},
      {"max_response_bytes", config.max_response_bytes},
      // Paths only: the keys themselves are never printed or logged.
      {"backends_file", config.backends_file},
      {"api_key_file", config.api_key_file},
      {"tls_cert_file", config.tls_cert_file},
      {"tls_key_file", config.tls_key_file},
      {"console", config.console},
  };
}

Result<HttpServerOptions> ToHttpServerOptions(const ServerConfig& config) {
  HttpServerOptions options;
  if (config.tls_cert_file.empty() != config.tls_key_file.empty()) {
    return Unexpected(ConfigError(
        "config.tls_incomplete", "configuration",
        config.tls_cert_file.empty() ? "/tls_cert_file" : "/tls_key_file",
        "TLS needs both tls_cert_file and tls_key_file"));
  }
  options.tls_cert_file = config.tls_cert_file;
  options.tls_key_file = config.tls_key_file;
  if (!config.api_key_file.empty()) {
    std::ifstream in(config.api_key_file);
    if (!in) {
      return Unexpected(ConfigError("config.unreadable", config.api_key_file,
                                    "", "cannot read the API key file"));
    }
    std::string line;
    while (std::getline(in, line)) {
      while (!line.empty() &&
             std::isspace(static_cast<unsigned char>(line.back()))) {
        line.pop_back();
      }
      const std::size_t start = line.find_first_not_of(" \t");
      if (start == std::string::npos || line[start] == '#') continue;
      options.api_keys.push_back(line.substr(start));
    }
    if (options.api_keys.empty()) {
      return Unexpected(ConfigError("config.no_api_keys", config.api_key_file,
                                    "", "the API key file holds no keys"));
    }
  }
  options.host = config.host;
  options.port = config.port;
  options.http_threads = config.http_threads;
  options.max_body_bytes = static_cast<std::size_t>(config.max_body_bytes);
  options.max_buffered_body_bytes = config.max_buffered_body_bytes;
  options.read_timeout = Millis(config.read_timeout_s);
  options.write_timeout = Millis(config.write_timeout_s);
  options.keep_alive_timeout = Millis(config.keep_alive_timeout_s);
  options.head_timeout = Millis(config.head_timeout_s);
  options.body_timeout = Millis(config.body_timeout_s);
  options.shutdown_grace = Millis(config.shutdown_grace_s);
  options.listen_backlog = config.listen_backlog;
  options.max_connections = static_cast<std::size_t>(config.max_connections);
  options.max_in_flight =
      config.max_in_flight > 0 ? config.max_in_flight : 4 * config.http_threads;
  return options;
}

ApiOptions ToApiOptions(const ServerConfig& config) {
  ApiOptions options;
  options.deadline = Millis(config.request_deadline_s);
  options.automaton_cache_entries =
      static_cast<std::size_t>(config.automaton_cache_entries);
  options.limits.ltl.budget.max_states =
      static_cast<std::size_t>(config.max_automaton_states);
  options.limits.ltl.budget.max_table_bytes =
      static_cast<std::size_t>(config.max_automaton_bytes);
  options.limits.ltl.max_response_bytes =
      static_cast<std::size_t>(config.max_response_bytes);
  options.automaton_cache_bytes =
      static_cast<std::size_t>(config.automaton_cache_bytes);
  return options;
}

}  // namespace selp::server
