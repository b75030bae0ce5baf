// Taylor2<T, N>: the scalar the multibody layer evaluates kinematics with to get, in one pass,
// a quantity's value, its gradient with respect to the N generalized coordinates q, and its first
// and second derivatives along the motion q(t) = q + dq t.
//
// For s(q) the layer needs the Jacobian row ds/dq (for M and the contact Jacobians) and the
// second directional derivative dq^T (d^2 s/dq^2) dq (the velocity-product terms of h and dJ/dt dq).
// The nested Jet ceres::Jet<ceres::Jet<T, 1>, N> carries these and also the N numbers of
// (d^2 s/dq^2) dq, and pays for Jet-of-Jet arithmetic at every operation; Taylor2 carries exactly
// what is needed (N + 3 numbers) with flat arithmetic. The rules are the product, quotient and chain
// rules for the gradient g and for the univariate Taylor coefficients (d, dd) of s(q + dq t):
//   (f u)'' = f'' u + 2 f' u' + f u'',   phi(f)'' = phi'(f) f'' + phi''(f) f'^2.
// The Coriolis matrix, which needs (d^2 s/dq^2) dq itself, still uses the nested Jet (see
// multibody.h); a test checks that both give the same h.
//
// T is double or ceres::Jet<double, K> (when a flow map built with the layer is itself
// differentiated). Supported: + - * / among Taylor2s and with double on either side, unary -,
// sin, cos, exp, sqrt, atan2, SinCos, hybridgait::ScalarValue, and Eigen fixed-size matrices
// (including double * matrix). Like Jets, Taylor2 never allocates.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <ceres/jet.h>

#include "hybridgait/core/scalar.h"

namespace hybridgait::multibody {

template <typename T, int N>
struct Taylor2 {
  T a;     // value
  T g[N];  // gradient w.r.t. q
  T d;     // d/dt along q + dq t   (= g . dq)
  T dd;    // d^2/dt^2 along q + dq t   (= dq^T H dq)

  Taylor2() : a(0.0), d(0.0), dd(0.0) {
    for (int k = 0; k < N; ++k) g[k] = T(0.0);
  }
  // A constant: all derivatives zero. Implicit, like ceres::Jet's, so that kinematics can mix
  // constants and scalars (`Vec2<S>(r, 0.0)`).
  Taylor2(double value) : a(value), d(0.0), dd(0.0) {  // NOLINT(google-explicit-constructor)
    for (int k = 0; k < N; ++k) g[k] = T(0.0);
  }
  // Coordinate k with value q and rate dq: g = e_k, d = dq, dd = 0.
  static Taylor2 Coordinate(const T& q, const T& dq, int k) {
    Taylor2 r;
    r.a = q;
    r.g[k] = T(1.0);
    r.d = dq;
    return r;
  }

