// Continuation by multiple shooting (LimitCycleProblemOptions::shooting): the compass gait's
// branch over two strides per map, which single shooting cannot start from the model's default
// state, followed by multiple shooting and then, from its start, by single shooting to the same
// end point; the multipliers of the composed segment blocks against the one-stride map's squared
// (a period-one gait's two-stride monodromy is the one-stride monodromy squared).
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace multiple_shooting_continuation_test {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kSlope0 = 0.0525, kSlopeEnd = 0.0545;

LimitCycleProblemOptions Options(int strides, Shooting shooting, int segments = 0) {
  LimitCycleProblemOptions o;
  o.parameter = "slope";
  o.stride_map.strides = strides;
  // Tight tolerances: the branches are compared to 1e-10, and the two formulations integrate the
  // strides in different pieces (a restart at the junction), so they differ at the level of rtol.
  o.stride_map.simulator.rtol = 1e-11;
  o.stride_map.simulator.atol = 1e-13;
  o.jacobian = LimitCycleJacobian::kExact;
  o.shooting = shooting;
  o.segments = segments;
  return o;
}

ContinuationOptions Range() {
  ContinuationOptions o;
  o.target = kSlopeEnd;
  o.residual_tolerance = 1e-11;
  o.initial_step = 1e-3;
  o.max_step = 2e-3;
  o.detect_bifurcations = false;
  return o;
}

CycleOptions Search() {
  CycleOptions c;
  c.residual_tolerance = 1e-12;
  c.compute_floquet = false;
  c.jacobian = CycleJacobian::kExact;
  return c;
}

// Multipliers sorted by decreasing modulus, then by real part (a conjugate pair's order).
std::vector<std::complex<double>> Sorted(const Eigen::VectorXcd& mu) {
  std::vector<std::complex<double>> v(mu.data(), mu.data() + mu.size());
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  return v;
}

TEST(MultipleShootingContinuation, TwoStrideBranchAgreesWithSingleShootingWhereBothConverge) {
  const auto m = BuiltinModels().Create("compass_gait");
  const Eigen::VectorXd y0 = m->DefaultContinuousState();
  LimitCycleProblem multi(*m, Options(2, Shooting::kMultiple));
  LimitCycleProblem single(*m, Options(2, Shooting::kSingle));
  EXPECT_EQ(multi.dimension(), 2 * single.dimension());
  EXPECT_EQ(multi.UnknownNames()[static_cast<size_t>(single.dimension())],
            single.UnknownNames()[0] + "@1");

  // From the model's default state single shooting over two strides stalls; multiple shooting
  // finds the gait and its branch continues.
  EXPECT_FALSE(single.FindCycle(y0, kSlope0, Search()).converged());
  const CycleResult start = multi.FindCycle(y0, kSlope0, Search());
  ASSERT_TRUE(start.converged()) << start.message;
  const Eigen::VectorXd x_start = multi.CycleUnknowns(start, y0);
  ASSERT_EQ(x_start.size(), multi.dimension());
  const ContinuationResult rm = Continue(multi, x_start, kSlope0, Range());
  ASSERT_EQ(rm.status, ContinuationStatus::kReachedEnd) << rm.message;
  ASSERT_GE(rm.branch.points.size(), 3u);

  // Single shooting from the first segment's start converges (Newton from a point on the branch)
  // and follows the same branch to the same end point.
  const int n = single.dimension();
  const ContinuationResult rs = Continue(single, x_start.head(n), kSlope0, Range());
  ASSERT_EQ(rs.status, ContinuationStatus::kReachedEnd) << rs.message;
  const BranchPoint& em = rm.branch.points.back();
  const BranchPoint& es = rs.branch.points.back();
  ASSERT_EQ(em.parameter, kSlopeEnd);
  ASSERT_EQ(es.parameter, kSlopeEnd);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(em.x[i], es.x[i], 1e-10) << single.UnknownNames()[i];
  ASSERT_EQ(em.data.outputs.size(), es.data.outputs.size());
  for (int i = 0; i < em.data.outputs.size(); ++i) {
    if (std::isfinite(es.data.outputs[i])) {
      EXPECT_NEAR(em.data.outputs[i], es.data.outputs[i], 1e-10);
    }
  }
  // The junction states: the second stride's start is the first stride's end.
  Eigen::VectorXd r(multi.dimension());
  ASSERT_EQ(multi.Residual(em.x, em.parameter, &r), EvalStatus::kOk);
  EXPECT_LE(r.lpNorm<Eigen::Infinity>(), 1e-11);

  // Stability: every point's multipliers, from the product of the segment blocks, are the squares
  // of the one-stride map's at the same state (single shooting over one stride, exact Jacobian).
  LimitCycleProblem one(*m, Options(1, Shooting::kSingle));
  for (const BranchPoint& pt : rm.branch.points) {
    ASSERT_TRUE(pt.has_multipliers);
    Eigen::MatrixXd j(n, n + 1);
    ASSERT_EQ(one.Jacobian(pt.x.head(n), pt.parameter, &j), EvalStatus::kOk);
    const Eigen::VectorXcd mu1 = MapMultipliersFromResidualJacobian(j);
    Eigen::VectorXcd squared = mu1.array().square();
    const auto a = Sorted(pt.multipliers), b = Sorted(squared);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_LT(std::abs(a[i] - b[i]), 1e-7) << i;
  }
  EXPECT_NEAR(em.MaxAbsMultiplier(), es.MaxAbsMultiplier(), 1e-8);
}

TEST(MultipleShootingContinuation, OptionsItCannotServeAreRejectedWithTheFix) {
  const auto m = BuiltinModels().Create("compass_gait");
  std::string why;
  EXPECT_FALSE(Options(1, Shooting::kMultiple, 2).IsValid(&why));
  EXPECT_THAT(why, HasSubstr("2 segments do not divide the 1 strides"));
  EXPECT_FALSE(Options(2, Shooting::kSingle, 2).IsValid(&why));
  EXPECT_THAT(why, HasSubstr("needs multiple shooting"));
  LimitCycleProblemOptions partial = Options(2, Shooting::kMultiple);
  partial.stride_map.free_states = {"theta_st", "dtheta_st"};
  partial.stride_map.periodic_states = {"theta_st", "dtheta_st"};
  EXPECT_THAT([&] { LimitCycleProblem p(*m, partial); },
              ThrowsMessage<InvalidArgument>(HasSubstr("not free")));
}

}  // namespace multiple_shooting_continuation_test
}  // namespace hybridgait
