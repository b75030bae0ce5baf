// The options and Run() of the numerical subcommands, shared with `hybridgait study`, which fills
// the same Options from a study file's jobs and runs them through the same code, and with the
// Python module (python/), which fills them from keyword arguments.
//
// Numerical options are typed (unset: the library's default); the command line parses and
// range-checks them against the option schema (hybridgait/core/option_schema.h) as it reads them,
// the study reader does so from the TOML values, and Run() checks them against the same schema
// again, so a value is judged by one rule however it was given. Run() returns the exit code
// (kExitSuccess, kExitNumerical) and throws InvalidArgument / UnknownName on bad input, before
// any work is done.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "hybridgait/optimize/optimize.h"

namespace hybridgait::cli {

namespace cmd_simulate {
struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::optional<long> strides;  // unset: 1
  std::optional<long> max_events;
  std::string out;  // samples CSV
  std::optional<double> output_interval;
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
// The simulator options and the stride count that `o` asks for, every value checked (and, with
// check_paths, --out writable); throws InvalidArgument naming the flag and the fix.
SimulatorOptions ResolveOptions(const Options& o, bool check_paths, int* strides);
}  // namespace cmd_simulate

namespace cmd_find_cycle {
struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::vector<std::string> free;      // empty: the model's section().free
  std::vector<std::string> periodic;  // empty: the model's section().periodic
  std::string floquet = "fd";
  bool fixed_period = false;  // --fixed-period: the classical multiplier 1 along the flow
  std::optional<long> strides;
  std::optional<long> max_iterations;
  std::optional<double> residual_tolerance;
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_find_cycle

namespace cmd_continue {
struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::string param;
  std::optional<double> to;
  std::optional<double> from;
  std::optional<double> step;
  std::optional<double> max_step;
  std::optional<long> max_points;
  std::string out;   // branch CSV
  std::string plot;  // branch SVG
  std::string plot_y;
  std::string save;  // continue JSON
  std::string resume;
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_continue

namespace cmd_optimize {
struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::string objective = "COT";
  std::vector<std::string> vary;
  std::vector<ParameterBounds> bounds;  // --bounds NAME=LO:HI, parsed as the line is read
  std::string algorithm = "bobyqa";
  std::optional<long> max_evals;
  std::string floquet = "fd";
  bool quiet = false;  // no progress lines on stderr
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
// "sinalphaF_1=-0.2:0.4" -> {name, lo, hi}; throws InvalidArgument naming the fix on bad text.
ParameterBounds ParseBounds(const std::string& text);
}  // namespace cmd_optimize

// The study's summary document goes to control.document if set (the Python module's study()).
namespace cmd_study {
struct Options {
  std::string file;
  std::string out;
  bool json = false;
  std::optional<long> threads;  // grid jobs' worker threads; unset: all cores
  bool quiet = false;           // no progress lines on stderr
  bool resume = false;          // grid jobs continue from their checkpoints
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_study

}  // namespace hybridgait::cli
