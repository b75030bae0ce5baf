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

bool ModelRegistry::Contains(const std::string& name) const { return factories_.count(name) > 0; }

std::unique_ptr<HybridModel> ModelRegistry::Create(const std::string& name) const {
  const auto it = factories_.find(name);
  if (it == factories_.end()) {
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
