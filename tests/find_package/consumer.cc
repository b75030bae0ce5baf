// Simulates one bounce of a ball defined here, through an installed hybridgait, and reads the
// impact time back from the simulation's JSON document (the results and text layers).
#include <cmath>
#include <cstdio>

#include <hybridgait/core/model_impl.h>
#include <hybridgait/results/simulation_json.h>
#include <hybridgait/sim/simulator.h>
#include <hybridgait/text/json.h>

namespace {

class Ball final : public hybridgait::ModelImpl<Ball, 2, 1> {
 public:
  Ball()
      : ModelImpl("ball", "bouncing ball",
                  hybridgait::Layout("continuous state", {{"h", "m", 1, ""}, {"v", "m/s", 0, ""}}),
                  hybridgait::Layout("discrete state", {}),
                  hybridgait::Layout("parameter", {{"g", "m/s^2", 9.81, ""}}),
                  {{"impact", hybridgait::Direction::kFalling, 0, ""}}, {}) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double* p, T* dydt) const {
    dydt[0] = y[1];
    dydt[1] = T(-p[0]);
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double*, T* g) const {
    g[0] = y[0];
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double*, T* y_plus, double*) const {
    y_plus[0] = y[0];
    y_plus[1] = -0.5 * y[1];
    return true;
  }
};

}  // namespace

int main() {
  const Ball ball;
  hybridgait::Simulator sim(ball);
  const auto r = sim.Simulate(ball.DefaultContinuousState(), Eigen::VectorXd(0),
                              ball.DefaultParameters(), 1);
  const double exact = std::sqrt(2.0 / 9.81);
  const hybridgait::Json doc = hybridgait::SimulationToJson(
      ball, ball.DefaultParameters(), ball.DefaultContinuousState(), Eigen::VectorXd(0), 1, r);
  const double from_json =
      hybridgait::Json::parse(hybridgait::DumpJson(doc))["events"][0]["time"].get<double>();
  std::printf("impact at %.12f (exact %.12f, JSON %.12f)\n", r.events[0].time, exact, from_json);
  return r.ok() && std::abs(r.events[0].time - exact) < 1e-8 && from_json == r.events[0].time ? 0
                                                                                               : 1;
}
