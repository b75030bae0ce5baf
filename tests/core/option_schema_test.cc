// The option schema: each kind of range accepts and refuses what its words say, and the message
// of a refused value names the value, the flag, the range and a fix that is itself accepted.
#include "hybridgait/core/option_schema.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "hybridgait/continuation/continuation.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/optimize/optimize.h"
#include "hybridgait/pictures/animation.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/sim/simulator_options.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(OptionSchema, FlagIsTheKeyWithDashes) {
  EXPECT_EQ(option::kMaxEvents.Flag(), "--max-events");
  EXPECT_EQ(option::kResidualTolerance.Flag(), "--residual-tolerance");
  EXPECT_EQ(option::kRtol.Flag(), "--rtol");
}

TEST(OptionSchema, ClosedRealRange) {
  const OptionSpec& s = option::kRtol;  // [1e-14, 1e-3]
  EXPECT_TRUE(s.Accepts(1e-14));
  EXPECT_TRUE(s.Accepts(1e-3));
  EXPECT_FALSE(s.Accepts(0.99e-14));
  EXPECT_FALSE(s.Accepts(1.01e-3));
  EXPECT_FALSE(s.Accepts(kNan));
  EXPECT_EQ(s.RangeText(), "must lie in [1e-14, 0.001]");
}

TEST(OptionSchema, PositiveWithAndWithoutMaximum) {
  const OptionSpec& t = option::kTMax;  // (0, 1e6]
  EXPECT_FALSE(t.Accepts(0));
  EXPECT_TRUE(t.Accepts(1e-300));
  EXPECT_TRUE(t.Accepts(1e6));
  EXPECT_FALSE(t.Accepts(1e100));
  EXPECT_EQ(t.RangeText(), "must be positive and at most 1e+06");
  const OptionSpec& d = option::kOutputInterval;  // (0, inf)
  EXPECT_FALSE(d.Accepts(0));
  EXPECT_FALSE(d.Accepts(-1));
  EXPECT_FALSE(d.Accepts(kInf));
  EXPECT_TRUE(d.Accepts(1e300));
  EXPECT_EQ(d.RangeText(), "must be positive");
}

TEST(OptionSchema, IntegerRanges) {
  const OptionSpec& s = option::kCycleStrides;  // 1..1000
  EXPECT_TRUE(s.Accepts(1));
  EXPECT_TRUE(s.Accepts(1000));
  EXPECT_FALSE(s.Accepts(0));
  EXPECT_FALSE(s.Accepts(1001));
  EXPECT_FALSE(s.Accepts(2.5));  // not an integer value
  EXPECT_EQ(s.RangeText(), "must be an integer from 1 to 1000");
  EXPECT_EQ(option::kMaxEvents.RangeText(), "must be an integer of at least 1");
  EXPECT_TRUE(option::kMaxEvents.Accepts(std::numeric_limits<int>::max()));
  EXPECT_FALSE(option::kMaxEvents.Accepts(2147483648.0));  // would not fit SimulatorOptions' int
}

TEST(OptionSchema, UnboundedRealNeedsOnlyFinite) {
  EXPECT_TRUE(option::kTo.Accepts(-1e300));
  EXPECT_FALSE(option::kTo.Accepts(kInf));
  EXPECT_EQ(option::kTo.RangeText(), "must be a finite number");
}

TEST(OptionSchema, HelpTextCarriesTheRange) {
  EXPECT_EQ(option::kRtol.HelpText(), "Relative tolerance of the integrator, 1e-14 to 0.001");
  EXPECT_EQ(option::kCycleStrides.HelpText(), "Strides per stride map (2: period two), 1 to 1000");
  EXPECT_EQ(option::kTMax.HelpText(), "Longest stride [model time], positive, at most 1e+06");
  EXPECT_EQ(option::kMaxEvents.HelpText(),
            "Most events (impacts and transitions) before stopping, at least 1");
}

TEST(OptionSchema, CheckOptionNamesValueFlagRangeAndFix) {
  EXPECT_EQ(CheckOption(option::kFps, 30, "30", "--fps"), 30);
  EXPECT_THAT([] { CheckOption(option::kFps, 2000, "2e3", "--fps"); },
              ThrowsMessage<InvalidArgument>(
                  "invalid value '2e3' for --fps: must be positive and at most 1000; give a "
                  "frame rate such as 30"));
}

// Every option's example is one of its own values, so that the fix in a message is accepted.
TEST(OptionSchema, EveryExampleIsAccepted) {
  for (const OptionSpec* s :
       {&option::kRtol, &option::kAtol, &option::kTMax, &option::kSimulateStrides,
        &option::kMaxEvents, &option::kOutputInterval, &option::kCycleStrides,
        &option::kMaxIterations, &option::kResidualTolerance, &option::kTo, &option::kFrom,
        &option::kStep, &option::kMaxStep, &option::kMaxPoints, &option::kMaxEvals,
        &option::kMaxMultiplier, &option::kAnimateStrides, &option::kFps}) {
    SCOPED_TRACE(s->key);
    EXPECT_TRUE(s->Accepts(std::stod(s->example)));
  }
}

}  // namespace
}  // namespace hybridgait
