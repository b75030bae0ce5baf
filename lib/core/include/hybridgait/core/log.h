// The library's one named logger ("hybridgait"). The library never configures sinks or levels;
// applications do. Never log inside a right-hand side or event function.
#pragma once

#include <memory>

#include <spdlog/spdlog.h>

namespace hybridgait {

// The "hybridgait" logger; created on first use with spdlog's default sink if the application has
// not registered one of that name.
spdlog::logger& Logger();

}  // namespace hybridgait
