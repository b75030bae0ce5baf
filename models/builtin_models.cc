#include "builtin_models.h"

#include <utility>

#include "hybridgait/core/errors.h"

#include "actuated_biped/actuated_biped.h"
#include "bouncing_ball/bouncing_ball.h"
#include "bounding_quadruped/bounding_quadruped.h"
#include "compass_gait/compass_gait.h"
#include "passive_biped/passive_biped.h"
#include "rimless_wheel/rimless_wheel.h"
#include "simplest_walker/simplest_walker.h"

namespace hybridgait {

namespace {

ModelRegistry& Registry() {
  static ModelRegistry registry = [] {
    ModelRegistry r;
    r.Register("bouncing_ball", MakeBouncingBall);
    r.Register("rimless_wheel", MakeRimlessWheel);
    r.Register("simplest_walker", MakeSimplestWalker);
    r.Register("passive_biped", MakePassiveBiped);
    r.Register("compass_gait", MakeCompassGait);
    r.Register("bounding_quadruped", MakeBoundingQuadruped);
    r.Register("actuated_biped", MakeActuatedBiped);
    return r;
  }();
  return registry;
}

// The built-ins' names, fixed at start: the names RegisterRuntimeModel refuses.
bool IsBuiltin(const std::string& name) {
  static const ModelRegistry builtins = Registry();
  return builtins.Contains(name);
}

void RefuseBuiltin(const std::string& name) {
  Require(!IsBuiltin(name), "model name '" + name +
                                "' is a built-in model's and cannot be redefined; give the model "
                                "another name");
}

}  // namespace

const ModelRegistry& BuiltinModels() { return Registry(); }

void RegisterRuntimeModel(const std::string& name, ModelFactory factory) {
  RefuseBuiltin(name);
  Registry().Replace(name, std::move(factory));
}

bool UnregisterRuntimeModel(const std::string& name) {
  RefuseBuiltin(name);
  return Registry().Remove(name);
}

}  // namespace hybridgait
