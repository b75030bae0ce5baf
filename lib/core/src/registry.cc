#include "hybridgait/core/registry.h"

#include <mutex>
#include <set>

#include "hybridgait/core/errors.h"

namespace hybridgait {

void ModelRegistry::Register(const std::string& name, ModelFactory factory,
                             const ModelDrawing& drawing) {
  RegisterAll({{name, std::move(factory), drawing, ""}});
}

void ModelRegistry::RegisterAll(std::vector<ModelRegistration> models) {
  std::unique_lock lock(mutex_);
  std::set<std::string> names;
  for (const ModelRegistration& m : models) {
    const std::string from = m.origin.empty() ? "" : " (from " + m.origin + ")";
    Require(!m.name.empty(), "ModelRegistry::Register: empty model name" + from);
    Require(static_cast<bool>(m.factory),
            "ModelRegistry::Register: empty factory for model '" + m.name + "'" + from);
    const auto taken = entries_.find(m.name);
    if (taken != entries_.end()) {
      throw InvalidArgument(
          "model '" + m.name + "'" + from + " is already registered" +
          (taken->second.origin.empty() ? " as a built-in model" : " by " + taken->second.origin) +
          "; give the model another name or load only one of the two");
    }
    Require(names.insert(m.name).second,
            "model '" + m.name + "'" + from + " is registered twice; give each model its own name");
  }
  for (ModelRegistration& m : models) {
    entries_.emplace(m.name, Entry{std::move(m.factory), m.drawing, std::move(m.origin)});
  }
}

namespace {

// Throws unless the existing entry may be replaced or removed by a registration from `origin`.
void RequireReplaceable(const std::string& name, const std::string& entry_origin, bool drawn,
                        const std::string& origin) {
  Require(!drawn && entry_origin == origin,
          "model name '" + name + "' is taken " +
              (entry_origin.empty() ? std::string("by a built-in model") : "by " + entry_origin) +
              " and cannot be redefined; give the model another name");
}

}  // namespace

void ModelRegistry::Replace(const std::string& name, ModelFactory factory,
                            const std::string& origin) {
  Require(!name.empty(), "ModelRegistry::Replace: empty model name");
  Require(static_cast<bool>(factory), "ModelRegistry::Replace: empty factory for model '" + name + "'");
  std::unique_lock lock(mutex_);
  const auto it = entries_.find(name);
  if (it == entries_.end()) {
    entries_.emplace(name, Entry{std::move(factory), ModelDrawing{}, origin});
    return;
  }
  RequireReplaceable(name, it->second.origin, it->second.drawing.draw != nullptr, origin);
  it->second.factory = std::move(factory);
}

bool ModelRegistry::Remove(const std::string& name, const std::string& origin) {
  std::unique_lock lock(mutex_);
  const auto it = entries_.find(name);
  if (it == entries_.end()) return false;
  RequireReplaceable(name, it->second.origin, it->second.drawing.draw != nullptr, origin);
  entries_.erase(it);
  return true;
}

const ModelRegistry::Entry& ModelRegistry::Find(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::vector<std::string> names;
    for (const auto& entry : entries_) names.push_back(entry.first);
    throw UnknownName("unknown model '" + name + "'; known: " + JoinNames(names));
  }
  return it->second;
}

void ModelRegistry::RegisterLoader(const std::string& suffix, ModelLoader loader) {
  Require(!suffix.empty(), "ModelRegistry::RegisterLoader: empty suffix");
  Require(static_cast<bool>(loader), "ModelRegistry::RegisterLoader: empty loader for " + suffix);
  std::unique_lock lock(mutex_);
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
  std::shared_lock lock(mutex_);
  return entries_.count(name) > 0 || LoaderFor(name) != nullptr;
}

std::unique_ptr<HybridModel> ModelRegistry::Create(const std::string& name) const {
  ModelFactory factory;
  {
    std::shared_lock lock(mutex_);
    if (entries_.count(name) == 0) {
      if (const ModelLoader* loader = LoaderFor(name)) {
        const ModelLoader load = *loader;
        lock.unlock();
        return load(name);  // outside the lock, as a factory
      }
    }
    factory = Find(name).factory;
  }
  // Outside the lock: a factory may itself use the registry (a Python class, a model file).
  return factory();
}

std::vector<std::string> ModelRegistry::Names() const {
  std::shared_lock lock(mutex_);
  std::vector<std::string> names;
  for (const auto& entry : entries_) names.push_back(entry.first);
  return names;
}

const ModelDrawing* ModelRegistry::Drawing(const std::string& name) const {
  std::shared_lock lock(mutex_);
  const auto it = entries_.find(name);
  if (it == entries_.end() || it->second.drawing.draw == nullptr) return nullptr;
  return &it->second.drawing;  // map nodes never move and are never removed
}

std::vector<std::string> ModelRegistry::DrawnNames() const {
  std::shared_lock lock(mutex_);
  std::vector<std::string> names;
  for (const auto& entry : entries_) {
    if (entry.second.drawing.draw != nullptr) names.push_back(entry.first);
  }
  return names;
}

std::string ModelRegistry::Origin(const std::string& name) const {
  std::shared_lock lock(mutex_);
  if (entries_.count(name) == 0 && LoaderFor(name) != nullptr) return "model file '" + name + "'";
  return Find(name).origin;
}

}  // namespace hybridgait
