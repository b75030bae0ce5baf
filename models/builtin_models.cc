#include "builtin_models.h"

namespace hybridgait {

const ModelRegistry& BuiltinModels() {
  static const ModelRegistry registry = [] {
    ModelRegistry r;
    return r;
  }();
  return registry;
}

}  // namespace hybridgait
