#include "hybridgait/core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace hybridgait {

spdlog::logger& Logger() {
  static std::shared_ptr<spdlog::logger> logger = [] {
    if (auto existing = spdlog::get("hybridgait")) return existing;
    auto created = spdlog::stderr_color_mt("hybridgait");
    created->set_level(spdlog::level::warn);
    return created;
  }();
  return *logger;
}

}  // namespace hybridgait
