// The exact Jacobians of CompassGait (ModelImpl's ceres::Jet path), in a translation unit of their own:
// this instantiation costs most of the model's compile time, and every other file that includes
// compass_gait.h skips it (the header declares it extern).
#include "compass_gait/compass_gait.h"
// The double path of the mechanism's generated dynamics (models/codegen/generate_dynamics.cc): in
// this translation unit, which compiles the model's flow and guards, so that it inlines into them.
#ifndef HYBRIDGAIT_GENERATED_OUT_OF_LINE  // sanitizer builds: instrumented, models/CMakeLists.txt
#include "generated_compass_gait_stance.inc"
#endif

namespace hybridgait {

HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(compass_gait::FloatingMechanism, ceres::Jet<double, 4>);
template class ModelImpl<CompassGait, 4, 1>;

}  // namespace hybridgait
