// LedgerModel: a model with extra continuous states that integrate quantities for bookkeeping
// tests (signed actuator work, damper dissipation, ...), for energy balances over a stride.
//
// The wrapped model's states come first, unchanged; the ledger states follow, start at 0, have
// the rates that `rates` computes from the wrapped model's state, and keep their values through
// every jump. Events, their activity and jump maps are the wrapped model's. Only the simulator's
// hot path is provided (no Jacobians: not for sensitivities or exact Floquet).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "hybridgait/core/model.h"

namespace hybridgait {

class LedgerModel final : public HybridModel {
 public:
  // rates(t, y, z, p, r): writes one rate per ledger state, from the wrapped model's state y.
  using Rates =
      std::function<void(double t, const double* y, const double* z, const double* p, double* r)>;

  LedgerModel(const HybridModel& base, const std::vector<std::string>& ledger, Rates rates)
      : HybridModel(base.name() + "_ledger", base.description() + ", with ledger states",
                    States(base, ledger), base.discrete_states(), base.parameters(), base.events(),
                    {}),
        base_(base),
        rates_(std::move(rates)) {}

  void FlowMap(double t, const double* y, const double* z, const double* p,
               double* dydt) const override {
    base_.FlowMap(t, y, z, p, dydt);
    rates_(t, y, z, p, dydt + base_.ny());
  }
  void EventFunctions(double t, const double* y, const double* z, const double* p,
                      double* g) const override {
    base_.EventFunctions(t, y, z, p, g);
  }
  bool EventActive(int e, double t, const double* y, const double* z,
                   const double* p) const override {
    return base_.EventActive(e, t, y, z, p);
  }
  bool JumpMap(int e, double t, const double* ym, const double* zm, const double* p, double* yp,
               double* zp) const override {
    const bool ends = base_.JumpMap(e, t, ym, zm, p, yp, zp);
    for (int i = base_.ny(); i < ny(); ++i) yp[i] = ym[i];
    return ends;
  }
  void CompleteSection(const double* in, const double*, const double*,
                       double* out) const override {
    for (int i = 0; i < ny(); ++i) out[i] = in[i];
  }
  // Not needed by the simulator.
  void FlowJacobian(double, const double*, const double*, const double*, double*,
                    double*) const override {}
  void EventGradient(int, double, const double*, const double*, const double*, double*,
                     double*) const override {}
  bool JumpJacobian(int, double, const double*, const double*, const double*, double*, double*,
                    double*) const override {
    return false;
  }
  void CompleteSectionJacobian(const double*, const double*, const double*, double*,
                               double*) const override {}

 private:
  static Layout States(const HybridModel& base, const std::vector<std::string>& ledger) {
    std::vector<Variable> v = base.continuous_states().variables();
    for (const std::string& name : ledger) v.push_back({name, "1", 0, "ledger state"});
    return Layout("continuous state", v);
  }

  const HybridModel& base_;
  Rates rates_;
};

}  // namespace hybridgait
