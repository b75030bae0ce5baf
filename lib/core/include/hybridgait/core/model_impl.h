// ModelImpl<Derived, NY, NE>: write a model once, templated on the scalar type; get the double
// hot path and exact Jacobians (ceres::Jet<double, NY>) of the HybridModel interface from it.
//
// Derived provides (T is double or ceres::Jet<double, NY>; z and p are always plain doubles):
//
//   template <typename T>
//   void Flow(double t, const T* y, const double* z, const double* p, T* dydt) const;
//   template <typename T>
//   void Guards(double t, const T* y, const double* z, const double* p, T* g) const;  // all NE
//   bool Active(int event, double t, const double* y, const double* z, const double* p) const;
//   template <typename T>
//   bool Jump(int event, double t, const T* y_minus, const double* z_minus, const double* p,
//             T* y_plus, double* z_plus) const;   // returns true if the stride ends
//
// and optionally, if the Poincare section has dependent coordinates,
//
//   template <typename T>
//   void Complete(const T* y_in, const double* z, const double* p, T* y_out) const;
//
// (y_in and y_out never alias when called through this adapter). Everything must be free of heap
// allocation: use fixed-size arrays and Eigen fixed-size types.
#pragma once

#include <array>

#include <ceres/jet.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/model.h"

// Inline every call in the function whose callee's code is visible (GCC and clang).
#if defined(__GNUC__)
#define HYBRIDGAIT_FLATTEN __attribute__((flatten))
#else
#define HYBRIDGAIT_FLATTEN
#endif
// The function compiled without GCC's auto-vectorisation (loops and straight-line code); only
// the choice of instructions changes, never a result (GCC vectorises no floating-point reduction
// without -ffast-math). Clang: no effect.
#if defined(__GNUC__) && !defined(__clang__)
#define HYBRIDGAIT_NO_AUTO_VECTORIZE \
  __attribute__((optimize("no-tree-vectorize", "no-tree-slp-vectorize")))
#else
#define HYBRIDGAIT_NO_AUTO_VECTORIZE
#endif

namespace hybridgait {

template <typename Derived, int NY, int NE>
class ModelImpl : public HybridModel {
 public:
  static constexpr int kNumStates = NY;
  static constexpr int kNumEvents = NE;
  using Jet = ceres::Jet<double, NY>;

  // The simulator's hot path, each flattened: everything the model's Flow and Guards call whose
  // code the compiler sees is inlined into one function (for the multibody models, the dynamics
  // generated from their kinematics, which their translation unit compiles in: no call per
  // right-hand side or guard evaluation but libm's).
  HYBRIDGAIT_FLATTEN void FlowMap(double t, const double* y, const double* z, const double* p,
                                  double* dydt) const final {
    derived().template Flow<double>(t, y, z, p, dydt);
  }
  BoundFlowFunction BoundFlow() const final {
    if constexpr (NY <= kMaxScalarStates) {
      return &ModelImpl::ScalarFlowOfBinding;
    } else {
      return &ModelImpl::FlowOfBinding;
    }
  }
  HYBRIDGAIT_FLATTEN void EventFunctions(double t, const double* y, const double* z,
                                         const double* p, double* g) const final {
    derived().template Guards<double>(t, y, z, p, g);
  }
  bool EventActive(int event, double t, const double* y, const double* z,
                   const double* p) const final {
    return derived().Active(event, t, y, z, p);
  }
  bool JumpMap(int event, double t, const double* y_minus, const double* z_minus,
               const double* p, double* y_plus, double* z_plus) const final {
    std::array<double, NY> y_in;
    for (int i = 0; i < NY; ++i) y_in[i] = y_minus[i];  // y_plus may alias y_minus
    return derived().template Jump<double>(event, t, y_in.data(), z_minus, p, y_plus, z_plus);
  }
  void CompleteSection(const double* y_in, const double* z, const double* p,
                       double* y_out) const final {
    std::array<double, NY> in;
    for (int i = 0; i < NY; ++i) in[i] = y_in[i];
    derived().template Complete<double>(in.data(), z, p, y_out);
  }

  // The exact Jacobians (ceres::Jet<double, NY>), defined after the class. A model whose Jet path
  // is expensive to compile declares `extern template class ModelImpl<...>;` after its class, so
  // that no file including its header compiles that path again, and instantiates the class
  // (`template class ModelImpl<...>;`) in a translation unit of its own (the multibody models in
  // models/: the Jet path of the bounding quadruped alone takes minutes to compile).
  void FlowJacobian(double t, const double* y, const double* z, const double* p, double* dydt,
                    double* dfdy) const final;
  void EventGradient(int event, double t, const double* y, const double* z, const double* p,
                     double* g, double* dgdy) const final;
  bool JumpJacobian(int event, double t, const double* y_minus, const double* z_minus,
                    const double* p, double* y_plus, double* z_plus,
                    double* dyplus_dyminus) const final;
  void CompleteSectionJacobian(const double* y_in, const double* z, const double* p,
                               double* y_out, double* dyout_dyin) const final;

