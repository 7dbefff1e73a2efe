/// @file
/// The one logging entry point of the project: `selp::log()->info(...)`,
/// fmt-style, backed by spdlog. Libraries log; they never print.
#pragma once

#include <memory>
#include <string_view>

#include <spdlog/logger.h>

namespace selp {

/// The process-wide logger (stderr by default). Thread safety: spdlog
/// loggers are thread-safe; replacing the logger is not meant to race with
/// logging (do it at start-up).
spdlog::logger* log();

/// Sets the level by spdlog name ("trace", "debug", "info", "warn", "error",
/// "critical", "off"); unknown names mean "off", as in spdlog.
void SetLogLevel(std::string_view level);

}  // namespace selp
