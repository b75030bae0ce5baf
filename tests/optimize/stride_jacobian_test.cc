// StrideJacobian (the one place for derivatives of the stride map and its outputs, used by the
// cycle search, continuation and optimize): exact state columns against central differences of
// the stride map, parameter columns, and the outputs' chain rule.
#include "hybridgait/cycles/stride_jacobian.h"

#include <gtest/gtest.h>

#include "bounding_quadruped/bounding_quadruped.h"
#include "builtin_models.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

double MaxRelError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return ((a - b).cwiseAbs().array() / (1.0 + b.cwiseAbs().array())).maxCoeff();
}

void Compare(const HybridModel& m, const Vec& y, const Vec& z, const Vec& p,
             const std::vector<std::string>& params, double tol) {
  // The reference: central differences (step 1e-5) of a map integrated to rtol 1e-13. Measured
  // agreement: 5.5e-6 on the quadruped (the reference's own noise: a step of 1e-6 makes it 1.4e-5),
  // 1.2e-5 in the simplest walker's slope column (the same with sensitivity tolerances 1e-12 and
  // reference steps 1e-5 or 1e-6: a systematic difference not yet explained), 2e-6 elsewhere.
  StrideMap map(m);
  StrideMapOptions tight;
  tight.simulator.rtol = 1e-13;
  tight.simulator.atol = 1e-15;
  StrideMap tight_map(m, tight);
  const StrideResult center = map.Apply(y, z, p), tight_center = tight_map.Apply(y, z, p);
  ASSERT_TRUE(center.ok() && tight_center.ok()) << center.message;
  const std::vector<int> pi = m.parameters().IndicesOf(params);
  SimulatorOptions sens;
  sens.rtol = 1e-12;
  sens.atol = 1e-14;
  StrideJacobian exact(map, true, 1e-6, sens), fd(tight_map, false, 1e-5);
  StrideJacobianResult a, b;
  exact.Compute(y, z, p, center, map.free_states(), pi, &a);
  fd.Compute(y, z, p, tight_center, map.free_states(), pi, &b);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(b.ok) << b.message;
  for (int c = 0; c < a.dyend.cols(); ++c) {
    EXPECT_LT(MaxRelError(a.dyend.col(c), b.dyend.col(c)), tol) << m.name() << " dy_end column " << c;
  }
  EXPECT_LT(MaxRelError(a.doutputs, b.doutputs), tol) << m.name() << " d outputs";
  EXPECT_LT(MaxRelError(a.dystart, b.dystart), 1e-9) << m.name() << " dy_start";
  // Something to compare: the objective's gradient is not zero.
  EXPECT_GT(a.doutputs.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(StrideJacobian, ExactMatchesCentralDifferencesOnTheQuadruped) {
  const BoundingQuadruped m;
  Compare(m, m.DefaultContinuousState(), m.DefaultDiscreteState(), m.DefaultParameters(),
          {"sinalphaF_1", "kl"}, 1e-5);
}

TEST(StrideJacobian, ExactMatchesCentralDifferencesOnWalkersWithSectionCompletion) {
  for (const char* name : {"simplest_walker", "passive_biped", "rimless_wheel"}) {
    const auto m = BuiltinModels().Create(name);
    Compare(*m, m->DefaultContinuousState(), m->DefaultDiscreteState(), m->DefaultParameters(),
            {"slope"}, 2e-5);
  }
}

}  // namespace
}  // namespace hybridgait
