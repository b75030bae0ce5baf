// passive_biped against check values from an independent sympy derivation of the model
// (models/passive_biped/README.md, "Checks"), a closed form, and invariants.
#include "passive_biped/passive_biped.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "builtin_models.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

using passive_biped::kAlpha;
using passive_biped::kGamma;

constexpr double kTol = 1e-14;  // spec: agreement to ~1e-14 (values printed to 16-17 digits)

struct CheckState {
  std::array<double, 4> y;
  double M[2][2];
  double h[2];
  double dydt[4];
  double h_c;
  double J[2][4];
  double M_f[4][4];
  double dq_f_minus[4];
  double dq_f_plus[4];
  double lambda[2];
  double y_plus[4];
};

const CheckState kChecks[] = {
    {{0.3, -0.5, -0.6, 0.5},
     {{0.4344665259306246, -0.07606721040352846}, {-0.07606721040352846, 0.10200000000000001}},
     {0.1343100493782643, 0.04831356180413782},
     {-0.5, 0.4509470333000951, 0.5, 0.8099592614414028},
     0.0,
     {{1.0, 0.0, 0.9776682445628031, 0.0}, {0.0, 1.0, 0.1477601033306698, 0.0}},
     {{1.0, 0.0, 0.38213459565024244, 0.19106729782512122},
      {0.0, 1.0, 0.0, -0.059104041332267925},
      {0.38213459565024244, 0.0, 0.20400000000000001, 0.10200000000000001},
      {0.19106729782512122, -0.059104041332267925, 0.10200000000000001, 0.10200000000000001}},
     {0.4888341222814015, 0.07388005166533489, 0.0, -0.5},
     {0.5365113592777987, -0.08108576127520241, -0.5487662734895492, 0.04925200851363254},
     {-0.057081243938301766, -0.12250279952751637},
     {-0.3, -0.5487662734895492, 0.6, 0.04925200851363254}},
    {{0.15, -0.35, -0.2, 0.9},
     {{0.40486795573357104, -0.0958816838236208}, {-0.0958816838236208, 0.10200000000000001}},
     {0.05223575210427456, 0.01104673123273542},
     {-0.35, 0.1989589543465689, 0.9, 0.29532598811050337},
     -0.004989591229462076,
     {{1.0, 0.0, 0.9943855389680211, 0.0}, {0.0, 1.0, 0.07471906623679961, 0.0}},
     {{1.0, 0.0, 0.3975042676662017, 0.19975005207899327},
      {0.0, 1.0, 0.019891792640584174, -0.00999583385413567},
      {0.3975042676662017, 0.019891792640584174, 0.20400000000000001, 0.10200000000000001},
      {0.19975005207899327, -0.00999583385413567, 0.10200000000000001, 0.10200000000000001}},
     {0.3480349386388074, 0.02615167318287986, 0.55, -0.9},
     {0.6133692195273444, -0.015337425918395247, -0.6137527350777066, -0.2385115971572671},
     {-0.06645027758886608, -0.04486790887760116},
     {-0.05000000000000002, -0.6137527350777066, 0.2, -0.2385115971572671}},
    {{-0.2, -0.6, 0.45, -0.3},
     {{0.42414806853970854, -0.08493595240633217}, {-0.08493595240633217, 0.10200000000000001}},
     {-0.16988187964940785, -0.03043252578147047},
     {-0.6, -0.5523807727727053, -0.3, -0.7583285569398622},
     0.005577078065298391,
     {{1.0, 0.0, 0.9900332889206209, 0.0}, {0.0, 1.0, -0.09933466539753062, 0.0}},
     {{1.0, 0.0, 0.3897957999103774, 0.193782484342129},
      {0.0, 1.0, 0.009746925691892346, 0.04948079185090459},
      {0.3897957999103774, 0.009746925691892346, 0.20400000000000001, 0.10200000000000001},
      {0.193782484342129, 0.04948079185090459, 0.10200000000000001, 0.10200000000000001}},
     {0.5940199733523724, -0.05960079923851836, -0.8999999999999999, 0.3},
     {0.45760188141919267, 0.05750002690676554, -0.464827055153236, 0.17259794786385516},
     {0.00823799555331456, 0.12640460058978836},
     {0.25, -0.464827055153236, -0.45, 0.17259794786385516}},
};

