// The Fourier excitation of hybridgait/core/excitation.h as nodes of a model file's expression
// graph: the motor positions u_a and their rates du_a/dclock at a clock node, from the coefficient
// parameters' input nodes.
#pragma once

#include <vector>

#include "hybridgait/modelfile/expression.h"

namespace hybridgait::modelfile_internal {

struct FourierActuatorNodes {
  int offset = -1;                 // input node of the offset c0 (-1: none)
  std::vector<int> sin_k, cos_k;   // input nodes of s_ak and c_ak, k = 1..H
};

struct FourierNodes {
  std::vector<int> u, du;  // per actuator
};

// u_a = c0_a + sum_k s_ak sin(k phi) + c_ak cos(k phi), du_a = sum_k k w (s_ak cos(k phi) -
// c_ak sin(k phi)), phi = w clock, w = 2 pi frequency; the harmonics by angle addition and the
// sums in FourierExcitation::Evaluate's order, so a file model and a built-in agree to rounding.
FourierNodes MakeFourierNodes(modelfile::Graph* graph, int clock, int frequency,
                              const std::vector<FourierActuatorNodes>& actuators);

}  // namespace hybridgait::modelfile_internal
