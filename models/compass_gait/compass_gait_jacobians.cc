// The exact Jacobians of CompassGait (ModelImpl's ceres::Jet path), in a translation unit of their own:
// this instantiation costs most of the model's compile time, and every other file that includes
// compass_gait.h skips it (the header declares it extern).
#include "compass_gait/compass_gait.h"

namespace hybridgait {

template class ModelImpl<CompassGait, 4, 1>;

}  // namespace hybridgait
