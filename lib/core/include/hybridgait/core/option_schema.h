// The one schema of the user-given numerical options: each option's key, type, accepted range, an
// example value and its meaning, declared once here and used by the command line (its parsing and
// --help text), the study reader (its type and range checks) and the library's IsValid where the
// library has the same limit. The default value of an option is the library's own (the member
// initialiser of SimulatorOptions, CycleOptions, ...), which the help text prints from there.
//
// The ranges are what the numerics can honour, not what the types allow: a relative tolerance of
// 0.5 "succeeds" with a meaningless trajectory, one of 1e-30 is below double precision, and a
// stride of 1e100 time units is no stride (CVODE cannot even take its first step towards it).
//
// Names: `key` is the study file's key ("max_events"); the command-line flag is the key with '-'
// for '_' ("--max-events"). Options of the same key may differ per subcommand (simulate accepts
// more strides than find-cycle), so each subcommand's option is its own entry.
#pragma once

#include <limits>
#include <string>

namespace hybridgait {

enum class OptionType { kInteger, kReal };

struct OptionSpec {
  const char* key;   // study key; the flag is "--" + key with '-' for '_'
  OptionType type;
  double min;        // -infinity: no lower bound
  double max;        // +infinity: no upper bound
  bool above_min;    // true: values must exceed min (e.g. positive), false: at least min
  const char* example;  // a sensible value, for the fix in messages ("1e-10")
  const char* what;     // what the value is, for the fix: "a relative tolerance"
  const char* help;     // meaning, for --help (the range is appended from min/max)