class PassiveBipedCheck : public ::testing::TestWithParam<int> {};

TEST_P(PassiveBipedCheck, MatchesSpecSection9) {
  const CheckState& c = kChecks[GetParam()];
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  const double q[2] = {c.y[kGamma], c.y[kAlpha]};
  const double dq[2] = {c.y[1], c.y[3]};
  Eigen::Matrix2d M;
  Eigen::Vector2d h;
  model.stance().Dynamics(q, dq, p.data(), &M, &h);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(h[i], c.h[i], kTol) << "h[" << i << "]";
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(M(i, j), c.M[i][j], kTol) << "M(" << i << "," << j << ")";
  }
  double dydt[4];
  model.FlowMap(0, c.y.data(), nullptr, p.data(), dydt);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(dydt[i], c.dydt[i], kTol) << "dydt[" << i << "]";
  EXPECT_NEAR(model.stance().ContactHeight(q, p.data(), 1), c.h_c, kTol);
  double g;
  model.EventFunctions(0, c.y.data(), nullptr, p.data(), &g);
  EXPECT_NEAR(g, -c.h_c, kTol);

  // J and M_f in floating-base coordinates at the state's own (gamma, alpha).
  const double qf[4] = {0.0, 0.0, q[0], q[1]};
  PassiveBiped::Floating::ContactKinematics<double> ck;
  model.floating().ContactJacobians(qf, p.data(), &ck);
  const Eigen::Matrix4d Mf = model.floating().MassMatrix(qf, p.data());
  for (int i = 0; i < 4; ++i) {
    for (int r = 0; r < 2; ++r) EXPECT_NEAR(ck.jacobian[0](r, i), c.J[r][i], kTol) << r << "," << i;
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(Mf(i, j), c.M_f[i][j], kTol) << i << "," << j;
  }

  passive_biped::Touchdown<double> td;
  model.TouchdownImpact(c.y.data(), p.data(), &td);
  ASSERT_EQ(td.status, multibody::ImpactStatus::kOk);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(td.dq_f_minus[i], c.dq_f_minus[i], kTol) << i;
    EXPECT_NEAR(td.dq_f_plus[i], c.dq_f_plus[i], kTol) << i;
    EXPECT_NEAR(td.y_plus[i], c.y_plus[i], kTol) << i;
  }
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(td.lambda[i], c.lambda[i], kTol) << i;
  double y_plus[4];
  EXPECT_TRUE(model.JumpMap(0, 0, c.y.data(), nullptr, p.data(), y_plus, nullptr));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(y_plus[i], c.y_plus[i], kTol) << i;
}

INSTANTIATE_TEST_SUITE_P(ThreeStates, PassiveBipedCheck, ::testing::Values(0, 1, 2));

// The closed form of M and h, written out by hand; checked at non-default parameters too.
void ClosedForm(const double* y, const double* p, Eigen::Matrix2d* M, Eigen::Vector2d* h) {
  using namespace passive_biped;
  const double gm = y[0], dg = y[1], al = y[2], da = y[3];
  const double gx = std::sin(p[kSlope]), gy = -std::cos(p[kSlope]);
  const double r = p[kRFoot], rho = p[kL0] - r, m1 = p[kM1], m2 = p[kM2], lx = p[kL2x],
               ly = p[kL2y], j2 = p[kJ2];
  const double IL = j2 + m2 * (lx * lx + ly * ly), mt = m1 + 2 * m2;
  auto e = [](double t) { return Eigen::Vector2d(std::sin(t), -std::cos(t)); };
  auto n = [](double t) { return Eigen::Vector2d(std::cos(t), std::sin(t)); };
  auto dprime = [&](double t) -> Eigen::Vector2d { return lx * n(t) - ly * e(t); };
  auto s = [&](double t) { return lx * std::sin(t) + ly * std::cos(t); };
  const Eigen::Vector2d w = -Eigen::Vector2d(r + rho * std::cos(gm), rho * std::sin(gm));
  const Eigen::Vector2d gv(gx, gy);
  (*M)(0, 0) = mt * w.squaredNorm() + 2 * m2 * w.dot(dprime(gm) + dprime(gm + al)) + 2 * IL;
  (*M)(0, 1) = (*M)(1, 0) = m2 * w.dot(dprime(gm + al)) + IL;
  (*M)(1, 1) = IL;
  (*h)[0] = mt * gv.dot(w) + m2 * gv.dot(dprime(gm) + dprime(gm + al)) +
            mt * r * rho * std::sin(gm) * dg * dg - m2 * r * (s(gm) + s(gm + al)) * dg * dg -
            m2 * (rho * s(al) + r * s(gm + al)) * (da * da + 2 * dg * da);
  (*h)[1] = m2 * gv.dot(dprime(gm + al)) + m2 * rho * s(al) * dg * dg;
}

