// The multibody dynamics generated at build time (multibody/generated.h) against the generic
// Taylor2 evaluation of the same mechanism's kinematics: M, h and the contact kinematics at random
// states, rates and parameters (parameters are inputs of the generated code, not constants), for
// the stances of the passive and actuated bipeds and the compass gait and the quadruped's
// mechanism, in double and on the Jet path (ceres::Jet q and dq: generated partial derivatives and
// the chain rule against Taylor2<Jet>).
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "actuated_biped/actuated_biped.h"
#include "bounding_quadruped/bounding_quadruped.h"
#include "compass_gait/compass_gait.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait {
namespace {

// Largest |a - b| / max(1, |b|) over n entries.
double RelativeDifference(const double* a, const double* b, int n) {
  double d = 0;
  for (int i = 0; i < n; ++i) {
    d = std::max(d, std::fabs(a[i] - b[i]) / std::max(1.0, std::fabs(b[i])));
  }
  return d;
}

// Largest |a - b| / max(1, |b|) over the values and derivative parts of n Jets.
template <int N>
double RelativeDifference(const ceres::Jet<double, N>* a, const ceres::Jet<double, N>* b, int n) {
  double d = 0;
  for (int i = 0; i < n; ++i) {
    d = std::max(d, std::fabs(a[i].a - b[i].a) / std::max(1.0, std::fabs(b[i].a)));
    for (int k = 0; k < N; ++k) {
      d = std::max(d, std::fabs(a[i].v[k] - b[i].v[k]) / std::max(1.0, std::fabs(b[i].v[k])));
    }
  }
  return d;
}

// The Jet path (exact Jacobians of the flows): generated values and partial derivatives combined
// by the chain rule (Multibody::DynamicsJet) against the generic Taylor2<Jet> evaluation, at
// `draws` random points with random derivative parts of q and dq (three directions: not the unit
// seeds of a Jacobian, so that the chain rule is exercised in full).
template <class MB, class Params, class State>
void ExpectGeneratedJetEqualsGeneric(const MB& mb, int draws, Params params, State state) {
  constexpr int kNq = MB::kNq, kNc = MB::kNc, kN = 3;
  using J = ceres::Jet<double, kN>;
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> dir(-1, 1);
  double worst = 0;
  for (int k = 0; k < draws; ++k) {
    const Eigen::VectorXd p = params(rng);
    double qd[kNq], dqd[kNq];
    state(rng, qd, dqd);
    J q[kNq], dq[kNq];
    for (int i = 0; i < kNq; ++i) {
      q[i] = J(qd[i]);
      dq[i] = J(dqd[i]);
      for (int j = 0; j < kN; ++j) {
        q[i].v[j] = dir(rng);
        dq[i].v[j] = dir(rng);
      }
    }
    typename MB::template MatrixQ<J> Mg, Mr, M2;
    typename MB::template VectorQ<J> hg, hr, h2;
    typename MB::template ContactKinematics<J> cg, cr;
    mb.Dynamics(q, dq, p.data(), &Mg, &hg, &cg);
    mb.GenericDynamics(q, dq, p.data(), &Mr, &hr, &cr);
    worst = std::max(worst, RelativeDifference(Mg.data(), Mr.data(), kNq * kNq));
    worst = std::max(worst, RelativeDifference(hg.data(), hr.data(), kNq));
    for (int c = 0; c < kNc; ++c) {
      const size_t u = static_cast<size_t>(c);
      worst = std::max(worst, RelativeDifference(cg.position[u].data(), cr.position[u].data(), 2));
      worst = std::max(worst, RelativeDifference(cg.bias[u].data(), cr.bias[u].data(), 2));
      worst = std::max(worst,
                       RelativeDifference(cg.jacobian[u].data(), cr.jacobian[u].data(), 2 * kNq));
    }
    mb.Dynamics(q, dq, p.data(), &M2, &h2);
    worst = std::max(worst, RelativeDifference(M2.data(), Mr.data(), kNq * kNq));
    worst = std::max(worst, RelativeDifference(h2.data(), hr.data(), kNq));
  }
  EXPECT_LE(worst, 1e-12);
}

// Generated Dynamics (with and without contacts) against GenericDynamics at `draws` random
// points; `params` draws a parameter vector, `state` fills q and dq.
template <class MB, class Params, class State>
void ExpectGeneratedEqualsGeneric(const MB& mb, int draws, Params params, State state) {
  static_assert(MB::kGenerated, "the mechanism must have generated dynamics");
  constexpr int kNq = MB::kNq, kNc = MB::kNc;
  std::mt19937 rng(20261217);
  double worst = 0;
  for (int k = 0; k < draws; ++k) {
    const Eigen::VectorXd p = params(rng);
    double q[kNq], dq[kNq];
    state(rng, q, dq);
    typename MB::template MatrixQ<double> Mg, Mr;
    typename MB::template VectorQ<double> hg, hr;
    typename MB::template ContactKinematics<double> cg, cr;
    mb.Dynamics(q, dq, p.data(), &Mg, &hg, &cg);
    mb.GenericDynamics(q, dq, p.data(), &Mr, &hr, &cr);
    worst = std::max(worst, RelativeDifference(Mg.data(), Mr.data(), kNq * kNq));
    worst = std::max(worst, RelativeDifference(hg.data(), hr.data(), kNq));
    for (int c = 0; c < kNc; ++c) {
      const size_t u = static_cast<size_t>(c);
      worst = std::max(worst, RelativeDifference(cg.position[u].data(), cr.position[u].data(), 2));
      worst = std::max(worst, RelativeDifference(cg.bias[u].data(), cr.bias[u].data(), 2));
      worst = std::max(worst,
                       RelativeDifference(cg.jacobian[u].data(), cr.jacobian[u].data(), 2 * kNq));
    }
    // Without contacts (the other generated function).
    typename MB::template MatrixQ<double> M2;
    typename MB::template VectorQ<double> h2;
    mb.Dynamics(q, dq, p.data(), &M2, &h2);
    worst = std::max(worst, RelativeDifference(M2.data(), Mr.data(), kNq * kNq));
    worst = std::max(worst, RelativeDifference(h2.data(), hr.data(), kNq));
  }
  EXPECT_LE(worst, 1e-13);
}

TEST(GeneratedDynamics, PassiveBipedStanceEqualsTheGenericEvaluation) {
  using namespace passive_biped;
  const multibody::Multibody<StanceMechanism> stance;
  const auto params = [](std::mt19937& rng) {
    std::uniform_real_distribution<double> f(0.5, 1.5), slope(-0.3, 0.3), off(-0.2, 0.2);
    Eigen::VectorXd p(kNumParams);
    p[kSlope] = slope(rng);
    p[kL0] = f(rng);
    p[kM1] = 0.2 * f(rng);
    p[kM2] = 0.4 * f(rng);
    p[kL2x] = 0.5 * f(rng);
    p[kL2y] = off(rng);
    p[kRFoot] = 0.5 * p[kL0] * f(rng) / 1.5;
    p[kJ2] = 0.002 * f(rng);
    return p;
  };
  const auto state = [](std::mt19937& rng, double* q, double* dq) {
    std::uniform_real_distribution<double> a(-1.5, 1.5), r(-3, 3);
    for (int i = 0; i < 2; ++i) {
      q[i] = a(rng);
      dq[i] = r(rng);
    }
  };
  ExpectGeneratedEqualsGeneric(stance, 200, params, state);
  ExpectGeneratedJetEqualsGeneric(stance, 100, params, state);
  // The actuated variant's stance (the same kinematics, a mechanism of its own).
  const multibody::Multibody<actuated_biped::StanceMechanism> actuated;
  ExpectGeneratedEqualsGeneric(actuated, 50, params, state);
  ExpectGeneratedJetEqualsGeneric(actuated, 50, params, state);
}

TEST(GeneratedDynamics, BoundingQuadrupedEqualsTheGenericEvaluation) {
  using namespace bounding_quadruped;
  const multibody::Multibody<Mechanism> body;
  const std::unique_ptr<HybridModel> model = MakeBoundingQuadruped();
  const Eigen::VectorXd defaults = model->DefaultParameters();
  const auto params = [&](std::mt19937& rng) {
    std::uniform_real_distribution<double> f(0.7, 1.3), slope(-0.2, 0.2);
    Eigen::VectorXd p = defaults;
    for (int i = 0; i < kNumSystemParams; ++i) p[i] *= f(rng);
    p[kSlope] = slope(rng);
    return p;
  };
  const auto state = [&](std::mt19937& rng, double* q, double* dq) {
    std::uniform_real_distribution<double> a(-1, 1), r(-3, 3);
    const Eigen::VectorXd y = model->DefaultContinuousState();
    for (int i = 0; i < 7; ++i) {
      q[i] = y[kQ[static_cast<size_t>(i)]] + 0.3 * a(rng);
      dq[i] = r(rng);
    }
  };
  ExpectGeneratedEqualsGeneric(body, 100, params, state);
  ExpectGeneratedJetEqualsGeneric(body, 50, params, state);
}

TEST(GeneratedDynamics, CompassGaitStanceEqualsTheGenericEvaluation) {
  using namespace compass_gait;
  const multibody::Multibody<StanceMechanism> stance;
  const auto params = [](std::mt19937& rng) {
    std::uniform_real_distribution<double> f(0.5, 1.5), slope(-0.3, 0.3);
    Eigen::VectorXd p(kNumParams);
    p[kM] = 5.0 * f(rng);
    p[kMh] = 10.0 * f(rng);
    p[kA] = 0.5 * f(rng);
    p[kB] = 0.5 * f(rng);
    p[kG] = 9.81 * f(rng);
    p[kSlope] = slope(rng);
    return p;
  };
  const auto state = [](std::mt19937& rng, double* q, double* dq) {
    std::uniform_real_distribution<double> a(-1.5, 1.5), r(-3, 3);
    for (int i = 0; i < 2; ++i) {
      q[i] = a(rng);
      dq[i] = r(rng);
    }
  };
  ExpectGeneratedEqualsGeneric(stance, 200, params, state);
}

// The generated contact heights (the guards' hot path, Multibody::ContactHeight for double)
// against ContactPosition's plain evaluation of the mechanism's Contacts, bit for bit, at 100
// random coordinates around q0 and the model's default parameters.
template <class MB>
void ExpectGeneratedHeightsEqualPlain(const MB& mb, const Eigen::VectorXd& p, const double* q0) {
  static_assert(MB::kGenerated, "the mechanism must have generated dynamics");
  constexpr int kNq = MB::kNq, kNc = MB::kNc;
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> a(-1, 1);
  for (int k = 0; k < 100; ++k) {
    double q[kNq], all[kNc];
    for (int i = 0; i < kNq; ++i) q[i] = q0[i] + a(rng);
    mb.ContactHeights(q, p.data(), all);
    for (int c = 0; c < kNc; ++c) {
      const double plain = mb.ContactPosition(q, p.data(), c)[1];
      EXPECT_EQ(mb.ContactHeight(q, p.data(), c), plain) << "draw " << k << " contact " << c;
      EXPECT_EQ(all[c], plain) << "draw " << k << " contact " << c;
    }
  }
}

TEST(GeneratedDynamics, ContactHeightsEqualThePlainEvaluation) {
  const double zero[2] = {0, 0};
  ExpectGeneratedHeightsEqualPlain(multibody::Multibody<passive_biped::StanceMechanism>(),
                                   MakePassiveBiped()->DefaultParameters(), zero);
  ExpectGeneratedHeightsEqualPlain(multibody::Multibody<actuated_biped::StanceMechanism>(),
                                   MakeActuatedBiped()->DefaultParameters(), zero);
  ExpectGeneratedHeightsEqualPlain(multibody::Multibody<compass_gait::StanceMechanism>(),
                                   MakeCompassGait()->DefaultParameters(), zero);
  const std::unique_ptr<HybridModel> quadruped = MakeBoundingQuadruped();
  const Eigen::VectorXd y = quadruped->DefaultContinuousState();
  double q0[7];
  for (int i = 0; i < 7; ++i) q0[i] = y[bounding_quadruped::kQ[static_cast<size_t>(i)]];
  ExpectGeneratedHeightsEqualPlain(multibody::Multibody<bounding_quadruped::Mechanism>(),
                                   quadruped->DefaultParameters(), q0);
}

}  // namespace
}  // namespace hybridgait
