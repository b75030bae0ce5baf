#include "hybridgait/core/registry.h"

#include "hybridgait/core/errors.h"

namespace hybridgait {

void ModelRegistry::Register(const std::string& name, ModelFactory factory) {
  Require(!name.empty(), "ModelRegistry::Register: empty model name");
  Require(static_cast<bool>(factory), "ModelRegistry::Register: empty factory for " + name);
  Require(factories_.count(name) == 0,
          "ModelRegistry::Register: model '" + name + "' is already registered");
  factories_.emplace(name, std::move(factory));
}

void ModelRegistry::RegisterLoader(const std::string& suffix, ModelLoader loader) {
  Require(!suffix.empty(), "ModelRegistry::RegisterLoader: empty suffix");
  Require(static_cast<bool>(loader), "ModelRegistry::RegisterLoader: empty loader for " + suffix);
  Require(loaders_.count(suffix) == 0,
          "ModelRegistry::RegisterLoader: suffix '" + suffix + "' is already taken");
  loaders_.emplace(suffix, std::move(loader));
}

const ModelLoader* ModelRegistry::LoaderFor(const std::string& name) const {
  for (const auto& [suffix, loader] : loaders_) {
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return &loader;
    }
  }
  return nullptr;
}

bool ModelRegistry::Contains(const std::string& name) const {
  return factories_.count(name) > 0 || LoaderFor(name) != nullptr;
}

std::unique_ptr<HybridModel> ModelRegistry::Create(const std::string& name) const {
  const auto it = factories_.find(name);
  if (it == factories_.end()) {
    if (const ModelLoader* loader = LoaderFor(name)) return (*loader)(name);
    throw UnknownName("unknown model '" + name + "'; known: " + JoinNames(Names()));
  }
  return it->second();
}

std::vector<std::string> ModelRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& entry : factories_) names.push_back(entry.first);
  return names;
}

}  // namespace hybridgait