  Taylor2& operator+=(const Taylor2& o) { return *this = *this + o; }
  Taylor2& operator-=(const Taylor2& o) { return *this = *this - o; }
  Taylor2& operator*=(const Taylor2& o) { return *this = *this * o; }
  Taylor2& operator/=(const Taylor2& o) { return *this = *this / o; }
  Taylor2& operator+=(double s) { a += s; return *this; }
  Taylor2& operator-=(double s) { a -= s; return *this; }
  Taylor2& operator*=(double s) { return *this = *this * s; }
  Taylor2& operator/=(double s) { return *this = *this * (1.0 / s); }
};

// phi(f) from phi(a), phi'(a), phi''(a).
template <typename T, int N>
inline Taylor2<T, N> Chain(const Taylor2<T, N>& f, const T& f0, const T& f1, const T& f2) {
  Taylor2<T, N> r;
  r.a = f0;
  for (int k = 0; k < N; ++k) r.g[k] = f1 * f.g[k];
  r.d = f1 * f.d;
  r.dd = f1 * f.dd + f2 * (f.d * f.d);
  return r;
}

template <typename T, int N>
inline Taylor2<T, N> operator+(const Taylor2<T, N>& f) {
  return f;
}
template <typename T, int N>
inline Taylor2<T, N> operator-(const Taylor2<T, N>& f) {
  Taylor2<T, N> r;
  r.a = -f.a;
  for (int k = 0; k < N; ++k) r.g[k] = -f.g[k];
  r.d = -f.d;
  r.dd = -f.dd;
  return r;
}
template <typename T, int N>
inline Taylor2<T, N> operator+(const Taylor2<T, N>& f, const Taylor2<T, N>& u) {
  Taylor2<T, N> r;
  r.a = f.a + u.a;
  for (int k = 0; k < N; ++k) r.g[k] = f.g[k] + u.g[k];
  r.d = f.d + u.d;
  r.dd = f.dd + u.dd;
  return r;
}
template <typename T, int N>
inline Taylor2<T, N> operator-(const Taylor2<T, N>& f, const Taylor2<T, N>& u) {
  Taylor2<T, N> r;
  r.a = f.a - u.a;
  for (int k = 0; k < N; ++k) r.g[k] = f.g[k] - u.g[k];
  r.d = f.d - u.d;
  r.dd = f.dd - u.dd;
  return r;
}
template <typename T, int N>
inline Taylor2<T, N> operator*(const Taylor2<T, N>& f, const Taylor2<T, N>& u) {
  Taylor2<T, N> r;
  r.a = f.a * u.a;
  for (int k = 0; k < N; ++k) r.g[k] = f.a * u.g[k] + f.g[k] * u.a;
  r.d = f.a * u.d + f.d * u.a;
  r.dd = f.a * u.dd + f.dd * u.a + T(2.0) * (f.d * u.d);
  return r;
}
template <typename T, int N>
inline Taylor2<T, N> operator/(const Taylor2<T, N>& f, const Taylor2<T, N>& u) {
  // v = f / u  <=>  f = v u: v' = (f' - v u') / u, v'' = (f'' - 2 v' u' - v u'') / u.
  Taylor2<T, N> r;
  const T inv = T(1.0) / u.a;
  r.a = f.a * inv;
  for (int k = 0; k < N; ++k) r.g[k] = (f.g[k] - r.a * u.g[k]) * inv;
  r.d = (f.d - r.a * u.d) * inv;
  r.dd = (f.dd - T(2.0) * (r.d * u.d) - r.a * u.dd) * inv;
  return r;
}

template <typename T, int N>
inline Taylor2<T, N> operator*(const Taylor2<T, N>& f, double s) {
  Taylor2<T, N> r;
  r.a = f.a * s;
  for (int k = 0; k < N; ++k) r.g[k] = f.g[k] * s;
  r.d = f.d * s;
  r.dd = f.dd * s;
  return r;
}
template <typename T, int N>
inline Taylor2<T, N> operator*(double s, const Taylor2<T, N>& f) {
  return f * s;
}
template <typename T, int N>
inline Taylor2<T, N> operator/(const Taylor2<T, N>& f, double s) {
  return f * (1.0 / s);
}
template <typename T, int N>
inline Taylor2<T, N> operator/(double s, const Taylor2<T, N>& f) {
  return Taylor2<T, N>(s) / f;
}
template <typename T, int N>
inline Taylor2<T, N> operator+(const Taylor2<T, N>& f, double s) {
  Taylor2<T, N> r = f;
  r.a = f.a + s;
  return r;
}
template <typename T, int N>
inline Taylor2<T, N> operator+(double s, const Taylor2<T, N>& f) {
  return f + s;
}
template <typename T, int N>
inline Taylor2<T, N> operator-(const Taylor2<T, N>& f, double s) {
  return f + (-s);
}
template <typename T, int N>
inline Taylor2<T, N> operator-(double s, const Taylor2<T, N>& f) {
  return (-f) + s;
}

// sin and cos sharing one evaluation of sin(a), cos(a).
template <typename T, int N>
inline void SinCos(const Taylor2<T, N>& x, Taylor2<T, N>* s, Taylor2<T, N>* c) {
  using std::cos;
  using std::sin;
  const T sa = sin(x.a), ca = cos(x.a);
  const T d2 = x.d * x.d;
  s->a = sa;
  c->a = ca;
  for (int k = 0; k < N; ++k) {
    s->g[k] = ca * x.g[k];
    c->g[k] = -(sa * x.g[k]);
  }
  s->d = ca * x.d;
  c->d = -(sa * x.d);
  s->dd = ca * x.dd - sa * d2;
  c->dd = -(sa * x.dd) - ca * d2;
}
template <typename T, int N>
inline Taylor2<T, N> sin(const Taylor2<T, N>& x) {
  Taylor2<T, N> s, c;
  SinCos(x, &s, &c);
  return s;
}
template <typename T, int N>
inline Taylor2<T, N> cos(const Taylor2<T, N>& x) {
  Taylor2<T, N> s, c;
  SinCos(x, &s, &c);
  return c;
}
template <typename T, int N>
inline Taylor2<T, N> exp(const Taylor2<T, N>& x) {
  using std::exp;
  const T e = exp(x.a);
  return Chain(x, e, e, e);
}
template <typename T, int N>
inline Taylor2<T, N> sqrt(const Taylor2<T, N>& x) {
  using std::sqrt;
  const T r = sqrt(x.a);
  const T d1 = T(0.5) / r;            // 1 / (2 sqrt a)
  const T d2 = -(d1 / (T(2.0) * x.a));  // -1 / (4 a sqrt a)
  return Chain(x, r, d1, d2);
}
// theta = atan2(y, x): theta' = (x y' - y x') / (x^2 + y^2) for the gradient and d/dt, and
// theta'' = ((x y'' - y x'') (x^2 + y^2) - (x y' - y x') (2 x x' + 2 y y')) / (x^2 + y^2)^2.
template <typename T, int N>
inline Taylor2<T, N> atan2(const Taylor2<T, N>& y, const Taylor2<T, N>& x) {
  using std::atan2;
  Taylor2<T, N> r;
  r.a = atan2(y.a, x.a);
  const T inv = T(1.0) / (x.a * x.a + y.a * y.a);
  for (int k = 0; k < N; ++k) r.g[k] = (x.a * y.g[k] - y.a * x.g[k]) * inv;
  r.d = (x.a * y.d - y.a * x.d) * inv;
  const T rate = T(2.0) * (x.a * x.d + y.a * y.d) * inv;  // (d/dt)(x^2 + y^2) / (x^2 + y^2)
  r.dd = (x.a * y.dd - y.a * x.dd) * inv - r.d * rate;
  return r;
}

}  // namespace hybridgait::multibody

namespace hybridgait {
template <typename T, int N>
double ScalarValue(const multibody::Taylor2<T, N>& x) {
  return ScalarValue(x.a);
}
}  // namespace hybridgait

namespace Eigen {

template <typename T, int N>
struct NumTraits<hybridgait::multibody::Taylor2<T, N>> {
  typedef hybridgait::multibody::Taylor2<T, N> Real;
  typedef hybridgait::multibody::Taylor2<T, N> NonInteger;
  typedef hybridgait::multibody::Taylor2<T, N> Nested;
  typedef hybridgait::multibody::Taylor2<T, N> Literal;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (N + 3) * NumTraits<T>::ReadCost,
    AddCost = (N + 3) * NumTraits<T>::AddCost,
    MulCost = (3 * N + 8) * NumTraits<T>::MulCost,
  };
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline int digits10() { return NumTraits<T>::digits10(); }
};

template <typename T, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<hybridgait::multibody::Taylor2<T, N>, double, BinaryOp> {
  typedef hybridgait::multibody::Taylor2<T, N> ReturnType;
};
template <typename T, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, hybridgait::multibody::Taylor2<T, N>, BinaryOp> {
  typedef hybridgait::multibody::Taylor2<T, N> ReturnType;
};

}  // namespace Eigen
