// The Dormand-Prince 5(4) integrator for large systems, and the factory (dopri5_integrator.h).
#include <memory>

#include "dopri5_integrator.h"
#include "hybridgait/sim/integrator.h"

namespace hybridgait {

std::unique_ptr<Integrator> MakeDopri5Integrator(const Integrator::Problem& problem,
                                                 const SimulatorOptions& options, bool any_size) {
  using dopri5_internal::Dopri5Integrator;
  if (any_size) return std::make_unique<Dopri5Integrator<0>>(problem, options);
  // Fixed-size variants for the state counts of the built-in models (and 20: a 4-state model's
  // state with its 4 x 4 sensitivities, the exact stride derivatives' system).
  if (auto small = dopri5_internal::MakeSmallDopri5Integrator(problem, options)) return small;
  switch (problem.ny) {
    case 16: return std::make_unique<Dopri5Integrator<16>>(problem, options);
    case 20: return std::make_unique<Dopri5Integrator<20>>(problem, options);  // [y; S], 4 states
    default: return std::make_unique<Dopri5Integrator<0>>(problem, options);
  }
}

}  // namespace hybridgait
