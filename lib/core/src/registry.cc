#include "hybridgait/core/registry.h"

#include "hybridgait/core/errors.h"

namespace hybridgait {

ModelRegistry::ModelRegistry(const ModelRegistry& other) {
  const std::lock_guard<std::mutex> lock(other.mutex_);
  factories_ = other.factories_;
}

void ModelRegistry::Register(const std::string& name, ModelFactory factory) {
  Require(!name.empty(), "ModelRegistry::Register: empty model name");
  Require(static_cast<bool>(factory), "ModelRegistry::Register: empty factory for " + name);
  const std::lock_guard<std::mutex> lock(mutex_);
  Require(factories_.count(name) == 0,
          "ModelRegistry::Register: model '" + name + "' is already registered");
  factories_.emplace(name, std::move(factory));
}

void ModelRegistry::Replace(const std::string& name, ModelFactory factory) {
  Require(!name.empty(), "ModelRegistry::Replace: empty model name");
  Require(static_cast<bool>(factory), "ModelRegistry::Replace: empty factory for " + name);
  ModelFactory old;  // destroyed after the lock is released: it may own a model's resources
  const std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = factories_[name];
  old = std::move(slot);
  slot = std::move(factory);
}

bool ModelRegistry::Remove(const std::string& name) {
  ModelFactory old;
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = factories_.find(name);
  if (it == factories_.end()) return false;
  old = std::move(it->second);
  factories_.erase(it);
  return true;
}

bool ModelRegistry::Contains(const std::string& name) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return factories_.count(name) > 0;
}

std::unique_ptr<HybridModel> ModelRegistry::Create(const std::string& name) const {
  ModelFactory factory;  // called outside the lock: a factory may take its time
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = factories_.find(name);
    if (it != factories_.end()) factory = it->second;
  }
  if (!factory) throw UnknownName("unknown model '" + name + "'; known: " + JoinNames(Names()));
  return factory();
}

std::vector<std::string> ModelRegistry::Names() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& entry : factories_) names.push_back(entry.first);
  return names;
}

}  // namespace hybridgait
