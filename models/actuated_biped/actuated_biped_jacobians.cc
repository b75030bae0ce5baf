// The exact Jacobians of ActuatedBiped (ModelImpl's ceres::Jet path), in a translation unit of their own:
// this instantiation costs most of the model's compile time, and every other file that includes
// actuated_biped.h skips it (the header declares it extern).
#include "actuated_biped/actuated_biped.h"
// The double path of the mechanism's generated dynamics (models/codegen/generate_dynamics.cc): in
// this translation unit, which compiles the model's flow and guards, so that it inlines into them.
#ifndef HYBRIDGAIT_GENERATED_OUT_OF_LINE  // sanitizer builds: instrumented, models/CMakeLists.txt
#include "generated_actuated_biped_stance.inc"
#endif

namespace hybridgait {

HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(passive_biped::FloatingMechanism, ceres::Jet<double, 6>);
template class ModelImpl<ActuatedBiped, 6, 2>;

}  // namespace hybridgait
