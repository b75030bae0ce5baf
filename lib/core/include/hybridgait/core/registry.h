// The model registry: models by name. hybridgait::models registers the built-in ones
// (see models/builtin_models.h: BuiltinModels()); applications and users may register their own.
// Every member is thread-safe: models may be added (a model written in Python, registered from
// the interpreter) while other threads create models.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hybridgait/core/model.h"

namespace hybridgait {

using ModelFactory = std::function<std::unique_ptr<HybridModel>()>;

class ModelRegistry {
 public:
  ModelRegistry() = default;
  ModelRegistry(const ModelRegistry& other);
  ModelRegistry& operator=(const ModelRegistry&) = delete;

  // Throws InvalidArgument if `name` is already registered or the factory is empty.
  void Register(const std::string& name, ModelFactory factory);
  // Registers `name`, or replaces the factory registered under it (a model redefined at run time).
  // Throws InvalidArgument if the factory is empty.
  void Replace(const std::string& name, ModelFactory factory);
  // Removes `name`; false if it was not registered.
  bool Remove(const std::string& name);
  bool Contains(const std::string& name) const;
  // Throws UnknownName "unknown model 'x'; known: a, b, ...".
  std::unique_ptr<HybridModel> Create(const std::string& name) const;
  std::vector<std::string> Names() const;  // sorted

 private:
  mutable std::mutex mutex_;
  std::map<std::string, ModelFactory> factories_;
};

}  // namespace hybridgait
