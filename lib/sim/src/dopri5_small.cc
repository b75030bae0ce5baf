// The Dormand-Prince 5(4) integrator for 2, 4 and 6 states, compiled without auto-vectorisation
// (lib/sim/CMakeLists.txt; why: dopri5_integrator.h).
#include <memory>

#include "dopri5_integrator.h"

namespace hybridgait::dopri5_internal {

std::unique_ptr<Integrator> MakeSmallDopri5Integrator(const Integrator::Problem& problem,
                                                      const SimulatorOptions& options) {
  switch (problem.ny) {
    case 2: return std::make_unique<Dopri5Integrator<2>>(problem, options);
    case 4: return std::make_unique<Dopri5Integrator<4>>(problem, options);
    case 6: return std::make_unique<Dopri5Integrator<6>>(problem, options);
    default: return nullptr;
  }
}

}  // namespace hybridgait::dopri5_internal
