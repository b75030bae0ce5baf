// The registry of hybridgait's built-in models (one folder per model under models/).
#pragma once

#include "hybridgait/core/registry.h"

namespace hybridgait {

// All built-in models, registered by name. Made once, on first use; thread-safe.
const ModelRegistry& BuiltinModels();

}  // namespace hybridgait
