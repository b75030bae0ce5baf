// The multibody layer's caches (per-parameter set-up, last constrained solve) return exactly what
// the plain computation does, compared bit for bit across states, contact sets, inputs and
// parameter changes. On the passive biped the reference is the same mechanism with kNumParameters
// undeclared (no caching), which checks both caches; on the quadruped the last-solve cache is checked
// against SolveConstrainedDynamics, the same solve without that cache (a second, uncached
// instantiation of the quadruped's mechanism would cost this file minutes of compile time).
#include <array>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "bounding_quadruped/bounding_quadruped.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait {
namespace {

using multibody::ContactSet;

struct PlainStance : passive_biped::StanceMechanism {
  static constexpr int kNumParameters = -1;
};

TEST(MultibodyCaches, PassiveBipedFlowEqualsThePlainComputationAcrossParameterChanges) {
  const multibody::Multibody<passive_biped::StanceMechanism> cached;
  const multibody::Multibody<PlainStance> plain;
  const PassiveBiped model;
  Eigen::VectorXd p = model.DefaultParameters();
  for (int round = 0; round < 3; ++round) {
    if (round == 1) p[passive_biped::kSlope] += 0.01;  // gravity changes
    if (round == 2) p[passive_biped::kM2] *= 1.5;       // inertias change
    for (int k = 0; k < 20; ++k) {
      const double s = k / 20.0;
      const double y[4] = {0.3 - 0.6 * s, -0.5 - 0.2 * s, -0.6 + 1.2 * s, 0.5 + 0.4 * s};
      double a[4], b[4];
      cached.StateDerivative(y, {0, 2}, {1, 3}, p.data(), a);
      plain.StateDerivative(y, {0, 2}, {1, 3}, p.data(), b);
      for (int i = 0; i < 4; ++i) EXPECT_EQ(a[i], b[i]) << "round " << round << " state " << k;
    }
  }
}

TEST(MultibodyCaches, QuadrupedConstrainedSolveEqualsThePlainOneForEveryContactSet) {
  const std::unique_ptr<HybridModel> model = MakeBoundingQuadruped();
  const auto& quadruped = static_cast<const BoundingQuadruped&>(*model);
  using Body = multibody::Multibody<bounding_quadruped::Mechanism>;
  const Body cached;
  Eigen::VectorXd p = model->DefaultParameters();
  const Eigen::VectorXd y = model->DefaultContinuousState();
  double q[7], dq[7], u[8];
  for (int i = 0; i < 7; ++i) {
    q[i] = y[bounding_quadruped::kQ[static_cast<size_t>(i)]];
    dq[i] = y[bounding_quadruped::kDQ[static_cast<size_t>(i)]];
  }
  quadruped.MotorStates(0.3, p.data(), u);
  using V = Body::VectorQ<double>;
  using L = Body::ContactVectors<double>;
  const auto expect_same = [&](ContactSet set, const char* what) {
    V a, b;
    L la, lb;
    // Twice through the cached path (the second call is a hit), each time against the solve
    // without the cache.
    for (int call = 0; call < 2; ++call) {
      const auto sa = cached.ConstrainedDynamics(q, dq, p.data(), set, &a, &la, u);
      const auto sb = cached.SolveConstrainedDynamics(q, dq, p.data(), set, &b, &lb, u);
      EXPECT_EQ(sa, sb) << what;
      for (int i = 0; i < 7; ++i) EXPECT_EQ(a[i], b[i]) << what << " ddq " << i;
      for (int c = 0; c < 2; ++c) {
        EXPECT_EQ(la[c][0], lb[c][0]) << what;
        EXPECT_EQ(la[c][1], lb[c][1]) << what;
      }
    }
  };
  for (unsigned bits = 0; bits < 4; ++bits) {
    const ContactSet set = ContactSet::FromBits(bits);
    expect_same(set, "default state");
    dq[2] += 0.1;  // a different state: a miss
    expect_same(set, "changed velocity");
    u[3] += 0.05;  // different inputs
    expect_same(set, "changed input");
    p[bounding_quadruped::kSlope] = 0.02 * (bits + 1);  // different gravity
    expect_same(set, "changed slope");
    p[bounding_quadruped::kM3] += 0.01;  // different inertias
    expect_same(set, "changed mass");
  }
  // Without inputs (nullptr) after a call with inputs at otherwise the same arguments.
  V a, b;
  L la, lb;
  cached.ConstrainedDynamics(q, dq, p.data(), ContactSet::Of({0}), &a, &la, u);
  cached.ConstrainedDynamics<double>(q, dq, p.data(), ContactSet::Of({0}), &a, &la, nullptr);
  cached.SolveConstrainedDynamics<double>(q, dq, p.data(), ContactSet::Of({0}), &b, &lb, nullptr);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(a[i], b[i]);
}

// The model's lift-off guards read the contact forces of the last flow evaluation when the state
// is the same, and solve afresh otherwise: both give the guards of a fresh model.
TEST(MultibodyCaches, QuadrupedGuardsEqualAFreshEvaluation) {
  // Through the HybridModel interface (virtual calls: the flow is compiled in the model's library).
  const std::unique_ptr<HybridModel> model = MakeBoundingQuadruped();
  const Eigen::VectorXd p = model->DefaultParameters();
  // Fixed-size copies: GCC 12 sees a possible null data() of a dynamic vector through the inlined
  // flow (-Wnull-dereference).
  std::array<double, 16> y;
  const Eigen::VectorXd y_default = model->DefaultContinuousState();
  for (int i = 0; i < 16; ++i) y[static_cast<size_t>(i)] = y_default[i];
  const double phases[4][2] = {{1, 1}, {1, 2}, {2, 1}, {2, 2}};
  for (const auto& ph : phases) {
    const double z[3] = {ph[0], ph[1], 0};
    double f[16], g_after_flow[9], g_other[9], g_fresh[9];
    model->FlowMap(0, y.data(), z, p.data(), f);
    model->EventFunctions(0, y.data(), z, p.data(), g_after_flow);
    std::array<double, 16> y2 = y;
    y2[bounding_quadruped::kDPhi] += 0.2;
    model->FlowMap(0, y2.data(), z, p.data(), f);  // the cache now holds another state
    model->EventFunctions(0, y.data(), z, p.data(), g_other);
    const std::unique_ptr<HybridModel> fresh = MakeBoundingQuadruped();
    fresh->EventFunctions(0, y.data(), z, p.data(), g_fresh);
    for (int i = 0; i < 9; ++i) {
      EXPECT_EQ(g_after_flow[i], g_fresh[i]) << "event " << i;
      EXPECT_EQ(g_other[i], g_fresh[i]) << "event " << i;
    }
  }
}

}  // namespace
}  // namespace hybridgait
