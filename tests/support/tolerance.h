// Simulator options at a relative tolerance rtol, with atol = rtol / 100: the tolerance ladders of
// convergence tests.
#pragma once

#include "hybridgait/sim/simulator.h"

namespace hybridgait {

inline SimulatorOptions Tolerance(double rtol) {
  SimulatorOptions o;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  return o;
}

}  // namespace hybridgait
