#include "selp/common/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace selp {

spdlog::logger* log() {
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    auto result = std::make_shared<spdlog::logger>("selp", sink);
    result->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
    result->set_level(spdlog::level::info);
    return result;
  }();
  return logger.get();
}

void SetLogLevel(std::string_view level) {
  log()->set_level(spdlog::level::from_str(std::string(level)));
}

}  // namespace selp