  // "--max-events"
  std::string Flag() const;
  // True if x is finite, of the type (an integer value for kInteger) and within the range.
  bool Accepts(double x) const;
  // The range in words: "must lie in [1e-14, 0.001]", "must be an integer from 1 to 1000",
  // "must be positive", "must be positive and at most 1e+06", "must be a finite number".
  std::string RangeText() const;
  // "give a relative tolerance such as 1e-10"
  std::string Fix() const;
  // `help` and the range in words for --help: "Relative tolerance of the integrator, 1e-14 to
  // 0.001".
  std::string HelpText() const;
};

// Throws InvalidArgument "invalid value 'TEXT' for WHERE: RANGE; FIX" unless spec.Accepts(x);
// returns x. `text` is the value as the user wrote it (a number formatted by NumberForMessage if
// it came from a typed source such as a study file).
double CheckOption(const OptionSpec& spec, double x, const std::string& text,
                   const std::string& where);

// For the library's IsValid: true if spec.Accepts(x); otherwise writes "KEY = X is invalid: RANGE;
// FIX" to *why (when why is not null) and returns false. The library checks the same range as the
// command line and the study reader, from the same declaration.
bool ValidOption(const OptionSpec& spec, double x, std::string* why);

namespace option {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kIntMax = static_cast<double>(std::numeric_limits<int>::max());

// Integrator (every simulating subcommand; [integrator] in studies).
inline constexpr OptionSpec kRtol{"rtol", OptionType::kReal, 1e-14, 1e-3, false, "1e-10",
                                  "a relative tolerance",
                                  "Relative tolerance of the integrator"};
inline constexpr OptionSpec kAtol{"atol", OptionType::kReal, 1e-20, 1e-3, false, "1e-12",
                                  "an absolute tolerance",
                                  "Absolute tolerance of the integrator"};
inline constexpr OptionSpec kTMax{"t_max", OptionType::kReal, 0, 1e6, true, "10",
                                  "the longest stride time", "Longest stride [model time]"};

// simulate
inline constexpr OptionSpec kSimulateStrides{"strides", OptionType::kInteger, 1, 1e6, false, "5",
                                             "a number of strides", "Strides to simulate"};
inline constexpr OptionSpec kMaxEvents{"max_events", OptionType::kInteger, 1, kIntMax, false,
                                       "100", "a number of events",
                                       "Most events (impacts and transitions) before stopping"};
inline constexpr OptionSpec kOutputInterval{"output_interval", OptionType::kReal, 0, kInf, true,
                                            "0.01", "a sampling interval",
                                            "Sampling interval of --out [model time]"};

// find-cycle
inline constexpr OptionSpec kCycleStrides{"strides", OptionType::kInteger, 1, 1000, false, "1",
                                          "a number of strides",
                                          "Strides per stride map (2: period two)"};
inline constexpr OptionSpec kMaxIterations{"max_iterations", OptionType::kInteger, 1, 10000, false,
                                           "50", "a number of iterations",
                                           "Most Ceres iterations"};
// Above 1e-4 a guess that merely walks "converges" (1 did, at the first iteration, from a state
// 0.01 away from the cycle).
inline constexpr OptionSpec kResidualTolerance{
    "residual_tolerance", OptionType::kReal, 0, 1e-4, true, "1e-10", "a tolerance",
    "Converged when max |P(x) - x| is at most this (relative to max(1, |value|))"};

inline constexpr OptionSpec kSegments{
    "segments", OptionType::kInteger, 1, 1000, false, "2", "a number of segments",
    "Multiple shooting: segments of the stride map, whole strides each (default one per stride)"};

// continue
inline constexpr OptionSpec kTo{"to", OptionType::kReal, -kInf, kInf, false, "0.02",
                                "the end value of the parameter", "End value of the parameter"};
inline constexpr OptionSpec kFrom{"from", OptionType::kReal, -kInf, kInf, false, "0.002",
                                  "the start value of the parameter",
                                  "Start value of the parameter"};
inline constexpr OptionSpec kStep{"step", OptionType::kReal, 0, kInf, true, "0.01",
                                  "an arclength step", "First arclength step"};
inline constexpr OptionSpec kMaxStep{"max_step", OptionType::kReal, 0, kInf, true, "0.02",
                                     "an arclength step", "Largest arclength step"};
inline constexpr OptionSpec kMaxPoints{"max_points", OptionType::kInteger, 2, 1e6, false, "200",
                                       "a number of points", "Most points on the branch"};

// bifurcations (the tree of branches: period doublings double the period)
inline constexpr OptionSpec kTreeMaxPeriod{"max_period", OptionType::kInteger, 2, 1024, false, "8",
                                       "a period (strides per map, at least 2)",
                                       "Longest period of a branch switched onto"};
inline constexpr OptionSpec kMaxDepth{"max_depth", OptionType::kInteger, 1, 32, false, "3",
                                      "a number of switches",
                                      "Most switches from the first branch to any branch"};
inline constexpr OptionSpec kSwitchAt{"switch_at", OptionType::kReal, -kInf, kInf, false, "0.0151",
                                      "the value of a period doubling or branch point",
                                      "Switch the first branch only at its bifurcation at this value"};

// optimize
inline constexpr OptionSpec kMaxEvals{"max_evals", OptionType::kInteger, 1, 100000, false, "200",
                                      "a number of evaluations", "Most objective evaluations"};
inline constexpr OptionSpec kMaxMultiplier{
    "max_multiplier", OptionType::kReal, 0, 1e6, true, "1.5", "a bound on the multipliers' modulus",
    "Bound on every Floquet multiplier's modulus (optimize, cobyla)"};
inline constexpr OptionSpec kStarts{"starts", OptionType::kInteger, 1, 10000, false, "1",
                                    "a number of starts",
                                    "Optimizations from the given start and random starts within "
                                    "the bounds; the best is kept"};
inline constexpr OptionSpec kSeed{"seed", OptionType::kInteger, 0, 2147483647, false, "1",
                                  "a seed", "Seed of the random starts"};

// animate
inline constexpr OptionSpec kAnimateStrides{"strides", OptionType::kInteger, 1, 10000, false, "4",
                                            "a number of strides", "Strides to animate"};
inline constexpr OptionSpec kFps{"fps", OptionType::kReal, 0, 1000, true, "30", "a frame rate",
                                 "Frames per model time unit"};

// sweep, basin, orbit_diagram (study jobs; hybridgait/scan)
inline constexpr OptionSpec kGridCount{"n", OptionType::kInteger, 1, 100000, false, "11",
                                       "a number of grid values", "Values on a grid axis"};
inline constexpr OptionSpec kBasinCount{"n", OptionType::kInteger, 2, 2000, false, "21",
                                        "a number of grid values", "Values on a basin axis"};
inline constexpr OptionSpec kGridEnd{"from", OptionType::kReal, -kInf, kInf, false, "0.01",
                                     "an end of the grid", "End of a grid axis"};
inline constexpr OptionSpec kGridPointLimit{"max_points", OptionType::kInteger, 1, 1e7, false,
                                            "10000", "a number of grid points",
                                            "Most points of the grid (a guard against typos)"};
inline constexpr OptionSpec kBasinMaxStrides{"max_strides", OptionType::kInteger, 1, 100000, false,
                                             "50", "a number of strides",
                                             "Strides before a perturbed walk counts as undecided"};
inline constexpr OptionSpec kScanTolerance{"tolerance", OptionType::kReal, 0, 1e-2, true, "1e-6",
                                           "a relative tolerance",
                                           "Two section states are the same within this"};
inline constexpr OptionSpec kMaxPeriod{"max_period", OptionType::kInteger, 1, 50000, false, "8",
                                       "a period", "Longest period looked for"};
inline constexpr OptionSpec kTransientStrides{"transient_strides", OptionType::kInteger, 0, 1e6,
                                              false, "200", "a number of strides",
                                              "Strides simulated and dropped at every value"};
inline constexpr OptionSpec kRecordedStrides{"recorded_strides", OptionType::kInteger, 1, 100000,
                                             false, "64", "a number of strides",
                                             "Strides recorded after the transient"};

// study
inline constexpr OptionSpec kThreads{"threads", OptionType::kInteger, 1, 1024, false, "2",
                                     "a number of threads",
                                     "Worker threads of the grid jobs (sweep, basin, orbit_diagram)"};

}  // namespace option
}  // namespace hybridgait
