// compass_gait (built with the multibody layer) against the hand-written closed forms of Goswami,
// Thuilot, Espiau, "Compass-like biped robot, Part I", INRIA RR-2996, 1996: the mass matrix,
// Coriolis and gravity terms (their eq. 2) and the impact matrices Q+ and Q- (their eq. 4-5), with
// theta = (theta_ns, theta_s) = (swing, stance) and angles from the vertical = ours + slope.
#include "compass_gait/compass_gait.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "builtin_models.h"

namespace hybridgait {
namespace {

using namespace compass_gait;

struct Params {
  double m = 5, mh = 10, a = 0.5, b = 0.5, g = 9.81, slope = 0.0525;
  double l() const { return a + b; }
  Eigen::Matrix<double, 6, 1> Vector() const {
    Eigen::Matrix<double, 6, 1> p;
    p << m, mh, a, b, g, slope;
    return p;
  }
};

// Goswami et al. eq. (2): M(theta) ddtheta + C(theta, dtheta) dtheta + G(theta) = 0 with
// theta = (theta_ns, theta_s) measured from the vertical.
void Goswami(const Params& P, double th_ns, double th_s, double d_ns, double d_s,
             Eigen::Matrix2d* M, Eigen::Matrix2d* C, Eigen::Vector2d* G) {
  const double m = P.m, mh = P.mh, a = P.a, b = P.b, l = P.l(), g = P.g;
  *M << m * b * b, -m * l * b * std::cos(th_s - th_ns), -m * l * b * std::cos(th_s - th_ns),
      (mh + m) * l * l + m * a * a;
  *C << 0, m * l * b * std::sin(th_s - th_ns) * d_s, -m * l * b * std::sin(th_s - th_ns) * d_ns, 0;
  *G << m * b * g * std::sin(th_ns), -(mh * l + m * a + m * l) * g * std::sin(th_s);
}

// Goswami et al. eq. (4)-(5): Q+(alpha) dtheta+ = Q-(alpha) dtheta-, alpha = half the inter-leg
// angle, theta = (theta_ns, theta_s) in the labelling before (-) and after (+) the swap.
void GoswamiImpact(const Params& P, double alpha, Eigen::Matrix2d* Qp, Eigen::Matrix2d* Qm) {
  const double m = P.m, mh = P.mh, a = P.a, b = P.b, l = P.l(), c = std::cos(2 * alpha);
  *Qm << -m * a * b, -m * a * b + (mh * l * l + 2 * m * a * l) * c, 0, -m * a * b;
  *Qp << m * b * (b - l * c), m * l * (l - b * c) + m * a * a + mh * l * l, m * b * b,
      -m * b * l * c;
}

TEST(CompassGait, DynamicsMatchGoswamiClosedForm) {
  const CompassGait model;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const Params& P : {Params{}, Params{2.0, 7.0, 0.6, 0.3, 9.81, 0.1}}) {
    const auto p = P.Vector();
    for (int trial = 0; trial < 10; ++trial) {
      const double st = 0.5 * u(rng), sw = 0.5 * u(rng), dst = 2 * u(rng), dsw = 2 * u(rng);
      const double q[2] = {st, sw}, dq[2] = {dst, dsw};
      Eigen::Matrix2d M;
      Eigen::Vector2d h;
      model.stance().Dynamics(q, dq, p.data(), &M, &h);
      Eigen::Matrix2d Mg, Cg;
      Eigen::Vector2d Gg;
      Goswami(P, sw + P.slope, st + P.slope, dsw, dst, &Mg, &Cg, &Gg);
      const Eigen::Vector2d hg = -(Cg * Eigen::Vector2d(dsw, dst) + Gg);  // (ns, s) order
      const double scale = Mg.cwiseAbs().maxCoeff();
      EXPECT_NEAR(M(0, 0), Mg(1, 1), 1e-14 * scale);
      EXPECT_NEAR(M(1, 1), Mg(0, 0), 1e-14 * scale);
      EXPECT_NEAR(M(0, 1), Mg(1, 0), 1e-14 * scale);
      EXPECT_NEAR(M(1, 0), Mg(0, 1), 1e-14 * scale);
      EXPECT_NEAR(h[0], hg[1], 1e-13 * (1 + hg.cwiseAbs().maxCoeff()));
      EXPECT_NEAR(h[1], hg[0], 1e-13 * (1 + hg.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(CompassGait, HeelstrikeMatchesGoswamiImpactAndReleasesTheTrailingFoot) {
  const CompassGait model;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Params& P : {Params{}, Params{2.0, 7.0, 0.6, 0.3, 9.81, 0.1}}) {
    const auto p = P.Vector();
    for (int trial = 0; trial < 10; ++trial) {
      // A state on the guard: swing foot on the ground ahead, both legs rotating forward.
      const double st = 0.1 + 0.3 * u(rng), sw = -st, dst = 0.5 + u(rng), dsw = 0.5 * u(rng);
      const double y[4] = {st, sw, dst, dsw};
      EXPECT_NEAR(model.stance().ContactHeight(y, p.data(), 1), 0.0, 1e-15);  // foot on ground
      Heelstrike<double> hs;
      model.HeelstrikeImpact(y, p.data(), &hs);
      ASSERT_EQ(hs.status, multibody::ImpactStatus::kOk);
      Eigen::Matrix2d Qp, Qm;
      GoswamiImpact(P, (sw - st) / 2, &Qp, &Qm);
      const Eigen::Vector2d goswami = Qp.lu().solve(Qm * Eigen::Vector2d(dsw, dst));  // (ns+, s+)
      EXPECT_NEAR(hs.y_plus[kDThetaSw], goswami[0], 1e-13 * (1 + goswami.norm()));
      EXPECT_NEAR(hs.y_plus[kDThetaSt], goswami[1], 1e-13 * (1 + goswami.norm()));
      EXPECT_DOUBLE_EQ(hs.y_plus[kThetaSt], sw);  // legs swap
      EXPECT_DOUBLE_EQ(hs.y_plus[kThetaSw], st);
      // The jump map releases the trailing foot (contact 0) outright. The layer's complementarity
      // solve, with that foot declared on the ground before, agrees: holding it would need a
      // pulling impulse, so it is released with zero impulse and lifts off.
      {
        const double qf0[4] = {0, 0, st, sw};
        CompassGait::Floating::ImpactResult<double> lcp;
        ASSERT_EQ(model.floating().Impact(qf0, hs.dq_f_minus.data(), p.data(),
                                          multibody::ContactSet::Of({1}),
                                          multibody::ContactSet::Of({0}), &lcp),
                  multibody::ImpactStatus::kOk);
        EXPECT_FALSE(lcp.closed_after.contains(0));
        EXPECT_TRUE(lcp.closed_after.contains(1));
        EXPECT_EQ(lcp.impulse[0], Eigen::Vector2d::Zero());
        EXPECT_LT((lcp.dq_plus - hs.dq_f_plus).cwiseAbs().maxCoeff(), 1e-15);
      }
      EXPECT_TRUE(hs.closed_after.contains(1));
      EXPECT_GT(hs.dq_f_plus[1], 0.0);  // old stance foot moves up
      EXPECT_GT(hs.impulse[1][1], 0.0);  // the ground pushes the striking foot
      // Angular momentum about the striking foot is conserved.
      const double qf[4] = {0, 0, st, sw};
      const auto point = model.floating().ContactPosition(qf, p.data(), 1);
      const double before =
          model.floating().AngularMomentum(qf, hs.dq_f_minus.data(), p.data(), point);
      const double after = model.floating().AngularMomentum(qf, hs.dq_f_plus.data(), p.data(), point);
      EXPECT_NEAR(after, before, 1e-13 * (1 + std::fabs(before)));
      // Kinetic energy is lost in a plastic impact (the potential is measured from the current
      // stance foot, so it jumps with the leg swap and is not compared).
      const double ym[4] = {st, sw, dst, dsw};
      EXPECT_LT(model.stance().KineticEnergy(hs.y_plus.data(), hs.y_plus.data() + 2, p.data()),
                model.stance().KineticEnergy(ym, ym + 2, p.data()));
    }
  }
}

TEST(CompassGait, EnergyConservedAlongTheFlow) {
  const CompassGait model;
  const auto p = Params{}.Vector();
  Eigen::Vector4d y = model.DefaultContinuousState();
  const double e0 = *model.MechanicalEnergy(y.data(), nullptr, p.data());
  auto f = [&](const Eigen::Vector4d& x) {
    Eigen::Vector4d d;
    model.FlowMap(0, x.data(), nullptr, p.data(), d.data());
    return d;
  };
  const double dt = 1e-3;
  for (int s = 0; s < 500; ++s) {  // RK4 over 0.5 s
    const Eigen::Vector4d k1 = f(y), k2 = f(y + 0.5 * dt * k1), k3 = f(y + 0.5 * dt * k2),
                          k4 = f(y + dt * k3);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  // RK4 with dt = 1e-3 s: energy error ~ dt^4 * O(1e3) J ~ 1e-9 J on e0 ~ 150 J.
  EXPECT_NEAR(*model.MechanicalEnergy(y.data(), nullptr, p.data()), e0, 1e-10 * std::fabs(e0));
  EXPECT_GT((y - model.DefaultContinuousState()).norm(), 0.5);
}

TEST(CompassGait, RegisteredWithSpecLayouts) {
  auto model = BuiltinModels().Create("compass_gait");
  EXPECT_EQ(model->continuous_states().Names(),
            (std::vector<std::string>{"theta_st", "theta_sw", "dtheta_st", "dtheta_sw"}));
  EXPECT_EQ(model->parameters().Names(),
            (std::vector<std::string>{"m", "mh", "a", "b", "g", "slope"}));
  const Eigen::VectorXd y = model->DefaultContinuousState(), p = model->DefaultParameters();
  EXPECT_DOUBLE_EQ(y[0], -p[kSlope]);
  EXPECT_DOUBLE_EQ(y[1], -p[kSlope]);
  EXPECT_EQ(model->events().at(0).name, "heelstrike");
  // Stride length at a symmetric heelstrike: 2 l sin(theta_st).
  const double ym[4] = {0.2, -0.2, 1.0, 0.5};
  const StrideEnds ends{ym, nullptr, ym, nullptr, ym, nullptr, p.data(), 1.0};
  std::vector<double> out(static_cast<size_t>(model->num_outputs()));
  model->StrideOutputs(ends, out.data());
  EXPECT_NEAR(out[static_cast<size_t>(model->OutputIndex("step_length"))], 2 * std::sin(0.2),
              1e-15);
  Eigen::VectorXd bad = p;
  bad[kB] = 0;
  EXPECT_THROW(model->CheckParameters(bad.data()), InvalidArgument);
}

}  // namespace
}  // namespace hybridgait
