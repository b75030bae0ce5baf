#include "hybridgait/cycles/cycle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_models.h"

namespace hybridgait {
namespace {

using cycles_test::RimlessWheel;

TEST(FindCycle, RimlessWheelSmoke) {
  const RimlessWheel model;
  CycleOptions o;
  o.floquet.method = FloquetMethod::kExact;
  const CycleResult c = FindCycle(model, Eigen::Vector2d(0, 1.0), Eigen::VectorXd(),
                                  model.DefaultParameters(), o);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_NEAR(c.state[1], RimlessWheel::FixedPoint(0.08, M_PI / 8), 1e-9);
  ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
  EXPECT_NEAR(c.floquet.max_abs, 0.5, 1e-9);
  std::cout << c.message << "\n" << c.floquet.message << "\n";
}

}  // namespace
}  // namespace hybridgait
