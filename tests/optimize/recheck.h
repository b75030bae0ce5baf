// The check every optimize test ends with: the result's gait found again from (y, z) at the final
// parameters by a separate cycle search, periodic to 1e-9, with the reported objective.
#pragma once

#include <gtest/gtest.h>

#include "hybridgait/optimize/optimize.h"

namespace hybridgait {

inline void RecheckOptimum(const HybridModel& m, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                           const Eigen::VectorXd& p, const OptimizeResult& r) {
  Eigen::VectorXd final_p = p;
  for (size_t i = 0; i < r.varied.size(); ++i) {
    final_p[m.parameters().IndexOf(r.varied[i])] = r.final_values[static_cast<Eigen::Index>(i)];
  }
  CycleOptions co;
  co.compute_floquet = false;
  const CycleResult c = FindCycle(m, y, z, final_p, co);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_LE(c.residual, 1e-9);
  EXPECT_NEAR(c.outputs[m.OutputIndex(r.objective)], r.final_objective, 1e-8);
}

}  // namespace hybridgait
