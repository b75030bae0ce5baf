// The accepted ranges of user-given numerical options, shared by the command line and the study
// reader so that both refuse the same values with the same limits in their messages.
//
// The ranges are what the numerics can honour, not what the types allow: a relative tolerance of
// 0.5 "succeeds" with a meaningless trajectory, one of 1e-30 is below double precision, and a
// stride of 1e100 time units is no stride (CVODE cannot even take its first step towards it).
#pragma once

namespace hybridgait::option_limits {

inline constexpr double kRtolMin = 1e-14;  // below this CVODE cannot meet it in double precision
inline constexpr double kRtolMax = 1e-3;   // above this the trajectory is not a result
inline constexpr double kAtolMin = 1e-20;
inline constexpr double kAtolMax = 1e-3;
inline constexpr double kTMaxMax = 1e6;  // longest stride [model time]
// find-cycle's residual tolerance: above this a guess that merely walks "converges" (1 did, at
// the first iteration, from a state 0.01 away from the cycle).
inline constexpr double kResidualToleranceMax = 1e-4;

}  // namespace hybridgait::option_limits
