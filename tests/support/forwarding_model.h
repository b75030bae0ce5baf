// ForwardingModel: a HybridModel that hands every call to another model, for test models that
// change or watch one part of a model and keep the rest (override what differs).
//
// It is a plain HybridModel: it has no BoundFlow(), so a simulator calls its FlowMap through the
// virtual table (the path of a model written without ModelImpl).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"

namespace hybridgait::testing {

class ForwardingModel : public HybridModel {
 public:
  // The same model under the same name, layouts, events, section and outputs.
  explicit ForwardingModel(const HybridModel& base)
      : ForwardingModel(base, base.name(), base.description(), base.continuous_states(),
                        base.section(), {base.outputs().begin() + 1, base.outputs().end()}) {}

  void FlowMap(double t, const double* y, const double* z, const double* p,
               double* dydt) const override {
    base_.FlowMap(t, y, z, p, dydt);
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
    return base_.JumpMap(e, t, ym, zm, p, yp, zp);
  }
  void CompleteSection(const double* in, const double* z, const double* p,
                       double* out) const override {
    base_.CompleteSection(in, z, p, out);
  }
  void FlowJacobian(double t, const double* y, const double* z, const double* p, double* f,
                    double* j) const override {
    base_.FlowJacobian(t, y, z, p, f, j);
  }
  void EventGradient(int e, double t, const double* y, const double* z, const double* p,
                     double* g, double* dg) const override {
    base_.EventGradient(e, t, y, z, p, g, dg);
  }
  bool JumpJacobian(int e, double t, const double* ym, const double* zm, const double* p,
                    double* yp, double* zp, double* j) const override {
    return base_.JumpJacobian(e, t, ym, zm, p, yp, zp, j);
  }
  void CompleteSectionJacobian(const double* in, const double* z, const double* p, double* out,
                               double* j) const override {
    base_.CompleteSectionJacobian(in, z, p, out, j);
  }
  Eigen::VectorXd DefaultContinuousState() const override {
    return base_.DefaultContinuousState();
  }
  Eigen::VectorXd DefaultDiscreteState() const override { return base_.DefaultDiscreteState(); }
  void CheckParameters(const double* p) const override { base_.CheckParameters(p); }
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override {
    return base_.MechanicalEnergy(y, z, p);
  }
  void StrideOutputs(const StrideEnds& stride, double* values) const override {
    base_.StrideOutputs(stride, values);
  }

 protected:
  // A model over other continuous states (the base's first, then more), section and outputs (its
  // own, without the stride_time that HybridModel puts in front): a derived class overrides what
  // those change.
  ForwardingModel(const HybridModel& base, std::string name, std::string description, Layout y,
                  SectionSpec section, std::vector<OutputSpec> outputs)
      : HybridModel(std::move(name), std::move(description), std::move(y), base.discrete_states(),
                    base.parameters(), base.events(), std::move(section), std::move(outputs)),
        base_(base) {}

  const HybridModel& base() const { return base_; }

 private:
  const HybridModel& base_;
};

}  // namespace hybridgait::testing