TEST(PassiveBiped, MatchesClosedFormAtOtherParameters) {
  const PassiveBiped model;
  const double ys[][4] = {{0.3, -0.5, -0.6, 0.5}, {-0.2, -0.6, 0.45, -0.3}, {0.7, 1.1, -1.2, 2.0}};
  const double l2ys[] = {0.05, -0.1}, rfeet[] = {0.3, 0.7}, slopes[] = {0.05, -0.02};
  for (double l2y : l2ys) {
    for (double rf : rfeet) {
      for (double sl : slopes) {
        Eigen::VectorXd p = model.DefaultParameters();
        p[passive_biped::kL2y] = l2y;
        p[passive_biped::kRFoot] = rf;
        p[passive_biped::kSlope] = sl;
        p[passive_biped::kM1] = 0.3;
        for (const auto& y : ys) {
          Eigen::Matrix2d M, Mc;
          Eigen::Vector2d h, hc;
          const double q[2] = {y[0], y[2]}, dq[2] = {y[1], y[3]};
          model.stance().Dynamics(q, dq, p.data(), &M, &h);
          ClosedForm(y, p.data(), &Mc, &hc);
          EXPECT_LT((M - Mc).cwiseAbs().maxCoeff(), 1e-14);
          EXPECT_LT((h - hc).cwiseAbs().maxCoeff(), 1e-14);
        }
      }
    }
  }
}

TEST(PassiveBiped, AngularMomentumAboutNewContactConservedThroughImpact) {
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  for (const CheckState& c : kChecks) {
    passive_biped::Touchdown<double> td;
    model.TouchdownImpact(c.y.data(), p.data(), &td);
    // Contact point of the new stance foot, in the floating frame of the impact.
    multibody::Vec2<double> point = model.floating().ContactPosition(td.q_f.data(), p.data(), 0);
    const double before = model.floating().AngularMomentum(td.q_f.data(), td.dq_f_minus.data(),
                                                           p.data(), point);
    const double after = model.floating().AngularMomentum(td.q_f.data(), td.dq_f_plus.data(),
                                                          p.data(), point);
    EXPECT_NEAR(after, before, 1e-15 * (1 + std::fabs(before)));
    // The material point of the new stance foot is at rest after the impact.
    PassiveBiped::Floating::ContactKinematics<double> ck;
    model.floating().ContactJacobians(td.q_f.data(), p.data(), &ck);
    EXPECT_LT((ck.jacobian[0] * td.dq_f_plus).norm(), 1e-15);
  }
}

