// The quadruped floor (quadruped_floor.h) against the model specification's check values and
// against hybridgait's simulator: the floor is an independent implementation, so agreement checks
// both. Strides at rtol 1e-10, atol 1e-12 (the benchmark's tolerances); the two integrations take
// different steps (the floor goes through the power kinks without a restart), so their end
// states agree to the integration error, here 1e-8.
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hand_loops.h"
#include "hybridgait/sim/simulator.h"
#include "quadruped_floor.h"

namespace hybridgait::bench::quadruped_floor {
namespace {

// The default state of models/bounding_quadruped/README.md (section 3).
constexpr double kY0[kN] = {0.0, 0.7, 1.15, 0.0, 0.01, 0.15, -0.32, 0.64,
                            1.07, -0.57, 0.01, 0.89, 0.97, 0.10, 0.0, 0.0};

// The flow of every contact phase at the default state, against the specification's check values
// (section 9, computed there by an independent sympy derivation).
TEST(QuadrupedFloor, FlowOfEveryPhaseMatchesTheSpecificationsCheckValues) {
  struct Case {
    bool front, back;
    double ddq[7];  // dydt at the velocity slots
    double lambda_fy, lambda_by, work_rate;
  };
  const Case cases[] = {
      {false, false,
       {-0.831400631979054, -0.9617969363546061, -0.5495244701159239, 4.159881566983676,
        1.5229578030127238, 11.181851592831375, 0.5021275833428765},
       0, 0, 0.3300094875621065},
      {true, true,
       {-0.45126956567910015, -0.9817816083995555, -0.5887302758473218, 1.4011558770121615,
        -0.8169094229038104, 0.8255209091991346, 0.5177116386588484},
       0.1419103751931758, -0.007605908764954849, 0.3300094875621065},
      {true, false,
       {-0.7560980886036253, -0.9844177872812141, -0.5804242386437753, 1.6536314235837484,
        -0.9025195458605242, 11.086152597310331, 0.5011789736337499},
       0.14384795150452043, 0, 0.3300094875621065},
      {false, true,
       {-0.5193413292815795, -0.9608701866716951, -0.5602240450299001, 3.720111007730494,
        1.6114194516169444, 0.8635386073379153, 0.5185350991208485},
       0, -0.007636560041860755, 0.3300094875621065},
  };
  for (const Case& c : cases) {
    Floor floor;
    const int roots_front[Floor::kNg] = {1, 0, 0, 0, 0, 0, 0, 0, 0};
    const int roots_back[Floor::kNg] = {0, 0, 1, 0, 0, 0, 0, 0, 0};
    double y[kN];
    std::copy(kY0, kY0 + kN, y);
    // Close the contacts through the touchdown maps, then evaluate at the default state again.
    if (c.front) floor.Jump(roots_front, 0, y);
    if (c.back) floor.Jump(roots_back, 0, y);
    Floor::Eval e;
    floor.Evaluate(kY0, &e);
    double f[kN];
    floor.Rhs(0, kY0, f);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(f[2 * i], kY0[2 * i + 1], 0);
      EXPECT_NEAR(f[2 * i + 1], c.ddq[i], 1e-13) << "phase F" << c.front << " B" << c.back;
    }
    EXPECT_NEAR(f[kTime], 1, 0);
    EXPECT_NEAR(f[kWork], c.work_rate, 1e-14);
    EXPECT_NEAR(e.lambda_y[0], c.lambda_fy, 1e-13);
    EXPECT_NEAR(e.lambda_y[1], c.lambda_by, 1e-13);
  }
}

// The touchdown impacts at the default state (as if it were a pre-impact state), against the
// specification's dq+ values: single contact front, single back, and double contact.
TEST(QuadrupedFloor, TouchdownImpactsMatchTheSpecificationsCheckValues) {
  const int front[Floor::kNg] = {1, 0, 0, 0, 0, 0, 0, 0, 0};
  const int back[Floor::kNg] = {0, 0, 1, 0, 0, 0, 0, 0, 0};
  const double dq_front[7] = {0.7432332344051349, -0.012987244609758712, 0.1322596040459249,
                              -0.7412022827312227, 0.2992324922697561, 0.8350566087114768,
                              0.09945537741389165};
  const double dq_back[7] = {0.7537214345708856, 0.0001595412218887313, 0.14815805358562026,
                             0.5642928984301907, -0.5547712065416891, -0.8858738339288631,
                             -0.12528923214312615};
  const double dq_both[7] = {0.7950584581518741, -0.012539056365864542, 0.13084745851442195,
                             -0.7841267491365286, 0.31378744183501095, -0.9089603297281373,
                             -0.12578928389343066};
  const auto check = [](const double* y, const double* dq, const char* what) {
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(y[2 * i], kY0[2 * i], 0) << what;
      EXPECT_NEAR(y[2 * i + 1], dq[i], 1e-13) << what << " dq[" << i << "]";
    }
  };
  double y[kN];
  Floor f1;
  std::copy(kY0, kY0 + kN, y);
  f1.Jump(front, 0, y);
  check(y, dq_front, "front");
  Floor f2;
  std::copy(kY0, kY0 + kN, y);
  f2.Jump(back, 0, y);
  check(y, dq_back, "back");
  // Double contact: the back foot in stance (its own impact first, then the front touchdown at
  // the default state's velocities).
  Floor f3;
  std::copy(kY0, kY0 + kN, y);
  f3.Jump(back, 0, y);
  std::copy(kY0, kY0 + kN, y);
  f3.Jump(front, 0, y);
  check(y, dq_both, "double");
}

