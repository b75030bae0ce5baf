// The integrator interface under the hybrid simulator's event logic.
//
// An Integrator integrates dy/dt = f(t, y) and stops at the first sign change of any component of a
// root function g(t, y) in its allowed direction (CVODE's rootfinding semantics). Everything about
// events - activity, directions of the model's guards, restarts on a guard, simultaneous events,
// chatter, statuses - lives above this interface in Simulator, so a second integrator (for example an
// explicit Dormand-Prince 5(4) with dense output, which beats CVODE's Adams on very cheap right-hand
// sides, see BENCHMARKS.md) can be added without touching that logic.
#pragma once

#include <memory>

#include "hybridgait/sim/simulator_options.h"

namespace hybridgait {

class Integrator {
 public:
  // The ODE and its root function. Callbacks return 0 on success, > 0 for a recoverable failure
  // (the integrator retries with a smaller step), < 0 for a fatal one. They must not throw.
  struct Problem {
    int ny = 0;  // number of states
    int ng = 0;  // number of root functions
    int (*rhs)(double t, const double* y, double* dydt, void* user) = nullptr;
    int (*roots)(double t, const double* y, double* g, void* user) = nullptr;
    const int* directions = nullptr;  // ng entries: +1 rising only, -1 falling only, 0 both
    void* user = nullptr;
    // The argument rhs gets instead of `user`, if not null (a model's BoundFlow with its
    // HybridModel::FlowBinding, while the root function keeps the simulator's `user`).
    void* rhs_user = nullptr;
    // Dormand-Prince only: rhs does not test its values, the integrator tests each step's stages
    // for finiteness itself (once per step instead of once per call). A non-finite stage rejects
    // the step as a recoverable failure does; saw_nonfinite() tells, after a kFailure, whether
    // non-finite values were part of it.
    bool integrator_checks_finite = false;

    void* RhsUser() const { return rhs_user != nullptr ? rhs_user : user; }
  };

  enum class Outcome {
    kReachedTout,  // integrated to tout without a root
    kRoot,         // stopped at a root; see roots_found()
    kFailure,      // the integrator or a callback failed; see last_error()
  };

  virtual ~Integrator() = default;

  // Restarts at (t0, y0) with no step history (after a jump). Counters are kept.
  virtual void Reset(double t0, const double* y0) = 0;
  // Never steps past t_stop (the end of the current stride's time budget).
  virtual void SetStopTime(double t_stop) = 0;
  // The most steps the next Advance may take (>= 1; the rest of the current stride's step budget).
  virtual void SetStepLimit(long steps) = 0;
  // Integrates toward tout; returns with *t and y at tout or at the first root.
  virtual Outcome Advance(double tout, double* t, double* y) = 0;
  // After kRoot: for each root function, +1 or -1 for the direction of its crossing, 0 if none.
  virtual const int* roots_found() const = 0;
  // State at time t inside the last step (dense output). False if t lies outside it.
  virtual bool Interpolate(double t, double* y) const = 0;
  // Start of the last step taken (its end is the integrator's internal time).
  virtual double last_step_start() const = 0;
  // Adds the work counted since construction to *counters (steps, rhs_evals, root_evals).
  virtual void AddCounters(SimulationCounters* counters) const = 0;
  // Human-readable reason of the last kFailure.
  virtual const char* last_error() const = 0;
  // Whether a right-hand side value was not finite since the last Reset, found by the integrator
  // itself (Problem::integrator_checks_finite; false otherwise).
  virtual bool saw_nonfinite() const { return false; }
};

// CVODE (from SUNDIALS' CVODES library) with rootfinding: Adams + fixed-point iteration, or BDF +
// Newton with a dense linear solver and `jacobian` (column-major ny x ny, may be null for
// difference quotients). Memory is made once; Reset() is CVodeReInit.
using JacobianFn = int (*)(double t, const double* y, double* jac, void* user);
std::unique_ptr<Integrator> MakeCvodeIntegrator(const Integrator::Problem& problem,
                                                const SimulatorOptions& options,
                                                JacobianFn jacobian = nullptr);

// Explicit Dormand-Prince 5(4) with its continuous extension; rootfinding by the Illinois method on
// the dense output. No Jacobian needed; for non-stiff models with cheap right-hand sides. For the
// state counts of the built-in models (2, 4, 6, 16; and 20, a 4-state model with its 4 x 4
// sensitivities) a variant compiled for that size is used (the
// same arithmetic in the same order, so the same results bit for bit); any_size = true always
// takes the general one (for checks of the fixed-size variants).
std::unique_ptr<Integrator> MakeDopri5Integrator(const Integrator::Problem& problem,
                                                 const SimulatorOptions& options,
                                                 bool any_size = false);

}  // namespace hybridgait
