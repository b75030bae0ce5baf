#include "builtin_models.h"

#include <utility>

#include "actuated_biped/actuated_biped.h"
#include "bouncing_ball/bouncing_ball.h"
#include "bounding_quadruped/bounding_quadruped.h"
#include "compass_gait/compass_gait.h"
#include "drawings.h"
#include "hybridgait/modelfile/model_file.h"
#include "passive_biped/passive_biped.h"
#include "rimless_wheel/rimless_wheel.h"
#include "simplest_walker/simplest_walker.h"

namespace hybridgait {

void RegisterBuiltinModels(ModelRegistry* registry) {
  const std::pair<const char*, ModelFactory> models[] = {
      {"bouncing_ball", MakeBouncingBall},   {"rimless_wheel", MakeRimlessWheel},
      {"simplest_walker", MakeSimplestWalker}, {"passive_biped", MakePassiveBiped},
      {"compass_gait", MakeCompassGait},     {"bounding_quadruped", MakeBoundingQuadruped},
      {"actuated_biped", MakeActuatedBiped},
  };
  std::vector<ModelRegistration> all;
  for (const auto& [name, factory] : models) {
    const ModelDrawing* drawing = FindDrawing(name);
    all.push_back({name, factory, drawing != nullptr ? *drawing : ModelDrawing{}, ""});
  }
  registry->RegisterAll(std::move(all));
  modelfile::RegisterModelFileLoader(registry);  // a path ending in .toml is a model file
}

const ModelRegistry& BuiltinModels() {
  static const ModelRegistry* const registry = [] {
    auto* r = new ModelRegistry();  // never destroyed: used until the process ends
    RegisterBuiltinModels(r);
    return r;
  }();
  return *registry;
}

ModelRegistry& Models() {
  static ModelRegistry* const registry = [] {
    auto* r = new ModelRegistry();  // never destroyed: plugins' factories live as long
    RegisterBuiltinModels(r);
    return r;
  }();
  return *registry;
}

void RegisterRuntimeModel(const std::string& name, ModelFactory factory) {
  Models().Replace(name, std::move(factory), kRuntimeOrigin);
}

bool UnregisterRuntimeModel(const std::string& name) {
  return Models().Remove(name, kRuntimeOrigin);
}

}  // namespace hybridgait
