// Dynamics generated at build time from a mechanism's own kinematics (the double-precision hot
// path of Multibody<K>::Dynamics, used by the flows and the constrained dynamics).
//
// A model opts in by naming its mechanism in its header, after the mechanism's definition and
// before its first use:
//
//   HYBRIDGAIT_MULTIBODY_GENERATED(hybridgait::passive_biped::StanceMechanism);  // at global scope
//
// and by listing the mechanism in the build's generator (models/codegen/generate_dynamics.cc), with
// the line that includes the mechanism's generated double path in the model's translation unit of
// its flow (`#include "generated_<stem>.inc"` in its *_jacobians.cc, where the model's ModelImpl
// is instantiated: the generated code then inlines into the flow and guards). At build time that
// program traces the mechanism's templated kinematics and the layer's assembly of M(q), h(q, dq)
// and the contact kinematics with a symbolic scalar (hybridgait/multibody/codegen/trace.h) and
// writes the functions declared here as straight-line C++ into the build directory, with common
// subexpressions shared and structural zeros dropped. Parameters, gravity, masses and
// inertias are arguments of the generated code, not constants: the layer computes gravity, masses
// and inertias with the mechanism's Gravity and Inertias (once per parameter vector). Nothing else
// changes for the author: the kinematics are the same templates. The ceres::Jet path of Dynamics
// (exact Jacobians of the flows) runs generated code too: the same values with their partial
// derivatives with respect to q and dq (forward mode on the traced graph, codegen/derivatives.h),
// combined with the Jets' derivative parts by the chain rule.
// The contact heights of the guards (Multibody::ContactHeight for double) are generated as well.
// Every other path (impacts, energies, first-order and Coriolis passes) evaluates the kinematics
// generically.
#pragma once

namespace hybridgait::multibody {

// Primary template: no generated code for K (the layer evaluates the kinematics with Taylor2).
template <class K>
struct GeneratedDynamics {
  static constexpr bool kAvailable = false;
};

}  // namespace hybridgait::multibody

// Declares the generated functions of MECHANISM (a fully qualified type name). Arguments: q, dq
// (NQ each), p (the mechanism's kNumParameters), mass, inertia (NB each), gravity (2); outputs M
// (NQ x NQ, column-major), h (NQ; without the generalized forces), and for EvaluateWithContacts
// every contact's position (2 NC), Jacobian (NC blocks of 2 x NQ, column-major) and dJ/dt dq (2 NC).
// The *Derivatives variants write the same and the partial derivatives of each output array X of
// n entries, column-major: dX (n x NQ, d/dq) for M, position and jacobian, which depend on q only,
// and dX (n x 2 NQ: d/dq, then d/ddq) for h and bias. ContactHeights writes the height above the
// ground (y of the contact point) of every contact (NC) from q alone, for the models' guards.
#define HYBRIDGAIT_MULTIBODY_GENERATED(MECHANISM)                                                \
  template <>                                                                                    \
  struct hybridgait::multibody::GeneratedDynamics<MECHANISM> {                                   \
    static constexpr bool kAvailable = true;                                                     \
    static void Evaluate(const double* q, const double* dq, const double* p, const double* mass, \
                         const double* inertia, const double* gravity, double* M, double* h);    \
    static void EvaluateWithContacts(const double* q, const double* dq, const double* p,         \
                                     const double* mass, const double* inertia,                  \
                                     const double* gravity, double* M, double* h,                \
                                     double* position, double* jacobian, double* bias);          \
    static void EvaluateDerivatives(const double* q, const double* dq, const double* p,          \
                                    const double* mass, const double* inertia,                   \
                                    const double* gravity, double* M, double* h, double* dM,     \
                                    double* dh);                                                 \
    static void EvaluateWithContactsDerivatives(                                                 \
        const double* q, const double* dq, const double* p, const double* mass,                  \
        const double* inertia, const double* gravity, double* M, double* h, double* position,    \
        double* jacobian, double* bias, double* dM, double* dh, double* dposition,               \
        double* djacobian, double* dbias);                                                       \
    static void ContactHeights(const double* q, const double* p, double* height);                \
  }
