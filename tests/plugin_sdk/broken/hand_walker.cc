// hand_walker: the simplest walking model (Garcia et al. 1998, as examples/plugin_model) written
// against HybridModel directly, with hand-written derivatives, one of them wrong: the derivative
// of the swing leg's acceleration with respect to theta leaves out the term that comes from
// cos(theta - slope). `hybridgait check-model hand_walker` must find it (the ctest plugin_sdk,
// tests/plugin_sdk/check.py); the rest of the model passes its contract.
#include <cmath>
#include <memory>

#include "hybridgait/core/model.h"
#include "hybridgait/core/plugin.h"

namespace {

using hybridgait::Direction;
using hybridgait::Layout;

enum : int { kTheta, kDTheta, kPhi, kDPhi };
constexpr int kN = 4;
constexpr double kTheta0 = 0.20031090049483, kDTheta0 = -0.19983247291764;

class HandWalker final : public hybridgait::HybridModel {
 public:
  HandWalker()
      : HybridModel(
            "hand_walker", "the simplest walking model with hand-written (wrong) derivatives",
            Layout("continuous state",
                   {{"theta", "rad", kTheta0, "stance leg from the slope normal"},
                    {"dtheta", "rad/sqrt(l/g)", kDTheta0, "stance-leg rate"},
                    {"phi", "rad", 2 * kTheta0, "swing leg from the stance leg"},
                    {"dphi", "rad/sqrt(l/g)", (1 - std::cos(2 * kTheta0)) * kDTheta0,
                     "inter-leg rate"}}),
            Layout("discrete state", {}),
            Layout("parameter", {{"slope", "rad", 0.009, "slope, downhill"}}),
            {{"heelstrike", Direction::kRising, 0, "the swing foot reaches the ground"}},
            hybridgait::SectionSpec{{"theta", "dtheta"}, {"theta", "dtheta"}, {"phi", "dphi"},
                                    "just after heelstrike"}) {}

  void FlowMap(double, const double* x, const double*, const double* p,
               double* rate) const override {
    const double fall = std::sin(x[kTheta] - p[0]), lean = std::cos(x[kTheta] - p[0]);
    const double swing = std::sin(x[kPhi]);
    rate[kTheta] = x[kDTheta];
    rate[kDTheta] = fall;
    rate[kPhi] = x[kDPhi];
    rate[kDPhi] = fall + x[kDTheta] * x[kDTheta] * swing - lean * swing;
  }
  void FlowJacobian(double t, const double* x, const double* z, const double* p, double* rate,
                    double* j) const override {
    FlowMap(t, x, z, p, rate);
    const double lean = std::cos(x[kTheta] - p[0]);
    for (int k = 0; k < kN * kN; ++k) j[k] = 0;
    const auto at = [j](int row, int col) -> double& { return j[row + kN * col]; };
    at(kTheta, kDTheta) = 1;
    at(kDTheta, kTheta) = lean;
    at(kPhi, kDPhi) = 1;
    // The bug: d/dtheta of -cos(theta - slope) sin(phi), sin(theta - slope) sin(phi), is missing.
    at(kDPhi, kTheta) = lean;
    at(kDPhi, kDTheta) = 2 * x[kDTheta] * std::sin(x[kPhi]);
    at(kDPhi, kPhi) = (x[kDTheta] * x[kDTheta] - lean) * std::cos(x[kPhi]);
  }
  void EventFunctions(double, const double* x, const double*, const double*,
                      double* g) const override {
    g[0] = x[kPhi] - 2 * x[kTheta];
  }
  void EventGradient(int, double t, const double* x, const double* z, const double* p, double* g,
                     double* grad) const override {
    EventFunctions(t, x, z, p, g);
    grad[kTheta] = -2;
    grad[kDTheta] = 0;
    grad[kPhi] = 1;
    grad[kDPhi] = 0;
  }
  bool EventActive(int, double, const double* x, const double*, const double*) const override {
    return x[kTheta] < 0;
  }
  bool JumpMap(int, double, const double* x, const double*, const double*, double* after,
               double*) const override {
    const double c = std::cos(2 * x[kTheta]);
    after[kTheta] = -x[kTheta];
    after[kDTheta] = c * x[kDTheta];
    after[kPhi] = -2 * x[kTheta];
    after[kDPhi] = c * (1 - c) * x[kDTheta];
    return true;
  }
  bool JumpJacobian(int event, double t, const double* x, const double* z, const double* p,
                    double* after, double* z_after, double* j) const override {
    JumpMap(event, t, x, z, p, after, z_after);
    const double c = std::cos(2 * x[kTheta]), dc = -2 * std::sin(2 * x[kTheta]);
    for (int k = 0; k < kN * kN; ++k) j[k] = 0;
    const auto at = [j](int row, int col) -> double& { return j[row + kN * col]; };
    at(kTheta, kTheta) = -1;
    at(kDTheta, kTheta) = dc * x[kDTheta];
    at(kDTheta, kDTheta) = c;
    at(kPhi, kTheta) = -2;
    at(kDPhi, kTheta) = dc * (1 - 2 * c) * x[kDTheta];
    at(kDPhi, kDTheta) = c * (1 - c);
    return true;
  }
  void CompleteSection(const double* x, const double*, const double*, double* out) const override {
    const double theta = x[kTheta], dtheta = x[kDTheta];
    out[kTheta] = theta;
    out[kDTheta] = dtheta;
    out[kPhi] = 2 * theta;
    out[kDPhi] = (1 - std::cos(2 * theta)) * dtheta;
  }
  void CompleteSectionJacobian(const double* x, const double* z, const double* p, double* out,
                               double* j) const override {
    CompleteSection(x, z, p, out);
    for (int k = 0; k < kN * kN; ++k) j[k] = 0;
    const auto at = [j](int row, int col) -> double& { return j[row + kN * col]; };
    at(kTheta, kTheta) = 1;
    at(kDTheta, kDTheta) = 1;
    at(kPhi, kTheta) = 2;
    at(kDPhi, kTheta) = 2 * std::sin(2 * x[kTheta]) * x[kDTheta];
    at(kDPhi, kDTheta) = 1 - std::cos(2 * x[kTheta]);
  }
};

void RegisterModels(hybridgait::PluginRegistrar& models) {
  models.Register("hand_walker", [] { return std::make_unique<HandWalker>(); });
}

}  // namespace

HYBRIDGAIT_PLUGIN("hand_walker", RegisterModels)
