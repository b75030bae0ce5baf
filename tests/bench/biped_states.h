// States of the passive biped along a stride, so that no benchmark of its right-hand side or its
// Jacobian runs on one cached input (multibody_bench.cc, stride_bench.cc).
#pragma once

namespace hybridgait::bench {

struct BipedStates {
  static constexpr int kCount = 64;
  double y[kCount][4];
  BipedStates() {
    for (int k = 0; k < kCount; ++k) {
      const double s = static_cast<double>(k) / kCount;
      y[k][0] = 0.3 - 0.6 * s;
      y[k][1] = -0.5 - 0.2 * s;
      y[k][2] = -0.6 + 1.2 * s;
      y[k][3] = 0.5 + 0.4 * s;
    }
  }
};

}  // namespace hybridgait::bench
