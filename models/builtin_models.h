// The registry of hybridgait's built-in models (one folder per model under models/), and the
// process's registry: the built-in models plus those registered while the process runs (plugins,
// hybridgait/core/plugin_loader.h).
#pragma once

#include <string>

#include "hybridgait/core/registry.h"

namespace hybridgait {

// Registers every built-in model, with its drawing, in `registry`.
void RegisterBuiltinModels(ModelRegistry* registry);

// The built-in models only. Made once, on first use; thread-safe.
const ModelRegistry& BuiltinModels();

// The process's registry: the built-in models and every model registered since. The command line,
// studies and the Python module look models up here. Made once, on first use; thread-safe.
ModelRegistry& Models();

// Models added by a program at run time (models written in Python: python/src/python_model.h),
// in Models() with origin kRuntimeOrigin. RegisterRuntimeModel adds `name` or replaces a runtime
// model of that name; both throw InvalidArgument for the name of a built-in or plugin model.
inline constexpr const char* kRuntimeOrigin = "a model defined at run time";
void RegisterRuntimeModel(const std::string& name, ModelFactory factory);
// Removes a runtime model; false if there is none of that name.
bool UnregisterRuntimeModel(const std::string& name);

}  // namespace hybridgait
