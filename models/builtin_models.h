// The registry of hybridgait's built-in models (one folder per model under models/), and the
// process's registry: the built-in models plus those registered while the process runs (plugins,
// hybridgait/core/plugin_loader.h).
#pragma once

#include "hybridgait/core/registry.h"

namespace hybridgait {

// Registers every built-in model, with its drawing, in `registry`.
void RegisterBuiltinModels(ModelRegistry* registry);

// The built-in models only. Made once, on first use; thread-safe.
const ModelRegistry& BuiltinModels();

// The process's registry: the built-in models and every model registered since. The command line,
// studies and the Python module look models up here. Made once, on first use; thread-safe.
ModelRegistry& Models();

}  // namespace hybridgait