// One stride from the default state: the floor's loops against the simulator with the same
// integrator and tolerances.
template <class Loop>
void ExpectSameStride(IntegratorMethod method, double tol) {
  const auto model = BuiltinModels().Create("bounding_quadruped");
  SimulatorOptions o;
  o.method = method;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  Simulator sim(*model, o);
  const SimulationResult r = sim.Simulate(model->DefaultContinuousState(),
                                          model->DefaultDiscreteState(),
                                          model->DefaultParameters(), 1);
  ASSERT_TRUE(r.ok()) << r.message;
  Floor floor;
  Loop loop(&floor, 1e-10, 1e-12);
  double y[kN], t = 0;
  LoopCounters c;
  ASSERT_TRUE(loop.Stride(kY0, 10, y, &t, &c));
  EXPECT_EQ(c.events, r.counters.events);
  EXPECT_NEAR(t, r.t_final, tol);
  for (int i = 0; i < kN; ++i) EXPECT_NEAR(y[i], r.y_final[i], tol) << "state " << i;
  EXPECT_FALSE(floor.Stance(0) || floor.Stance(1));
}

TEST(QuadrupedFloor, Dopri5StrideMatchesTheSimulator) {
  ExpectSameStride<HandDopri5<Floor>>(IntegratorMethod::kDopri5, 1e-8);
}

TEST(QuadrupedFloor, CvodeAdamsStrideMatchesTheSimulator) {
  ExpectSameStride<HandCvode<Floor>>(IntegratorMethod::kAdams, 1e-8);
}

// Both strides converge to the same one: at rtol 1e-10 the simulator's and the floor's end states
// are within their integration error (1e-8, in posWork, whose integrand has kinks) of the floor
// at rtol 1e-13, and at rtol 1e-12 within 1e-9 of it.
TEST(QuadrupedFloor, SimulatorAndFloorConvergeToTheSameStride) {
  const auto model = BuiltinModels().Create("bounding_quadruped");
  const auto floor_stride = [](double rtol, double* y) {
    Floor floor;
    HandDopri5<Floor> loop(&floor, rtol, rtol * 1e-2);
    double t = 0;
    LoopCounters c;
    return loop.Stride(kY0, 10, y, &t, &c);
  };
  double reference[kN];
  ASSERT_TRUE(floor_stride(1e-13, reference));
  for (const auto& [rtol, tol] : {std::pair{1e-10, 3e-8}, std::pair{1e-12, 1e-9}}) {
    SimulatorOptions o;
    o.method = IntegratorMethod::kDopri5;
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
    Simulator sim(*model, o);
    const SimulationResult r = sim.Simulate(model->DefaultContinuousState(),
                                            model->DefaultDiscreteState(),
                                            model->DefaultParameters(), 1);
    ASSERT_TRUE(r.ok()) << r.message;
    double y[kN];
    ASSERT_TRUE(floor_stride(rtol, y));
    for (int i = 0; i < kN; ++i) {
      EXPECT_NEAR(r.y_final[i], reference[i], tol) << "simulator, rtol " << rtol << ", state " << i;
      EXPECT_NEAR(y[i], reference[i], tol) << "floor, rtol " << rtol << ", state " << i;
    }
  }
}

}  // namespace
}  // namespace hybridgait::bench::quadruped_floor
