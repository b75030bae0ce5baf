// The model registry: models by name. hybridgait::models registers the built-in ones
// (see models/registry.h: BuiltinModels()); applications and users may register their own.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hybridgait/core/model.h"

namespace hybridgait {

using ModelFactory = std::function<std::unique_ptr<HybridModel>()>;

class ModelRegistry {
 public:
  // Throws InvalidArgument if `name` is already registered or the factory is empty.
  void Register(const std::string& name, ModelFactory factory);
  bool Contains(const std::string& name) const;
  // Throws UnknownName "unknown model 'x'; known: a, b, ...".
  std::unique_ptr<HybridModel> Create(const std::string& name) const;
  std::vector<std::string> Names() const;  // sorted

 private:
  std::map<std::string, ModelFactory> factories_;
};

}  // namespace hybridgait
