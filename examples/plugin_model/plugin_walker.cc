// plugin_walker: Garcia's simplest walking model written as a plugin (docs/model_authors_guide.md,
// "A model outside hybridgait"). M. Garcia, A. Chatterjee, A. Ruina, M. Coleman, "The Simplest
// Walking Model: Stability, Complexity, and Scaling", ASME J. Biomech. Eng. 120:281-288, 1998.
//
// A point-mass hip on two massless legs of length 1 walks down a slope; gravity and hip mass are
// 1, time runs in sqrt(l/g). States: theta (stance leg from the slope normal), its rate, phi
// (swing leg from the stance leg), its rate. One event, heelstrike (phi = 2 theta with the stance
// leg past the normal), swaps the legs and ends the stride. It is the built-in simplest_walker
// model written again from the paper, so that its gaits can be checked against that one's.
#include <cmath>
#include <memory>

#include "hybridgait/core/model_impl.h"
#include "hybridgait/core/plugin.h"

namespace {

using hybridgait::Direction;
using hybridgait::Layout;

enum : int { kTheta, kDTheta, kPhi, kDPhi };  // continuous states
constexpr int kSlope = 0;                    // the one parameter

// The long-period (stable) gait at slope 0.009 (Garcia et al. 1998), on the section.
constexpr double kTheta0 = 0.20031090049483, kDTheta0 = -0.19983247291764;

class PluginWalker final : public hybridgait::ModelImpl<PluginWalker, 4, 1> {
 public:
  PluginWalker()
      : ModelImpl(
            "plugin_walker", "the simplest walking model (Garcia et al. 1998), built as a plugin",
            Layout("continuous state",
                   {{"theta", "rad", kTheta0, "stance leg from the slope normal"},
                    {"dtheta", "rad/sqrt(l/g)", kDTheta0, "stance-leg rate"},
                    {"phi", "rad", 2 * kTheta0, "swing leg from the stance leg"},
                    {"dphi", "rad/sqrt(l/g)", (1 - std::cos(2 * kTheta0)) * kDTheta0,
                     "inter-leg rate"}}),
            Layout("discrete state", {}),
            Layout("parameter", {hybridgait::Bounded({"slope", "rad", 0.009, "slope, downhill"},
                                                     -M_PI / 2, M_PI / 2, true, true)}),
            {{"heelstrike", Direction::kRising, 0, "the swing foot reaches the ground"}},
            hybridgait::SectionSpec{{"theta", "dtheta"}, {"theta", "dtheta"}, {"phi", "dphi"},
                                    "just after heelstrike"},
            hybridgait::WalkerOutputs("l", "sqrt(g*l)")) {}

  // Garcia et al. eq. (9) for a vanishing foot mass.
  template <typename T>
  void Flow(double, const T* x, const double*, const double* p, T* rate) const {
    using std::cos;
    using std::sin;
    const T fall = sin(x[kTheta] - p[kSlope]);
    const T lean = cos(x[kTheta] - p[kSlope]);
    const T swing = sin(x[kPhi]);
    rate[kTheta] = x[kDTheta];
    rate[kDTheta] = fall;
    rate[kPhi] = x[kDPhi];
    rate[kDPhi] = fall + x[kDTheta] * x[kDTheta] * swing - lean * swing;
  }
  template <typename T>
  void Guards(double, const T* x, const double*, const double*, T* g) const {
    g[0] = x[kPhi] - 2.0 * x[kTheta];
  }
  bool Active(int, double, const double* x, const double*, const double*) const {
    return x[kTheta] < 0;  // the swing foot's scuffing at mid-swing does not count
  }
  // Eq. (10): the legs swap, angular momentum about the new stance foot is kept.
  template <typename T>
  bool Jump(int, double, const T* x, const double*, const double*, T* after, double*) const {
    using std::cos;
    const T c = cos(2.0 * x[kTheta]);
    after[kTheta] = -x[kTheta];
    after[kDTheta] = c * x[kDTheta];
    after[kPhi] = -2.0 * x[kTheta];
    after[kDPhi] = c * (1.0 - c) * x[kDTheta];
    return true;
  }
  template <typename T>
  void Complete(const T* x, const double*, const double*, T* out) const {
    using std::cos;
    out[kTheta] = x[kTheta];
    out[kDTheta] = x[kDTheta];
    out[kPhi] = 2.0 * x[kTheta];
    out[kDPhi] = (1.0 - cos(2.0 * x[kTheta])) * x[kDTheta];
  }
  void StrideOutputs(const hybridgait::StrideEnds& s, double* values) const override {
    values[1] = 2.0 * std::sin(std::abs(s.y_minus[kTheta]));  // step length
  }
};

// The stick figure for `hybridgait animate`: stance foot at the origin, legs of length 1.
hybridgait::Figure Draw(const double* x, const double*, const double* p) {
  using hybridgait::FigurePartKind;
  const Eigen::Vector2d foot(0, 0), hip(-std::sin(x[kTheta]), std::cos(x[kTheta]));
  const Eigen::Vector2d swing =
      hip + Eigen::Vector2d(std::sin(x[kTheta] - x[kPhi]), -std::cos(x[kTheta] - x[kPhi]));
  hybridgait::Figure f;
  f.slope = p[kSlope];
  f.Add(FigurePartKind::kLink, foot, hip);
  f.Add(FigurePartKind::kLink, hip, swing);
  f.Add(FigurePartKind::kFoot, foot, foot);
  f.Add(FigurePartKind::kFoot, swing, swing);
  f.Add(FigurePartKind::kBody, hip, hip, 0.08);
  f.Stand(foot, hip);
  return f;
}

void RegisterModels(hybridgait::PluginRegistrar& models) {
  models.Register("plugin_walker", [] { return std::make_unique<PluginWalker>(); },
                  hybridgait::ModelDrawing{&Draw, nullptr});
}

}  // namespace

HYBRIDGAIT_PLUGIN("plugin_walker", RegisterModels)
