// Helpers for code templated on the scalar type (double or ceres::Jet, possibly nested).
#pragma once

#include <ceres/jet.h>

namespace hybridgait {

// The plain value of a scalar: itself for double, the (innermost) real part for a Jet.
inline double ScalarValue(double x) { return x; }
template <typename T, int N>
double ScalarValue(const ceres::Jet<T, N>& x) {
  return ScalarValue(x.a);
}

}  // namespace hybridgait
