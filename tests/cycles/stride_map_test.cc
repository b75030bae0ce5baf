#include "hybridgait/poincare/stride_map.h"

#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "hybridgait/core/errors.h"
#include "builtin_models.h"
#include "test_models.h"

namespace hybridgait {
namespace {

using cycles_test::RimlessWheel;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The rimless wheel's return map in closed form: dtheta' = cos(2 alpha) sqrt(dtheta^2 +
// 4 (g/l) sin(alpha) sin(slope)) (Tedrake, citing Coleman 1998).
TEST(StrideMap, RimlessWheelMatchesClosedFormReturnMap) {
  const RimlessWheel model;
  StrideMap map(model);
  const Eigen::VectorXd p = model.DefaultParameters();
  const double slope = p[0], alpha = p[1], g = p[2];
  for (double w : {1.0, 1.2, 1.5, 2.5}) {
    Eigen::Vector2d y(0.3 /* overwritten by the section */, w);
    const StrideResult r = map.Apply(y, Eigen::VectorXd(), p);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_DOUBLE_EQ(r.y_start[0], slope - alpha);  // completed on the section
    const double expected =
        std::cos(2 * alpha) * std::sqrt(w * w + 4 * g * std::sin(alpha) * std::sin(slope));
    EXPECT_NEAR(r.y_end[1], expected, 1e-9 * expected);
    EXPECT_NEAR(r.y_end[0], slope - alpha, 1e-15);
    EXPECT_EQ(r.simulation.events.size(), 1);
    EXPECT_GT(r.stride_time, 0);
    EXPECT_DOUBLE_EQ(r.stride_time, r.simulation.events[0].time);
  }
  EXPECT_EQ(map.strides_simulated(), 4);
}

// A search applies the map thousands of times: after the first application (which sizes the
// result's buffers), applying it again into the same result allocates nothing, stride outputs
// (step length, speed: a ratio) included.
TEST(StrideMap, ApplyAllocatesNothingAfterTheFirst) {
  if (!testing::AllocationCounter::Available()) GTEST_SKIP() << "sanitizer build";
  const std::unique_ptr<HybridModel> model = BuiltinModels().Create("passive_biped");
  StrideMapOptions o;
  o.simulator.method = IntegratorMethod::kDopri5;
  StrideMap map(*model, o);
  const Eigen::VectorXd y = model->DefaultContinuousState(), z = model->DefaultDiscreteState(),
                        p = model->DefaultParameters();
  StrideResult r;
  map.Apply(y, z, p, &r);
  ASSERT_TRUE(r.ok()) << r.message;
  const Eigen::VectorXd outputs = r.outputs;
  ASSERT_EQ(outputs.size(), model->num_outputs());
  testing::AllocationCounter counter;
  for (int i = 0; i < 5; ++i) map.Apply(y, z, p, &r);
  EXPECT_EQ(counter.count(), 0);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.outputs, outputs);
}

TEST(StrideMap, FailedStrideIsAStatusNotAnException) {
  const RimlessWheel model;
  StrideMap map(model);
  // Rolling backwards: no touchdown before t_max.
  const StrideResult r = map.Apply(Eigen::Vector2d(0, -0.5), Eigen::VectorXd(),
                                   model.DefaultParameters());
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.message.empty());
}

TEST(StrideMap, ResolvesNamesAndRejectsBadOnes) {
  const auto owned = BuiltinModels().Create("simplest_walker");
  const HybridModel& model = *owned;
  StrideMapOptions o;
  o.free_parameters = {"slope"};
  StrideMap map(model, o);
  EXPECT_THAT(map.UnknownNames(), ::testing::ElementsAre("theta", "dtheta", "slope"));
  EXPECT_EQ(map.section_states(), (std::vector<int>{0, 1}));
  EXPECT_EQ(map.dependent_states(), (std::vector<int>{2, 3}));
  Eigen::VectorXd y, p;
  map.Unpack(Eigen::Vector3d(0.2, -0.2, 0.01), model.DefaultContinuousState(), Eigen::VectorXd(),
             model.DefaultParameters(), &y, &p);
  EXPECT_DOUBLE_EQ(y[2], 0.4);
  EXPECT_DOUBLE_EQ(y[3], (1 - std::cos(0.4)) * -0.2);
  EXPECT_DOUBLE_EQ(p[0], 0.01);
  EXPECT_EQ(map.Pack(y, p), Eigen::Vector3d(0.2, -0.2, 0.01));

  StrideMapOptions bad;
  bad.free_states = std::vector<std::string>{"theta", "dtheta", "phi"};
  EXPECT_THAT([&] { StrideMap m(model, bad); },
              ThrowsMessage<InvalidArgument>(HasSubstr("'phi' of model simplest_walker "
                                                       "cannot be free")));
  StrideMapOptions typo;
  typo.free_parameters = {"slop"};
  EXPECT_THAT([&] { StrideMap m(model, typo); },
              ThrowsMessage<UnknownName>(HasSubstr("unknown parameter 'slop'")));
  StrideMapOptions zero;
  zero.strides = 0;
  std::string why;
  EXPECT_FALSE(zero.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("strides = 0"));
  EXPECT_THROW(StrideMap(model, zero), InvalidArgument);
  EXPECT_THROW(map.Apply(Eigen::Vector2d(0.2, -0.2), Eigen::VectorXd(), model.DefaultParameters()),
               InvalidArgument);
}

}  // namespace
}  // namespace hybridgait