  // Default section completion: no dependent coordinates.
  template <typename T>
  void Complete(const T* y_in, const double* /*z*/, const double* /*p*/, T* y_out) const {
    for (int i = 0; i < NY; ++i) y_out[i] = y_in[i];
  }

 protected:
  ModelImpl(std::string name, std::string description, Layout y, Layout z, Layout p,
            std::vector<EventSpec> events, SectionSpec section,
            std::vector<OutputSpec> outputs = {})
      : HybridModel(std::move(name), std::move(description), std::move(y), std::move(z),
                    std::move(p), std::move(events), std::move(section), std::move(outputs)) {
    Require(ny() == NY, "ModelImpl: model " + this->name() + " declares " +
                            std::to_string(ny()) + " continuous states but NY = " +
                            std::to_string(NY));
    Require(ne() == NE, "ModelImpl: model " + this->name() + " declares " +
                            std::to_string(ne()) + " events but NE = " + std::to_string(NE));
  }

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
  // BoundFlow(): the binding's model is this object (the one that handed out the function).
  // For up to kMaxScalarStates states it is compiled without auto-vectorisation, as the
  // Dormand-Prince integrator for those sizes is (lib/sim/src/dopri5_integrator.h): vectorised, it
  // reads the state the integrator has just stored element by element two elements at a time, a
  // load that waits for the stores to complete (no store-to-load forwarding). For larger models
  // the flow's own arithmetic gains more from vectors than that costs (BENCHMARKS.md).
  static constexpr int kMaxScalarStates = 6;
  static void FlowWithBinding(double t, const double* y, double* dydt, void* binding) {
    const auto& b = *static_cast<const FlowBinding*>(binding);
    static_cast<const ModelImpl&>(*b.model).derived().template Flow<double>(t, y, b.z, b.p, dydt);
  }
  HYBRIDGAIT_FLATTEN static int FlowOfBinding(double t, const double* y, double* dydt,
                                              void* binding) {
    FlowWithBinding(t, y, dydt, binding);
    return 0;
  }
  HYBRIDGAIT_FLATTEN HYBRIDGAIT_NO_AUTO_VECTORIZE static int ScalarFlowOfBinding(
      double t, const double* y, double* dydt, void* binding) {
    FlowWithBinding(t, y, dydt, binding);
    return 0;
  }
  static void Seed(const double* y, std::array<Jet, NY>& yj) {
    for (int i = 0; i < NY; ++i) yj[i] = Jet(y[i], i);
  }
  static void Extract(const std::array<Jet, NY>& j, double* value, double* jac) {
    for (int r = 0; r < NY; ++r) {
      value[r] = j[r].a;
      for (int c = 0; c < NY; ++c) jac[r + c * NY] = j[r].v[c];
    }
  }
};

template <typename Derived, int NY, int NE>
void ModelImpl<Derived, NY, NE>::FlowJacobian(double t, const double* y, const double* z,
                                              const double* p, double* dydt, double* dfdy) const {
  std::array<Jet, NY> yj, fj;
  Seed(y, yj);
  derived().template Flow<Jet>(t, yj.data(), z, p, fj.data());
  Extract(fj, dydt, dfdy);
}

template <typename Derived, int NY, int NE>
void ModelImpl<Derived, NY, NE>::EventGradient(int event, double t, const double* y,
                                               const double* z, const double* p, double* g,
                                               double* dgdy) const {
  std::array<Jet, NY> yj;
  std::array<Jet, NE> gj;
  Seed(y, yj);
  derived().template Guards<Jet>(t, yj.data(), z, p, gj.data());
  *g = gj[event].a;
  for (int i = 0; i < NY; ++i) dgdy[i] = gj[event].v[i];
}

template <typename Derived, int NY, int NE>
bool ModelImpl<Derived, NY, NE>::JumpJacobian(int event, double t, const double* y_minus,
                                              const double* z_minus, const double* p,
                                              double* y_plus, double* z_plus,
                                              double* dyplus_dyminus) const {
  std::array<Jet, NY> yj, ypj;
  Seed(y_minus, yj);
  const bool ends =
      derived().template Jump<Jet>(event, t, yj.data(), z_minus, p, ypj.data(), z_plus);
  Extract(ypj, y_plus, dyplus_dyminus);
  return ends;
}

template <typename Derived, int NY, int NE>
void ModelImpl<Derived, NY, NE>::CompleteSectionJacobian(const double* y_in, const double* z,
                                                         const double* p, double* y_out,
                                                         double* dyout_dyin) const {
  std::array<Jet, NY> yj, oj;
  Seed(y_in, yj);
  derived().template Complete<Jet>(yj.data(), z, p, oj.data());
  Extract(oj, y_out, dyout_dyin);
}

}  // namespace hybridgait
