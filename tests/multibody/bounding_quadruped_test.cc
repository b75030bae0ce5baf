// bounding_quadruped against the check values of its specification (models/bounding_quadruped/
// README.md, section "Check values": computed there by an independent sympy Lagrange derivation
// from the kinematics, and matching Remy's generated functions to 1.8e-15), at the default
// parameters, excitation and state, in every contact phase.
#include "bounding_quadruped/bounding_quadruped.h"

#include <cmath>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

using namespace bounding_quadruped;
using Body = BoundingQuadruped::Body;
constexpr double kTol = 1e-14;

class QuadrupedChecks : public ::testing::Test {
 protected:
  BoundingQuadruped model_;
  Eigen::VectorXd y_ = model_.DefaultContinuousState();
  Eigen::VectorXd p_ = model_.DefaultParameters();
  std::array<double, 7> q_{}, dq_{};
  std::array<double, 8> u_{};
  void SetUp() override {
    for (int i = 0; i < 7; ++i) {
      q_[i] = y_[kQ[i]];
      dq_[i] = y_[kDQ[i]];
    }
    model_.MotorStates(y_[kTime], p_.data(), u_.data());
  }
  // Event values in Remy's convention: a disarmed event is -1.
  std::vector<double> FrameworkEvents(const double* z) const {
    std::vector<double> g(kNumEvents), out;
    model_.EventFunctions(0.0, y_.data(), z, p_.data(), g.data());
    for (int e = 0; e <= kStrideEnd; ++e) {
      out.push_back(model_.EventActive(e, 0.0, y_.data(), z, p_.data()) ? g[e] : -1.0);
    }
    return out;
  }
};

void ExpectNear(const double* got, const std::vector<double>& want, double tol, const char* what) {
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i], want[i], tol * std::max(1.0, std::abs(want[i]))) << what << "[" << i << "]";
  }
}

TEST_F(QuadrupedChecks, LayoutsFollowTheSpecification) {
  EXPECT_EQ(model_.ny(), 16);
  EXPECT_EQ(model_.nz(), 3);
  EXPECT_EQ(model_.np(), 18 + 1 + 81);  // system, slope (extension), excitation
  EXPECT_EQ(model_.parameters()[kStrideFreq].name, "strideFreq");
  EXPECT_EQ(model_.parameters()[kStrideFreq + 1].name, "sinalphaF_1");
  EXPECT_EQ(model_.parameters()[kStrideFreq + 11].name, "cosalphaF_1");
  EXPECT_EQ(model_.parameters()[model_.np() - 1].name, "coslB_10");
  EXPECT_EQ(model_.parameters()[model_.parameters().IndexOf("cosalphaB_2")].default_value, -0.02);
  EXPECT_EQ(model_.continuous_states()[kPosWork].name, "posWork");
  EXPECT_EQ(model_.discrete_states()[kCOT].name, "COT");
  // Bounds are checked in one place, from the layout.
  Eigen::VectorXd bad = p_;
  bad[kM3] = -0.1;
  EXPECT_THROW(model_.CheckParameters(bad.data()), InvalidArgument);
  bad = p_;
  bad[kStrideFreq] = 0;
  EXPECT_THROW(model_.CheckParameters(bad.data()), InvalidArgument);
}

TEST_F(QuadrupedChecks, MassMatrixForcesAndExcitation) {
  Body::MatrixQ<double> M;
  Body::VectorQ<double> h;
  model_.body().Dynamics<double>(q_.data(), dq_.data(), p_.data(), &M, &h, nullptr, nullptr,
                                 u_.data());
  const std::vector<std::vector<double>> M_ref = {
      {0.9999999999999999, 0.0, 0.12384181601911835, 0.0628540156124571, -0.015252931822172178,
       0.060987800406661255, 0.0009999333346666541},
      {0.0, 0.9999999999999999, -0.018913951336973954, -0.020133870005267274,
       -0.04761667849428568, 0.0012199186682933178, -0.0499900003333289},
      {0.12384181601911835, -0.018913951336973954, 0.6167329257489282, 0.028298955249502173,
       -0.03559632817809154, 0.035712507624961885, 0.03749812501562496},
      {0.0628540156124571, -0.020133870005267274, 0.028298955249502173, 0.043870000000000006, 0.0,
       0.0, 0.0},
      {-0.015252931822172178, -0.04761667849428568, -0.03559632817809154, 0.0, 0.05, 0.0, 0.0},
      {0.060987800406661255, 0.0012199186682933178, 0.035712507624961885, 0.0, 0.0,
       0.03617000000000001, 0.0},
      {0.0009999333346666541, -0.0499900003333289, 0.03749812501562496, 0.0, 0.0, 0.0, 0.05}};
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) EXPECT_NEAR(M(r, c), M_ref[r][c], kTol) << r << "," << c;
  }
  ExpectNear(h.data(),
             {0.02123957634396001, -1.1191363725962382, 0.05798878183535103, 0.13405086214066675,
              0.1541878161824481, 0.33294406544471594, 0.05174912585017457},
             kTol, "h");
  double F[4];
  ActuatorForces(q_.data(), dq_.data(), u_.data(), p_.data(), F);
  ExpectNear(F, {0.07593518118851016, 0.08124845322368227, 0.3426813076446882,
                 -0.037170037123778636}, kTol, "actuator forces");
  // h_cg = h - f_act.
  const double h_cg[7] = {h[0], h[1], h[2], h[3] - F[0], h[4] - F[1], h[5] - F[2], h[6] - F[3]};
  ExpectNear(h_cg,
             {0.02123957634396001, -1.1191363725962382, 0.05798878183535103, 0.058115680952156606,
              0.07293936295876584, -0.009737242199972223, 0.0889191629739532},
             kTol, "h_cg");
  ExpectNear(u_.data(),
             {-0.30000000000000004, 0.5026548245743669, 0.07, -0.28274333882308134, 0.08,
              0.8482300164692441, -0.03, -0.03141592653589792},
             kTol, "u");
  EXPECT_NEAR(HipDamping(p_.data()), 0.1752141546793523, kTol);
  EXPECT_NEAR(LegDamping(p_.data()), 0.28284271247461906, kTol);
}

