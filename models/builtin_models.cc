#include "builtin_models.h"

#include "bouncing_ball/bouncing_ball.h"
#include "rimless_wheel/rimless_wheel.h"
#include "simplest_walker/simplest_walker.h"

namespace hybridgait {

const ModelRegistry& BuiltinModels() {
  static const ModelRegistry registry = [] {
    ModelRegistry r;
    r.Register("bouncing_ball", MakeBouncingBall);
    r.Register("rimless_wheel", MakeRimlessWheel);
    r.Register("simplest_walker", MakeSimplestWalker);
    return r;
  }();
  return registry;
}

}  // namespace hybridgait
