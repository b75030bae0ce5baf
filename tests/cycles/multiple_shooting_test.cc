// Multiple shooting (CycleOptions::shooting): the same gaits as single shooting, convergence where
// single shooting stalls, and the options it refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/cycle.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;

CycleResult Search(const HybridModel& m, int strides, Shooting shooting, int segments = 0,
                   CycleJacobian jacobian = CycleJacobian::kCentralDifference) {
  CycleOptions o;
  o.stride_map.strides = strides;
  o.shooting = shooting;
  o.segments = segments;
  o.jacobian = jacobian;
  o.compute_floquet = false;
  // Below the default 1e-10: the gaits are compared to 1e-10, and a residual r leaves the state
  // uncertain by about r times the condition number of the equations.
  o.residual_tolerance = 1e-12;
  return FindCycle(m, m.DefaultContinuousState(), m.DefaultDiscreteState(), m.DefaultParameters(),
                   o);
}

// The gait's free states, whatever the number of strides of the map (a period-one gait).
void ExpectSameGait(const CycleResult& a, const CycleResult& b, double tol) {
  ASSERT_EQ(a.unknowns.size(), b.unknowns.size());
  for (int i = 0; i < a.unknowns.size(); ++i) {
    EXPECT_NEAR(a.unknowns[i], b.unknowns[i], tol) << a.unknown_names[static_cast<size_t>(i)];
  }
  EXPECT_NEAR(a.stride_time / a.options.stride_map.strides,
              b.stride_time / b.options.stride_map.strides, tol);
}

TEST(MultipleShooting, CompassGaitTwoStridesConvergesWhereSingleShootingStalls) {
  const auto m = BuiltinModels().Create("compass_gait");
  const CycleResult single2 = Search(*m, 2, Shooting::kSingle);
  EXPECT_FALSE(single2.converged());  // the reason for multiple shooting
  const CycleResult multi = Search(*m, 2, Shooting::kMultiple);
  ASSERT_TRUE(multi.converged()) << multi.message;
  EXPECT_EQ(multi.segments, 2);
  EXPECT_LE(multi.residual, 1e-12 * 2);
  ASSERT_EQ(multi.segment_starts.rows(), 2);
  // A period-one gait: the second segment starts where the first did, and both are the gait
  // single shooting finds over one stride.
  const CycleResult single1 = Search(*m, 1, Shooting::kSingle);
  ASSERT_TRUE(single1.converged()) << single1.message;
  ExpectSameGait(multi, single1, 1e-10);
  for (int i = 0; i < multi.unknowns.size(); ++i) {
    EXPECT_NEAR(multi.segment_starts(1, i), single1.unknowns[i], 1e-10);
  }
  // Junction residuals are named by state and junction, then the closing periodicity's.
  EXPECT_EQ(multi.residual_names.front(), multi.unknown_names.front() + "@1");
  EXPECT_EQ(multi.residual_names.size(), 2 * multi.unknown_names.size());
  // The cycle's events are those of the whole (two-stride) map.
  EXPECT_EQ(multi.events.size(), 2 * single1.events.size());
}

TEST(MultipleShooting, OneSegmentAndExactJacobiansGiveTheSingleShootingGait) {
  for (const char* name : {"simplest_walker", "compass_gait", "passive_biped"}) {
    SCOPED_TRACE(name);
    const auto m = BuiltinModels().Create(name);
    const CycleResult single = Search(*m, 1, Shooting::kSingle);
    ASSERT_TRUE(single.converged()) << single.message;
    const CycleResult one = Search(*m, 1, Shooting::kMultiple);
    ASSERT_TRUE(one.converged()) << one.message;
    EXPECT_EQ(one.segments, 1);
    ExpectSameGait(one, single, 1e-10);
    const CycleResult exact = Search(*m, 2, Shooting::kMultiple, 2, CycleJacobian::kExact);
    ASSERT_TRUE(exact.converged()) << exact.message;
    ExpectSameGait(exact, single, 1e-10);
  }
}

TEST(MultipleShooting, SegmentsOfSeveralStrides) {
  const auto m = BuiltinModels().Create("simplest_walker");
  const CycleResult single = Search(*m, 1, Shooting::kSingle);
  const CycleResult multi = Search(*m, 4, Shooting::kMultiple, 2);
  ASSERT_TRUE(multi.converged()) << multi.message;
  EXPECT_EQ(multi.segments, 2);
  ExpectSameGait(multi, single, 1e-10);
  // 40 segments: 80 unknowns, past the size where the block-sparse factorization takes over.
  const CycleResult many = Search(*m, 40, Shooting::kMultiple);
  ASSERT_TRUE(many.converged()) << many.message;
  EXPECT_EQ(many.segments, 40);
  ExpectSameGait(many, single, 1e-10);
  for (int k = 0; k < 40; ++k) {
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(many.segment_starts(k, i), single.unknowns[i], 1e-10);
  }
}

TEST(MultipleShooting, RefusesWhatItCannotSolveWithTheFix) {
  const auto m = BuiltinModels().Create("compass_gait");
  CycleOptions o;
  o.segments = 2;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("needs multiple shooting"));
  o.shooting = Shooting::kMultiple;
  o.stride_map.strides = 3;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("do not divide"));
  o.segments = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("segments"));
  o.segments = 0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.stride_map.free_states = std::vector<std::string>{"theta_st", "dtheta_st"};
  EXPECT_THAT([&] { CycleFinder f(*m, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("not free: theta_sw, dtheta_sw")));
  EXPECT_THROW(kShootings.Parse("double"), UnknownName);
  EXPECT_EQ(kShootings.Parse(ToString(Shooting::kMultiple)), Shooting::kMultiple);
}

}  // namespace
}  // namespace hybridgait