TEST_F(QuadrupedChecks, ContactKinematics) {
  Body::ContactKinematics<double> ck;
  model_.body().Contacts(q_.data(), dq_.data(), p_.data(), &ck);
  ExpectNear(ck.position[kFront].data(), {0.42354975931801436, 0.0885029552229113}, kTol, "P_F");
  ExpectNear(ck.position[kBack].data(), {-0.7305637936199659, 0.12269411853279433}, kTol, "P_B");
  const double JF[2][7] = {
      {1.0, 0.0, 1.0614970447770886, 1.0689969197777136, -0.30505863644344355, 0.0, 0.0},
      {0.0, 1.0, 0.42354975931801436, -0.32641274099448464, -0.9523335698857135, 0.0, 0.0}};
  const double JB[2][7] = {
      {1.0, 0.0, 1.0273058814672056, 0.0, 0.0, 1.0198060064665806, 0.01999866669333308},
      {0.0, 1.0, -0.7305637936199659, 0.0, 0.0, 0.019398706692533088, -0.999800006666578}};
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 7; ++c) {
      EXPECT_NEAR(ck.jacobian[kFront](r, c), JF[r][c], kTol) << "J_F " << r << "," << c;
      EXPECT_NEAR(ck.jacobian[kBack](r, c), JB[r][c], kTol) << "J_B " << r << "," << c;
    }
  }
  ExpectNear(ck.bias[kFront].data(), {-0.6708315776414469, 0.9105230384267222}, kTol, "dJ_F dq");
  ExpectNear(ck.bias[kBack].data(), {0.20385091648503564, 1.053270646453981}, kTol, "dJ_B dq");
}

struct PhaseCheck {
  double phaseF, phaseB;
  std::vector<double> lambda;  // closed contacts only, front first
  std::vector<double> dydt;
  std::vector<double> events;
};

