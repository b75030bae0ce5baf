// Fourier-series excitation: prescribed actuator (motor) trajectories that any model can declare.
//
// Per actuator a, with the phase phi = 2 pi f tau of the excitation clock tau (a continuous state
// of the model that its stride-ending jump map resets, so the phase is the same at the start of
// every stride; Remy's ExcitationFunction):
//
//   u_a(tau)  = c0_a + sum_{k=1..H} s_ak sin(k phi) + c_ak cos(k phi)
//   du_a/dtau = sum_{k=1..H} k 2 pi f (s_ak cos(k phi) - c_ak sin(k phi))
//
// The coefficients are ordinary named parameters of the model, declared by Parameters() in this
// order (Remy's ExctParamDefinition, flattened as his Struct2Vec names it):
//   <frequency>, then per actuator: [<name>_offset (c0, only if declared)], sin<name>_1..H,
//   cos<name>_1..H.
// They can be set, freed in a cycle search, continued and optimized like any parameter.
//
// Evaluate() is a template on the scalar of the clock (double or ceres::Jet) and computes the
// harmonics by the angle-addition recurrence from one sin/cos pair: no allocation, no table. It
// stops at the highest harmonic with a non-zero coefficient (ActiveHarmonics: found once per
// parameter vector, not per evaluation), so a model that declares ten harmonics and drives two
// pays for two.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hybridgait/core/layout.h"

namespace hybridgait {

class FourierExcitation {
 public:
  struct Actuator {
    std::string name;  // e.g. "alphaF": parameters sinalphaF_k, cosalphaF_k
    std::string unit;  // of u, e.g. "rad" or "l_0"
    // Defaults of the first harmonics (the rest are 0), and of the offset if there is one.
    std::vector<double> sin_defaults;
    std::vector<double> cos_defaults;
    bool has_offset = false;
    double offset_default = 0;
  };

  // `first_parameter`: index of the frequency parameter in the model's parameter layout, the
  // coefficients following it in the order above. Throws InvalidArgument on harmonics < 1 or
  // more defaults than harmonics.
  FourierExcitation(std::vector<Actuator> actuators, int harmonics, int first_parameter,
                    std::string frequency_name = "strideFreq", double frequency_default = 1.0,
                    std::string frequency_unit = "1/model time");

  int num_actuators() const { return static_cast<int>(actuators_.size()); }
  int harmonics() const { return harmonics_; }
  int first_parameter() const { return first_; }
  int num_parameters() const { return static_cast<int>(Parameters().size()); }
  // Index of the frequency parameter.
  int frequency_index() const { return first_; }
  // The parameter entries, to append to the model's layout at first_parameter.
  std::vector<Variable> Parameters() const;

  // Stride frequency f from the model's parameters p.
  double Frequency(const double* p) const { return p[first_]; }

  // The highest harmonic k with a non-zero coefficient s_ak or c_ak for some actuator (0 if
  // none): the terms above it are all zero, so Evaluate stops there with the same result. Found
  // once per parameter vector: each thread keeps the answer for the last coefficients it saw
  // (compared bit for bit, so a changed coefficient is always seen).
  int ActiveHarmonics(const double* p) const;

  // u[a] and du[a] (a = 0..num_actuators()-1) at clock value tau, from the model's parameters p.
  template <typename T>
  void Evaluate(const T& tau, const double* p, T* u, T* du) const {
    using std::cos;
    using std::sin;
    const double w = 2 * M_PI * p[first_];
    const T phi = w * tau;
    const T s1 = sin(phi), c1 = cos(phi);
    // Sizes and indices in locals: the stores through u and du might alias the members'
    // storage, which would have them loaded again for every term.
    const int na = num_actuators(), harmonics = harmonics_, active = ActiveHarmonics(p);
    const int* const sin_index = sin_index_.data();
    const int* const offset_index = offset_index_.data();
    for (int a = 0; a < na; ++a) {
      u[a] = T(offset_index[a] >= 0 ? p[offset_index[a]] : 0.0);
      du[a] = T(0.0);
    }
    T sk = s1, ck = c1;  // sin(k phi), cos(k phi)
    for (int k = 1; k <= active; ++k) {
      for (int a = 0; a < na; ++a) {
        const int base = sin_index[a];
        const double sa = p[base + k - 1], ca = p[base + harmonics + k - 1];
        if (sa == 0 && ca == 0) continue;
        u[a] += sa * sk + ca * ck;
        du[a] += (k * w) * (sa * ck - ca * sk);
      }
      const T s_next = sk * c1 + ck * s1;
      const T c_next = ck * c1 - sk * s1;
      sk = s_next;
      ck = c_next;
    }
  }

 private:
  std::vector<Actuator> actuators_;
  int harmonics_;
  int first_;
  std::string frequency_name_;
  double frequency_default_;
  std::string frequency_unit_;
  std::vector<int> offset_index_;  // -1: no offset
  std::vector<int> sin_index_;     // parameter index of sin<name>_1; cos<name>_1 follows sin_H
  // Identifies this excitation's layout in the per-thread cache of ActiveHarmonics (a copy has
  // the same layout, so it keeps the id).
  std::uint64_t id_;
};

}  // namespace hybridgait
