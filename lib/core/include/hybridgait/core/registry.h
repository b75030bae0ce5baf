// The model registry: models by name, each with an optional drawing. hybridgait::models fills one
// with the built-in models (models/builtin_models.h: BuiltinModels(), and Models(), the process's
// registry, which plugins, model files and Python add to while the process runs).
//
// Every member function is thread-safe: lookups share a lock, registration takes it alone. A
// model with a drawing is never replaced or removed, so a drawing returned by Drawing() stays
// valid as long as the registry does; models without one (models written in Python) may be.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <shared_mutex>
#include <string>
#include <vector>

#include "hybridgait/core/drawing.h"
#include "hybridgait/core/model.h"

namespace hybridgait {

using ModelFactory = std::function<std::unique_ptr<HybridModel>()>;
// Makes the model a name stands for (a model file's path).
using ModelLoader = std::function<std::unique_ptr<HybridModel>(const std::string& name)>;

// One model to register: its name, how to make it and, optionally, how to draw it (a drawing
// whose `draw` is null means the model has none).
struct ModelRegistration {
  std::string name;
  ModelFactory factory;
  ModelDrawing drawing;
  std::string origin;  // where it comes from, for messages ("plugin FILE"); empty: built in
};

class ModelRegistry {
 public:
  ModelRegistry() = default;
  ModelRegistry(const ModelRegistry&) = delete;
  ModelRegistry& operator=(const ModelRegistry&) = delete;

  // Throws InvalidArgument if `name` is empty or already registered, or the factory is empty.
  void Register(const std::string& name, ModelFactory factory, const ModelDrawing& drawing = {});
  // All of `models` or, if one of them cannot be registered (as above, or two share a name),
  // none; the message names the model and, for a name taken, where the registered one came from.
  void RegisterAll(std::vector<ModelRegistration> models);
  // Registers `name` without a drawing, or replaces the factory of a model of that name and
  // origin (a model redefined at run time). Throws InvalidArgument if the factory is empty, or a
  // model of that name has a drawing or another origin.
  void Replace(const std::string& name, ModelFactory factory, const std::string& origin);
  // Removes model `name` of that origin; false if there is none. Throws InvalidArgument as
  // Replace for a model with a drawing or another origin.
  bool Remove(const std::string& name, const std::string& origin);
  // Names that are not registered and end in `suffix` (".toml") are made by `loader` (which
  // throws InvalidArgument if it cannot). Throws InvalidArgument on an empty suffix or loader or a
  // suffix already taken.
  void RegisterLoader(const std::string& suffix, ModelLoader loader);
  // A registered name, or one that a loader takes.
  bool Contains(const std::string& name) const;
  // Throws UnknownName "unknown model 'x'; known: a, b, ...". The factory runs outside the lock.
  std::unique_ptr<HybridModel> Create(const std::string& name) const;
  std::vector<std::string> Names() const;  // sorted
  // The drawing of model `name`; nullptr if it has none or is not registered.
  const ModelDrawing* Drawing(const std::string& name) const;
  std::vector<std::string> DrawnNames() const;  // the models with a drawing, sorted
  // Where model `name` came from ("" for a built-in one, "model file 'NAME'" for a name a loader
  // takes); throws UnknownName as Create.
  std::string Origin(const std::string& name) const;

 private:
  struct Entry {
    ModelFactory factory;
    ModelDrawing drawing;
    std::string origin;
  };
  const Entry& Find(const std::string& name) const;  // the lock held by the caller
  const ModelLoader* LoaderFor(const std::string& name) const;  // likewise

  mutable std::shared_mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::map<std::string, ModelLoader> loaders_;  // by name suffix
};

}  // namespace hybridgait