TEST_F(QuadrupedChecks, FlowLiftoffForcesAndEventsInEveryPhase) {
  const std::vector<PhaseCheck> checks = {
      {2, 2, {},
       {0.7, -0.831400631979054, 0.0, -0.9617969363546061, 0.15, -0.5495244701159239, 0.64,
        4.159881566983676, -0.57, 1.5229578030127238, 0.89, 11.181851592831375, 0.1,
        0.5021275833428765, 1.0, 0.3300094875621065},
       {-0.0885029552229113, -1.0, -0.12269411853279433, -1.0, -1.0}},
      {1, 1, {-0.0481931155276557, 0.1419103751931758, -0.3458325343331207, -0.007605908764954849},
       {0.7, -0.45126956567910015, 0.0, -0.9817816083995555, 0.15, -0.5887302758473218, 0.64,
        1.4011558770121615, -0.57, -0.8169094229038104, 0.89, 0.8255209091991346, 0.1,
        0.5177116386588484, 1.0, 0.3300094875621065},
       {-1.0, -0.2419103751931758, -1.0, -0.09239409123504516, -1.0}},
      {1, 2, {-0.05489380486145144, 0.14384795150452043},
       {0.7, -0.7560980886036253, 0.0, -0.9844177872812141, 0.15, -0.5804242386437753, 0.64,
        1.6536314235837484, -0.57, -0.9025195458605242, 0.89, 11.086152597310331, 0.1,
        0.5011789736337499, 1.0, 0.3300094875621065},
       {-1.0, -0.24384795150452043, -0.12269411853279433, -1.0, -1.0}},
      {2, 1, {-0.34753120365351126, -0.007636560041860755},
       {0.7, -0.5193413292815795, 0.0, -0.9608701866716951, 0.15, -0.5602240450299001, 0.64,
        3.720111007730494, -0.57, 1.6114194516169444, 0.89, 0.8635386073379153, 0.1,
        0.5185350991208485, 1.0, 0.3300094875621065},
       {-0.0885029552229113, -1.0, -1.0, -0.09236343995813925, -1.0}},
  };
  for (const PhaseCheck& c : checks) {
    SCOPED_TRACE("phase " + std::to_string(static_cast<int>(c.phaseF + 2 * c.phaseB)));
    const double z[3] = {c.phaseF, c.phaseB, 0.0};
    Eigen::VectorXd dydt(16);
    model_.FlowMap(0.0, y_.data(), z, p_.data(), dydt.data());
    ExpectNear(dydt.data(), c.dydt, 1e-13, "dydt");
    BoundingQuadruped::FlowTerms<double> f;
    model_.Terms(y_.data(), z, p_.data(), &f);
    std::vector<double> lambda;
    if (c.phaseF == 1) lambda.insert(lambda.end(), {f.lambda[kFront][0], f.lambda[kFront][1]});
    if (c.phaseB == 1) lambda.insert(lambda.end(), {f.lambda[kBack][0], f.lambda[kBack][1]});
    ASSERT_EQ(lambda.size(), c.lambda.size());
    ExpectNear(lambda.data(), c.lambda, kTol, "lambda");
    ExpectNear(FrameworkEvents(z).data(), c.events, kTol, "events");
  }
}

// The excitation stops at its highest non-zero harmonic (two of the ten by default): its values
// against the series summed term by term with std::sin and std::cos, while the highest harmonic
// moves up and down in one parameter buffer (the per-thread answer must follow every change) and
// while two excitations of different layouts take turns.
TEST_F(QuadrupedChecks, ExcitationStopsAtItsHighestNonZeroHarmonic) {
  const FourierExcitation& e = model_.excitation();
  const auto direct = [&e](double tau, const double* p, double* u, double* du) {
    const double w = 2 * M_PI * p[e.frequency_index()];
    for (int a = 0; a < e.num_actuators(); ++a) {
      const int base = e.frequency_index() + 1 + 2 * e.harmonics() * a;
      u[a] = du[a] = 0;
      for (int k = 1; k <= e.harmonics(); ++k) {
        const double s = p[base + k - 1], c = p[base + e.harmonics() + k - 1];
        u[a] += s * std::sin(k * w * tau) + c * std::cos(k * w * tau);
        du[a] += k * w * (s * std::cos(k * w * tau) - c * std::sin(k * w * tau));
      }
    }
  };
  const FourierExcitation other({{"a", "rad", {0.3}, {0.0, 0.0, 0.2}, true, 0.1}}, 3, 0);
  Eigen::VectorXd p_other(8);
  p_other << 0.7, 0.1, 0.3, 0, 0, 0, 0, 0.2;  // f, offset, sin_1..3, cos_1..3
  Eigen::VectorXd p = p_;
  EXPECT_EQ(e.ActiveHarmonics(p.data()), 2);
  const int coslB_10 = static_cast<int>(p.size()) - 1;
  const int sinlF_7 = model_.parameters().IndexOf("sinlF_7");
  for (const auto& [index, value, highest] :
       std::vector<std::tuple<int, double, int>>{{coslB_10, 0.01, 10}, {sinlF_7, -0.02, 10},
                                                 {coslB_10, 0.0, 7}, {sinlF_7, 0.0, 2}}) {
    p[index] = value;
    EXPECT_EQ(e.ActiveHarmonics(p.data()), highest) << model_.parameters()[index].name;
    EXPECT_EQ(other.ActiveHarmonics(p_other.data()), 3);
    double got[4], dgot[4], want[4], dwant[4];
    for (const double tau : {0.0, 0.37, 1.9}) {
      e.Evaluate(tau, p.data(), got, dgot);
      direct(tau, p.data(), want, dwant);
      for (int a = 0; a < 4; ++a) {
        EXPECT_NEAR(got[a], want[a], 1e-14) << "u[" << a << "] at " << tau;
        EXPECT_NEAR(dgot[a], dwant[a], 1e-13) << "du[" << a << "] at " << tau;
      }
      other.Evaluate(tau, p_other.data(), got, dgot);
      const double w = 2 * M_PI * 0.7;
      EXPECT_NEAR(got[0], 0.1 + 0.3 * std::sin(w * tau) + 0.2 * std::cos(3 * w * tau), 1e-14);
    }
  }
  p.segment(kStrideFreq + 1, 80).setZero();
  EXPECT_EQ(e.ActiveHarmonics(p.data()), 0);
}

