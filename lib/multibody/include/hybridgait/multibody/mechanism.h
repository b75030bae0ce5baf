// What a model author writes for the multibody layer: the kinematics of a planar mechanism as
// functions of its generalized coordinates q, templated on the scalar type.
//
// A mechanism is a struct that derives from Mechanism<NQ, NB, NC> (NQ generalized coordinates,
// NB rigid bodies, NC ground contacts) and provides
//
//   // Mass [mass unit] and rotational inertia about the centre of gravity [mass * length^2] of
//   // every body, from the parameters p.
//   void Inertias(const double* p, BodyInertia* bodies) const;                  // NB entries
//   // Gravity [length / time^2] in the world frame (x forward, y up; the ground is y = 0). A model
//   // on a slope rotates gravity instead of the ground: (g sin(slope), -g cos(slope)).
//   Eigen::Vector2d Gravity(const double* p) const;
//   // Pose (centre-of-gravity position [length], orientation [rad]) of every body.
//   template <typename S> void Bodies(const S* q, const double* p, Pose<S>* bodies) const;
//   // Every contact: centre and orientation of the foot disk and its radius (0 for a point foot).
//   template <typename S> void Contacts(const S* q, const double* p, ContactPoint<S>* c) const;
//
// and optionally
//
//   // Bodies and contacts in one pass (either pointer may be null), when they share work (a
//   // common frame, the same angles): the layer then evaluates the kinematics once where it
//   // needs both.
//   template <typename S>
//   void Kinematics(const S* q, const double* p, Pose<S>* bodies, ContactPoint<S>* c) const;
//
// and (the default is zero)
//
//   // Generalized forces of springs, dampers and actuators [force * length / rad per coordinate],
//   // added to h. `u` holds the mechanism's kNu inputs (actuator or motor positions and rates,
//   // anything that depends on time or the discrete state: the model computes them and passes
//   // them to the layer's functions; nullptr when kNu = 0). Called with T (double or
//   // ceres::Jet<double, NY>), never with nested Jets.
//   static constexpr int kNu = ...;   // number of inputs (default 0)
//   // Number of leading parameters p[0..n) that every function above reads (default -1: not
//   // declared). Declaring it turns on the layer's caches of per-parameter set-up and of the last
//   // constrained solve; declare it only if no function reads p[n] or beyond.
//   static constexpr int kNumParameters = n;
//   template <typename T>
//   void GeneralizedForces(const T* q, const T* dq, const T* u, const double* p, T* tau) const;
//
// and, where the mass matrix has one,
//
//   // Coordinates whose mutual entries of M(q) vanish for every q and p (M's block of them is
//   // diagonal; at least one coordinate stays outside it). The double-precision constrained
//   // dynamics then factor M through that block (block_solve.h): a Cholesky of the other
//   // coordinates' Schur complement instead of all of M. The layer never reads those entries,
//   // so a wrong declaration gives wrong dynamics: check it (tests/multibody does for the models).
//   static constexpr std::array<int, n> kDiagonalMassBlock = {...};  // increasing
//
// S is double, ceres::Jet<T, K>, the layer's Taylor2<T, NQ> (taylor2.h) or a nested Jet: write
// the kinematics with + - * / (also with double constants and parameters), sin, cos, exp, sqrt,
// atan2 and Eigen fixed-size vectors; never branch on a scalar except through
// hybridgait::ScalarValue(). The functions must not allocate. Use SinCos() (or DownAxes()) once per
// angle rather than sin and cos separately: every scalar's sin and cos evaluate both libm
// functions of the value, so a separate pair costs twice as much.
//
// Parameters: Bodies, Contacts and Kinematics may use p[i] with the scalar S (p[i] * s, s - p[i],
// a radius p[i] or a literal), but should not combine parameters among themselves in double
// ((p[i] - p[j]) * s: write p[i] * s - p[j] * s): a mechanism whose dynamics are generated at
// build time (generated.h) has its kinematics traced with the parameters as symbolic inputs, and
// the generator stops with an error at such a value. Inertias and Gravity are free of this rule.
//
// Contacts are with the level ground y = 0. A contact is a disk of radius r rolling without
// slipping (r = 0: a point foot). Its contact point is the bottom of the disk, centre - (0, r), and
// its velocity is that of the material point there: d(centre)/dt + omega x (0, -r), with omega the
// rate of the disk orientation; the layer builds the contact Jacobian from that.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>

#include <Eigen/Core>
#include <ceres/jet.h>

#include "hybridgait/multibody/nested_jet.h"

