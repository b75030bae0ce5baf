// ExpectSameSimulation: two simulations that must agree bit for bit (the same arithmetic on two
// paths): status, end point, the integrator's work and every event.
#pragma once

#include <gtest/gtest.h>

#include "hybridgait/sim/simulator.h"

namespace hybridgait::testing {

inline void ExpectSameSimulation(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.t_final, b.t_final);
  EXPECT_EQ(a.y_final, b.y_final);
  EXPECT_EQ(a.counters.steps, b.counters.steps);
  EXPECT_EQ(a.counters.rhs_evals, b.counters.rhs_evals);
  EXPECT_EQ(a.counters.root_evals, b.counters.root_evals);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (int k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].time, b.events[k].time) << "event " << k;
    EXPECT_EQ(a.events.y_minus(k), b.events.y_minus(k)) << "event " << k;
  }
}

}  // namespace hybridgait::testing