TEST(QuadrupedImpacts, TouchdownMapsMatchTheSpecification) {
  BoundingQuadrupedOptions remy;
  remy.remy_impacts = true;
  const BoundingQuadruped plain, forced(remy);
  const Eigen::VectorXd y = plain.DefaultContinuousState(), p = plain.DefaultParameters();
  struct Case {
    const BoundingQuadruped* model;
    int event;
    double z[3];
    std::vector<double> dq_plus;
  };
  const std::vector<double> single_f = {0.7432332344051349,  -0.012987244609758712,
                                        0.1322596040459249,  -0.7412022827312227,
                                        0.2992324922697561,  0.8350566087114768,
                                        0.09945537741389165};
  const std::vector<double> single_b = {0.7537214345708856,  0.0001595412218887313,
                                        0.14815805358562026, 0.5642928984301907,
                                        -0.5547712065416891, -0.8858738339288631,
                                        -0.12528923214312615};
  const std::vector<double> both = {0.7950584581518741,  -0.012539056365864542,
                                    0.13084745851442195, -0.7841267491365286,
                                    0.31378744183501095, -0.9089603297281373,
                                    -0.12578928389343066};
  const std::vector<Case> cases = {
      {&plain, kFrontTouchdown, {2, 2, 0}, single_f},
      {&plain, kBackTouchdown, {2, 2, 0}, single_b},
      // Double contact, Remy's map: both feet held whatever the sign of the impulses.
      {&forced, kFrontTouchdown, {2, 1, 0}, both},
      {&forced, kBackTouchdown, {1, 2, 0}, both},
  };
  for (const Case& c : cases) {
    Eigen::VectorXd yp(16);
    double zp[3];
    EXPECT_FALSE(c.model->JumpMap(c.event, 0.0, y.data(), c.z, p.data(), yp.data(), zp));
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(yp[kDQ[i]], c.dq_plus[i], kTol) << "event " << c.event << " dq+[" << i << "]";
      EXPECT_EQ(yp[kQ[i]], y[kQ[i]]);
    }
    EXPECT_EQ(yp[kTime], y[kTime]);
    EXPECT_EQ(yp[kPosWork], y[kPosWork]);
    EXPECT_EQ(zp[c.event == kFrontTouchdown ? kPhaseF : kPhaseB], kStance);
  }
  // With complementarity (the default), a foot already down stays closed only while its normal
  // impulse pushes. In the double-contact solution above (spec: Lambda = (-0.0612, -0.0266,
  // -0.0590, 0.0101)) the back foot pushes and the front foot pulls: so a front touchdown with the
  // back foot down keeps both (Remy's result), while a back touchdown with the front foot down
  // releases the front foot and is the single-contact map of the back foot.
  Eigen::VectorXd yp(16);
  double zp[3];
  const double back_down[3] = {2, 1, 0}, front_down[3] = {1, 2, 0};
  plain.JumpMap(kFrontTouchdown, 0.0, y.data(), back_down, p.data(), yp.data(), zp);
  EXPECT_EQ(zp[kPhaseF], kStance);
  EXPECT_EQ(zp[kPhaseB], kStance);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(yp[kDQ[i]], both[i], kTol);
  plain.JumpMap(kBackTouchdown, 0.0, y.data(), front_down, p.data(), yp.data(), zp);
  EXPECT_EQ(zp[kPhaseB], kStance);
  EXPECT_EQ(zp[kPhaseF], kFlight);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(yp[kDQ[i]], single_b[i], kTol);
}

TEST(QuadrupedImpacts, StrideEndResetsTheClockAndSetsCOT) {
  const BoundingQuadruped m;
  Eigen::VectorXd y = m.DefaultContinuousState(), p = m.DefaultParameters();
  y[kTime] = 2.0;
  y[kX] = 1.5;
  y[kPosWork] = 0.3;
  const double z[3] = {2, 2, 0};
  Eigen::VectorXd yp(16);
  double zp[3];
  EXPECT_TRUE(m.JumpMap(kStrideEnd, 0.0, y.data(), z, p.data(), yp.data(), zp));
  EXPECT_EQ(yp[kTime], 0.0);  // 2 - 1/0.5
  EXPECT_EQ(yp[kX], 1.5);     // x and posWork are not reset by the stride-ending jump
  EXPECT_EQ(yp[kPosWork], 0.3);
  EXPECT_DOUBLE_EQ(zp[kCOT], 0.2);
}

}  // namespace
}  // namespace hybridgait
