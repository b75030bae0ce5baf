// The exact Jacobians of BoundingQuadruped (ModelImpl's ceres::Jet path), in a translation unit of their own:
// this instantiation costs most of the model's compile time, and every other file that includes
// bounding_quadruped.h skips it (the header declares it extern).
#include "bounding_quadruped/bounding_quadruped.h"
// The double path of the mechanism's generated dynamics (models/codegen/generate_dynamics.cc): in
// this translation unit, which compiles the model's flow and guards, so that it inlines into them.
#ifndef HYBRIDGAIT_GENERATED_OUT_OF_LINE  // sanitizer builds: instrumented, models/CMakeLists.txt
#include "generated_bounding_quadruped.inc"
#endif

namespace hybridgait {

HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(bounding_quadruped::Mechanism, ceres::Jet<double, 16>);
HYBRIDGAIT_INSTANTIATE_MULTIBODY_CONSTRAINED_DYNAMICS(bounding_quadruped::Mechanism, ceres::Jet<double, 16>);
template class ModelImpl<BoundingQuadruped, 16, 9>;

}  // namespace hybridgait
