// The schema of a user-given numerical option: its key, type, accepted range, an example value
// and its meaning. Each layer declares its own options (`option::kRtol`, ...) beside its Options
// struct (sim/simulator_options.h, poincare/stride_map.h, cycles/cycle.h, continuation/
// continuation.h and bifurcation_tree.h, optimize/optimize.h, scan/parallel.h, sweep.h, basin.h and
// orbit_diagram.h, pictures/animation.h, jobs/jobs.h); one declaration is used by the command line
// (its parsing and --help text), the study reader (its type and range checks), the Python module
// and the library's IsValid where the library has the same limit. The default value of an option
// is the library's own (the member initialiser of SimulatorOptions, CycleOptions, ...), which the
// help text prints from there.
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

// The bounds the layers' declarations use.
namespace option {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kIntMax = static_cast<double>(std::numeric_limits<int>::max());
}  // namespace option
}  // namespace hybridgait
