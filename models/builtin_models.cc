#include "builtin_models.h"

#include "compass_gait/compass_gait.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait {

const ModelRegistry& BuiltinModels() {
  static const ModelRegistry registry = [] {
    ModelRegistry r;
    r.Register("passive_biped", [] { return std::make_unique<PassiveBiped>(); });
    r.Register("compass_gait", [] { return std::make_unique<CompassGait>(); });
    return r;
  }();
  return registry;
}

}  // namespace hybridgait
