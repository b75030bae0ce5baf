// The registry of hybridgait's built-in models (one folder per model under models/), and of the
// models a program adds at run time (models written in Python: python/src/python_model.h).
#pragma once

#include <string>

#include "hybridgait/core/registry.h"

namespace hybridgait {

// All built-in models and the models added by RegisterRuntimeModel, by name. The built-ins are
// made once, on first use; thread-safe.
const ModelRegistry& BuiltinModels();

// Adds a model under `name`, or replaces one added so before. Throws InvalidArgument if `name`
// is a built-in model's: a built-in cannot be redefined.
void RegisterRuntimeModel(const std::string& name, ModelFactory factory);
// Removes a model added by RegisterRuntimeModel; false if there is none of that name. Throws
// InvalidArgument for a built-in's name.
bool UnregisterRuntimeModel(const std::string& name);

}  // namespace hybridgait
