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
// Makes the model a name stands for (a model file's path).
using ModelLoader = std::function<std::unique_ptr<HybridModel>(const std::string& name)>;

class ModelRegistry {
 public:
  // Throws InvalidArgument if `name` is already registered or the factory is empty.
  void Register(const std::string& name, ModelFactory factory);
  // Names that are not registered and end in `suffix` (".toml") are made by `loader` (which
  // throws InvalidArgument if it cannot). Throws InvalidArgument on an empty suffix or loader or a
  // suffix already taken.
  void RegisterLoader(const std::string& suffix, ModelLoader loader);
  // A registered name, or one that a loader takes.
  bool Contains(const std::string& name) const;
  // Throws UnknownName "unknown model 'x'; known: a, b, ...".
  std::unique_ptr<HybridModel> Create(const std::string& name) const;
  std::vector<std::string> Names() const;  // sorted

 private:
  const ModelLoader* LoaderFor(const std::string& name) const;
  std::map<std::string, ModelFactory> factories_;
  std::map<std::string, ModelLoader> loaders_;  // by name suffix
};

}  // namespace hybridgait
