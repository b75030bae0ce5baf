// LedgerModel: a model with extra continuous states that integrate quantities for bookkeeping
// tests (signed actuator work, damper dissipation, ...), for energy balances over a stride.
//
// The wrapped model's states come first, unchanged; the ledger states follow, start at 0, have
// the rates that `rates` computes from the wrapped model's state, and keep their values through
// every jump. Events, their activity and jump maps are the wrapped model's. Only the simulator's
// needs are provided: the flow's and the jumps' Jacobians throw (not for sensitivities or exact
// Floquet).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "forwarding_model.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {

class LedgerModel final : public testing::ForwardingModel {
 public:
  // rates(t, y, z, p, r): writes one rate per ledger state, from the wrapped model's state y.
  using Rates =
      std::function<void(double t, const double* y, const double* z, const double* p, double* r)>;

  LedgerModel(const HybridModel& base, const std::vector<std::string>& ledger, Rates rates)
      : ForwardingModel(base, base.name() + "_ledger", base.description() + ", with ledger states",
                        States(base, ledger), {}, {}),
        rates_(std::move(rates)) {}

  void FlowMap(double t, const double* y, const double* z, const double* p,
               double* dydt) const override {
    base().FlowMap(t, y, z, p, dydt);
    rates_(t, y, z, p, dydt + base().ny());
  }
  bool JumpMap(int e, double t, const double* ym, const double* zm, const double* p, double* yp,
               double* zp) const override {
    const bool ends = base().JumpMap(e, t, ym, zm, p, yp, zp);
    for (int i = base().ny(); i < ny(); ++i) yp[i] = ym[i];
    return ends;
  }
  void CompleteSection(const double* in, const double*, const double*,
                       double* out) const override {
    for (int i = 0; i < ny(); ++i) out[i] = in[i];
  }
  // The guards do not depend on the ledger states (the simulator's holds at a restart use this).
  void EventGradient(int e, double t, const double* y, const double* z, const double* p,
                     double* g, double* dgdy) const override {
    base().EventGradient(e, t, y, z, p, g, dgdy);
    for (int i = base().ny(); i < ny(); ++i) dgdy[i] = 0;
  }
  void FlowJacobian(double, const double*, const double*, const double*, double*,
                    double*) const override {
    throw Error("LedgerModel: no flow Jacobian (simulation only)");
  }
  bool JumpJacobian(int, double, const double*, const double*, const double*, double*, double*,
                    double*) const override {
    throw Error("LedgerModel: no jump Jacobian (simulation only)");
  }
  void CompleteSectionJacobian(const double*, const double*, const double*, double*,
                               double*) const override {
    throw Error("LedgerModel: no section Jacobian (simulation only)");
  }
  // The layout's defaults (the ledger at 0) and no stride outputs of its own.
  Eigen::VectorXd DefaultContinuousState() const override {
    return HybridModel::DefaultContinuousState();
  }
  void StrideOutputs(const StrideEnds&, double*) const override {}

 private:
  static Layout States(const HybridModel& base, const std::vector<std::string>& ledger) {
    std::vector<Variable> v = base.continuous_states().variables();
    for (const std::string& name : ledger) v.push_back({name, "1", 0, "ledger state"});
    return Layout("continuous state", v);
  }

  Rates rates_;
};

}  // namespace hybridgait
