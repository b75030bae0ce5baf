#include "builtin_models.h"

#include "actuated_biped/actuated_biped.h"
#include "bouncing_ball/bouncing_ball.h"
#include "bounding_quadruped/bounding_quadruped.h"
#include "compass_gait/compass_gait.h"
#include "hybridgait/modelfile/model_file.h"
#include "passive_biped/passive_biped.h"
#include "rimless_wheel/rimless_wheel.h"
#include "simplest_walker/simplest_walker.h"

namespace hybridgait {

const ModelRegistry& BuiltinModels() {
  static const ModelRegistry registry = [] {
    ModelRegistry r;
    r.Register("bouncing_ball", MakeBouncingBall);
    r.Register("rimless_wheel", MakeRimlessWheel);
    r.Register("simplest_walker", MakeSimplestWalker);
    r.Register("passive_biped", MakePassiveBiped);
    r.Register("compass_gait", MakeCompassGait);
    r.Register("bounding_quadruped", MakeBoundingQuadruped);
    r.Register("actuated_biped", MakeActuatedBiped);
    modelfile::RegisterModelFileLoader(&r);  // a path ending in .toml is a model file
    return r;
  }();
  return registry;
}

}  // namespace hybridgait