TEST(PassiveBiped, JetJacobiansMatchFiniteDifferences) {
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  for (const CheckState& c : kChecks) {
    double f[4], dfdy[16], yp[4], dyp[16], g, dg[4];
    model.FlowJacobian(0, c.y.data(), nullptr, p.data(), f, dfdy);
    model.JumpJacobian(0, 0, c.y.data(), nullptr, p.data(), yp, nullptr, dyp);
    model.EventGradient(0, 0, c.y.data(), nullptr, p.data(), &g, dg);
    for (int k = 0; k < 4; ++k) {
      const double eps = 1e-6;
      std::array<double, 4> yplus = c.y, yminus = c.y;
      yplus[k] += eps;
      yminus[k] -= eps;
      double fp[4], fm[4], jp[4], jm[4], gp, gmn;
      model.FlowMap(0, yplus.data(), nullptr, p.data(), fp);
      model.FlowMap(0, yminus.data(), nullptr, p.data(), fm);
      model.JumpMap(0, 0, yplus.data(), nullptr, p.data(), jp, nullptr);
      model.JumpMap(0, 0, yminus.data(), nullptr, p.data(), jm, nullptr);
      model.EventFunctions(0, yplus.data(), nullptr, p.data(), &gp);
      model.EventFunctions(0, yminus.data(), nullptr, p.data(), &gmn);
      // Central differences: error O(eps^2 f''') ~ 1e-12, plus rounding 1e-16/eps ~ 1e-10.
      for (int r = 0; r < 4; ++r) {
        EXPECT_NEAR(dfdy[r + 4 * k], (fp[r] - fm[r]) / (2 * eps), 1e-8) << r << "," << k;
        EXPECT_NEAR(dyp[r + 4 * k], (jp[r] - jm[r]) / (2 * eps), 1e-8) << r << "," << k;
      }
      EXPECT_NEAR(dg[k], (gp - gmn) / (2 * eps), 1e-8) << k;
    }
  }
}

TEST(PassiveBiped, HotPathDoesNotAllocate) {
  if (!testing::AllocationCounter::Available()) GTEST_SKIP() << "allocation counting unavailable";
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  const double y[4] = {0.3, -0.5, -0.6, 0.5};
  double out[4], jac[16], g, dg[4];
  testing::AllocationCounter counter;
  model.FlowMap(0, y, nullptr, p.data(), out);
  model.EventFunctions(0, y, nullptr, p.data(), &g);
  model.JumpMap(0, 0, y, nullptr, p.data(), out, nullptr);
  model.FlowJacobian(0, y, nullptr, p.data(), out, jac);
  model.EventGradient(0, 0, y, nullptr, p.data(), &g, dg);
  model.JumpJacobian(0, 0, y, nullptr, p.data(), out, nullptr, jac);
  EXPECT_EQ(counter.count(), 0);
}

TEST(PassiveBiped, RegisteredWithSpecLayoutsAndSection) {
  auto model = BuiltinModels().Create("passive_biped");
  EXPECT_EQ(model->continuous_states().Names(),
            (std::vector<std::string>{"gamma", "dgamma", "alpha", "dalpha"}));
  EXPECT_EQ(model->parameters().Names(),
            (std::vector<std::string>{"slope", "l_0", "m1", "m2", "l2x", "l2y", "rFoot", "j2"}));
  EXPECT_DOUBLE_EQ(model->DefaultParameters()[0], M_PI / 180);
  EXPECT_EQ(model->events().at(0).name, "touchdown");
  EXPECT_EQ(model->events().at(0).direction, Direction::kRising);
  EXPECT_EQ(model->section().free.size(), 4u);
  EXPECT_EQ(model->section().periodic.size(), 4u);
  EXPECT_TRUE(model->section().dependent.empty());
  const Eigen::VectorXd y = model->DefaultContinuousState();
  EXPECT_DOUBLE_EQ(y[2], -2 * y[0]);  // on the post-impact surface
  const Eigen::VectorXd p = model->DefaultParameters();
  EXPECT_FALSE(model->EventActive(0, 0, y.data(), nullptr, p.data()));
  Eigen::VectorXd bad = p;
  bad[passive_biped::kRFoot] = 1.5;
  EXPECT_THAT([&] { model->CheckParameters(bad.data()); },
              ::testing::ThrowsMessage<InvalidArgument>(::testing::HasSubstr("rFoot = 1.5")));
  PassiveBipedOptions o;
  o.touchdown_height = std::nan("");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("touchdown_height"));
  EXPECT_THROW(PassiveBiped{o}, InvalidArgument);
}

TEST(PassiveBiped, TouchdownHeightOptionShiftsTheGuard) {
  PassiveBipedOptions o;
  o.touchdown_height = -1e-12;
  const PassiveBiped model(o);
  const Eigen::VectorXd p = model.DefaultParameters();
  const double y[4] = {0.15, -0.35, -0.2, 0.9};
  double g;
  model.EventFunctions(0, y, nullptr, p.data(), &g);
  EXPECT_NEAR(g, -1e-12 + 0.004989591229462076, 1e-15);
}

}  // namespace
}  // namespace hybridgait