namespace hybridgait::multibody {

template <typename S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

// Mass properties of one rigid body.
struct BodyInertia {
  double mass = 0;     // [mass]
  double inertia = 0;  // about the centre of gravity [mass * length^2]
};

// Position of a body's centre of gravity and its orientation (counter-clockwise positive).
template <typename S>
struct Pose {
  Vec2<S> position;  // [length]
  S angle;           // [rad]
};

// A rolling disk foot (or a point foot with radius 0).
template <typename S>
struct ContactPoint {
  Vec2<S> centre;     // centre of the disk [length]
  S angle;            // orientation of the disk (of the body it is fixed to) [rad]
  double radius = 0;  // [length]
};

// sin and cos of x together, for double, Jets and nested Jets. For a Jet, sin and cos of the real
// part are computed once and shared (Ceres's sin and cos of a nested Jet each evaluate both of
// them at every level), which is what makes kinematics through nested Jets cheap: write
// kinematics with one SinCos per angle.
inline void SinCos(double x, double* s, double* c) {
  *s = std::sin(x);
  *c = std::cos(x);
}
template <typename T, int N>
void SinCos(const ceres::Jet<T, N>& x, ceres::Jet<T, N>* s, ceres::Jet<T, N>* c) {
  T sa, ca;
  SinCos(x.a, &sa, &ca);
  for (int i = 0; i < N; ++i) {
    s->v[i] = ca * x.v[i];
    c->v[i] = -(sa * x.v[i]);
  }
  s->a = sa;
  c->a = ca;
}

// Unit vector of direction theta from the downward vertical, e(theta) = (sin theta, -cos theta),
// and its normal n(theta) = (cos theta, sin theta): a common way to write a leg's axis.
template <typename S>
Vec2<S> DownAxis(const S& theta) {
  S s, c;
  SinCos(theta, &s, &c);
  return Vec2<S>(s, -c);
}
template <typename S>
Vec2<S> DownAxisNormal(const S& theta) {
  S s, c;
  SinCos(theta, &s, &c);
  return Vec2<S>(c, s);
}
// Both at once (one SinCos).
template <typename S>
void DownAxes(const S& theta, Vec2<S>* e, Vec2<S>* n) {
  S s, c;
  SinCos(theta, &s, &c);
  *e = Vec2<S>(s, -c);
  *n = Vec2<S>(c, s);
}

// Base of every mechanism: the sizes, and defaults for the optional parts.
template <int kNumCoordinates, int kNumBodies, int kNumContacts>
struct Mechanism {
  static_assert(kNumCoordinates >= 1, "a mechanism needs at least one coordinate");
  static_assert(kNumBodies >= 1, "a mechanism needs at least one body");
  static_assert(kNumContacts >= 0 && kNumContacts <= 16, "at most 16 contacts");
  static constexpr int kNq = kNumCoordinates;
  static constexpr int kNb = kNumBodies;
  static constexpr int kNc = kNumContacts;
  static constexpr int kNu = 0;  // inputs of GeneralizedForces
  // How many leading entries of p the mechanism's functions read (Inertias, Gravity, Bodies,
  // Contacts, GeneralizedForces), or -1 if not declared. A mechanism without data members that
  // declares it lets the layer compute its parameter-dependent terms (gravity, inertias) once per
  // parameter vector instead of on every call, and reuse the last constrained-dynamics solve for
  // the same state (multibody.h, "Caches").
  static constexpr int kNumParameters = -1;

  // No springs, dampers or actuators.
  template <typename T>
  void GeneralizedForces(const T* /*q*/, const T* /*dq*/, const T* /*u*/, const double* /*p*/,
                         T* /*tau*/) const {}
  // No contacts.
  template <typename S>
  void Contacts(const S* /*q*/, const double* /*p*/, ContactPoint<S>* /*c*/) const {
    static_assert(kNumContacts == 0, "a mechanism with contacts must define Contacts()");
  }
};

// A set of contacts (bit i = contact i), for the contacts held closed in constrained dynamics and
// impacts.
class ContactSet {
 public:
  constexpr ContactSet() = default;
  static constexpr ContactSet FromBits(std::uint32_t bits) { return ContactSet(bits); }
  static constexpr ContactSet Of(std::initializer_list<int> contacts) {
    std::uint32_t b = 0;
    for (int c : contacts) b |= 1u << c;
    return ContactSet(b);
  }
  constexpr bool contains(int contact) const { return (bits_ >> contact) & 1u; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr std::uint32_t bits() const { return bits_; }
  int size() const { return __builtin_popcount(bits_); }
  constexpr ContactSet operator|(ContactSet o) const { return ContactSet(bits_ | o.bits_); }
  constexpr ContactSet operator&(ContactSet o) const { return ContactSet(bits_ & o.bits_); }
  constexpr ContactSet Without(ContactSet o) const { return ContactSet(bits_ & ~o.bits_); }
  constexpr bool operator==(ContactSet o) const { return bits_ == o.bits_; }
  constexpr bool operator!=(ContactSet o) const { return bits_ != o.bits_; }

 private:
  constexpr explicit ContactSet(std::uint32_t bits) : bits_(bits) {}
  std::uint32_t bits_ = 0;
};

}  // namespace hybridgait::multibody
