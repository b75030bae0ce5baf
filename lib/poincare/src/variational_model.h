// Internal to the cycles layer: the variational equations of a model's flow, as a right-hand side
// for an explicit integrator and as a hybrid model of their own.
//
// For a model with ny states and ns = ny + (number of parameter columns) sensitivity columns, the
// state u = [y; vec(S)] (S ny x ns, column-major) follows
//
//   y' = f(t, y, z, p),   S' = (df/dy) S + [0, df/dp],
//
// so S(t) = d y(t) / d (y(t0), p_selected) for S(t0) = [I, 0]. StrideSensitivity integrates this
// system between the logged events of a plain stride (two passes), or runs VariationalModel
// through the simulator so that the stride and its transition matrices come from one integration.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"

namespace hybridgait::cycles_internal {

// What the variational right-hand side needs: the model, the current segment's z and p, scratch.
struct VariationalData {
  const HybridModel* model = nullptr;
  int ny = 0;
  int ns = 0;               // sensitivities: ny state columns, then the parameter columns
  std::vector<int> params;  // parameters whose sensitivities follow the ny state ones
  Eigen::VectorXd pbuf, fp, fm;  // scratch for df/dp
  Eigen::MatrixXd jac;           // scratch for FlowJacobian (column-major ny x ny)
  const double* z = nullptr;
  const double* p = nullptr;

  // Sizes the scratch for `m` and the parameter columns `parameters` (indices into p, checked).
  void Init(const HybridModel& m, std::vector<int> parameters);
};

// df/dp_k at (t, y) added to *sd: central differences of the flow map in p (a smooth function,
// accurate to about 1e-9, no integration involved).
void AddParameterRate(VariationalData* d, int k, double t, const double* y,
                      Eigen::Map<Eigen::VectorXd>* sd);

// u' for u = [y; vec(S)], `user` a VariationalData*; returns 1 (recoverable: a smaller step) if
// f is not finite. Fixed-size code for the built-in models' state counts without parameter
// columns, general code otherwise.
using RhsFunction = int (*)(double t, const double* u, double* du, void* user);
RhsFunction VariationalRhsFor(int ny, int ns);

// The model's flow with its variational equations, as a HybridModel over u = [y; vec(S)] for the
// simulator: events, activity and jump sets are the inner model's (read from the y part), and
// every jump applies the inner jump map to y and resets S to [I, 0]. The event log of a stride
// of this model therefore holds in u_minus(k) the state before event k and the transition matrix
// of the flow segment that ends there, d y(t_k^-) / d (y(t_{k-1}^+), p_selected). A restart
// without a jump leaves S alone. Only what the Dormand-Prince simulator calls is available:
// FlowJacobian, JumpJacobian, CompleteSection and CompleteSectionJacobian throw Error.
// Not thread-safe (scratch space of its own); one per StrideSensitivity. `inner` must outlive it.
class VariationalModel final : public HybridModel {
 public:
  VariationalModel(const HybridModel& inner, std::vector<int> parameters);

  const HybridModel& inner() const { return inner_; }
  int inner_ny() const { return data_.ny; }
  int columns() const { return data_.ns; }

  void CheckParameters(const double* p) const override;
  void FlowMap(double t, const double* u, const double* z, const double* p,
               double* dudt) const override;
  void EventFunctions(double t, const double* u, const double* z, const double* p,
                      double* g) const override;
  bool EventActive(int event, double t, const double* u, const double* z,
                   const double* p) const override;
  bool JumpMap(int event, double t, const double* u_minus, const double* z_minus, const double* p,
               double* u_plus, double* z_plus) const override;
  void EventGradient(int event, double t, const double* u, const double* z, const double* p,
                     double* g, double* dgdu) const override;

  void CompleteSection(const double* y_in, const double* z, const double* p,
                       double* y_out) const override;
  void FlowJacobian(double t, const double* y, const double* z, const double* p, double* dydt,
                    double* dfdy) const override;
  bool JumpJacobian(int event, double t, const double* y_minus, const double* z_minus,
                    const double* p, double* y_plus, double* z_plus,
                    double* dyplus_dyminus) const override;
  void CompleteSectionJacobian(const double* y_in, const double* z, const double* p,
                               double* y_out, double* dyout_dyin) const override;

 private:
  [[noreturn]] void NotAvailable(const char* what) const;
  const HybridModel& inner_;
  mutable VariationalData data_;
  RhsFunction rhs_;
};

}  // namespace hybridgait::cycles_internal
