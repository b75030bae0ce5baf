// Mixed arithmetic between nested ceres::Jets and double, for kinematics written once for every
// scalar type.
//
// The multibody layer evaluates a model author's kinematics with nested Jets,
// ceres::Jet<ceres::Jet<T, 1>, NQ> (T = double, or T = ceres::Jet<double, NY> when the flow map is
// itself differentiated), to get positions, Jacobians and second directional derivatives in one
// pass. Ceres 2.1 supports nested Jets for Jet-with-Jet arithmetic, sin, cos and exp, but not
// `double * Jet<Jet<...>>`, `Jet<Jet<...>> + double` and so on: its scalar operators deduce the
// scalar type from both arguments. Kinematics naturally multiply by double parameters
// (`rho * sin(q[0])`), so this header adds, for nested Jets only (an outer Jet whose scalar is itself
// a Jet), the operators + - * / with a double on either side, the matching Eigen scalar-product
// traits (so `double * Eigen::Matrix<NestedJet, 2, 1>` works), and sqrt and atan2, which Ceres 2.1
// cannot instantiate for triple nesting. They live in namespace ceres so that argument-dependent
// lookup finds them. They never match a single-level Jet<double, N>, for which Ceres's own operators
// apply, so they add no ambiguity.
//
// Supported in kinematics for every scalar the layer uses: + - * / among scalars and with double,
// unary -, sin, cos, exp, sqrt, atan2. Branch on values with hybridgait::ScalarValue(x).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>

namespace hybridgait::multibody {

// Lift<S>(x): the constant x as scalar S (double, Jet, or nested Jet), all derivatives zero.
template <typename S>
struct LiftImpl {
  static S Apply(double x) { return S(x); }
};
template <typename T, int N>
struct LiftImpl<ceres::Jet<T, N>> {
  static ceres::Jet<T, N> Apply(double x) {
    ceres::Jet<T, N> r;  // default construction zeroes value and derivatives at every level
    r.a = LiftImpl<T>::Apply(x);
    return r;
  }
};
template <typename S>
S Lift(double x) {
  return LiftImpl<S>::Apply(x);
}

}  // namespace hybridgait::multibody

namespace ceres {

template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator*(const Jet<Jet<T, M>, N>& f, double s) {
  Jet<Jet<T, M>, N> r;
  r.a = f.a * s;
  for (int i = 0; i < N; ++i) r.v[i] = f.v[i] * s;
  return r;
}
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator*(double s, const Jet<Jet<T, M>, N>& f) {
  return f * s;
}
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator/(const Jet<Jet<T, M>, N>& f, double s) {
  return f * (1.0 / s);
}
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator/(double s, const Jet<Jet<T, M>, N>& f) {
  return hybridgait::multibody::Lift<Jet<Jet<T, M>, N>>(s) / f;
}
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator+(const Jet<Jet<T, M>, N>& f, double s) {
  Jet<Jet<T, M>, N> r = f;
  r.a = f.a + s;
  return r;
}
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator+(double s, const Jet<Jet<T, M>, N>& f) {
  return f + s;
}
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator-(const Jet<Jet<T, M>, N>& f, double s) {
  return f + (-s);
}
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> operator-(double s, const Jet<Jet<T, M>, N>& f) {
  return (-f) + s;
}

// sqrt(a + h) = sqrt(a) + h / (2 sqrt(a)), written without the T(2.0) that Ceres uses.
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> sqrt(const Jet<Jet<T, M>, N>& f) {
  Jet<Jet<T, M>, N> r;
  r.a = sqrt(f.a);
  const Jet<T, M> scale = 0.5 / r.a;
  for (int i = 0; i < N; ++i) r.v[i] = f.v[i] * scale;
  return r;
}

// atan2(y + dy, x + dx) = atan2(y, x) + (x dy - y dx) / (x^2 + y^2).
template <typename T, int M, int N>
inline Jet<Jet<T, M>, N> atan2(const Jet<Jet<T, M>, N>& y, const Jet<Jet<T, M>, N>& x) {
  Jet<Jet<T, M>, N> r;
  r.a = atan2(y.a, x.a);
  const Jet<T, M> inv = 1.0 / (x.a * x.a + y.a * y.a);
  for (int i = 0; i < N; ++i) r.v[i] = (x.a * y.v[i] - y.a * x.v[i]) * inv;
  return r;
}

}  // namespace ceres

namespace Eigen {

// double times a vector of nested Jets (and the reverse), as for single-level Jets in Ceres.
template <typename T, int M, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<ceres::Jet<ceres::Jet<T, M>, N>, double, BinaryOp> {
  typedef ceres::Jet<ceres::Jet<T, M>, N> ReturnType;
};
template <typename T, int M, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, ceres::Jet<ceres::Jet<T, M>, N>, BinaryOp> {
  typedef ceres::Jet<ceres::Jet<T, M>, N> ReturnType;
};

}  // namespace Eigen
