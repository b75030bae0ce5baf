// The exact Jacobians of PassiveBiped (ModelImpl's ceres::Jet path), in a translation unit of their own:
// this instantiation costs most of the model's compile time, and every other file that includes
// passive_biped.h skips it (the header declares it extern).
#include "passive_biped/passive_biped.h"
// The double path of the mechanism's generated dynamics (models/codegen/generate_dynamics.cc): in
// this translation unit, which compiles the model's flow and guards, so that it inlines into them.
#ifndef HYBRIDGAIT_GENERATED_OUT_OF_LINE  // sanitizer builds: instrumented, models/CMakeLists.txt
#include "generated_passive_biped_stance.inc"
#endif

namespace hybridgait {

HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(passive_biped::FloatingMechanism, ceres::Jet<double, 4>);
template class ModelImpl<PassiveBiped, 4, 1>;

}  // namespace hybridgait
