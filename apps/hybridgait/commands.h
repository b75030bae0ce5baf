// The options and Run() of the numerical subcommands, shared with `hybridgait study`, which fills
// the same Options from a study file's jobs and runs them through the same code, and with the
// Python module (python/), which fills them from keyword arguments.
//
// Every option is kept as the text given on the command line (empty: the default), so that one
// parser checks it however it was given. Run() returns the exit code (kExitSuccess, kExitNumerical)
// and throws InvalidArgument / UnknownName on bad input, before any work is done.
#pragma once

#include <string>
#include <vector>

#include "common.h"

namespace hybridgait::cli {

namespace cmd_simulate {
struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::string strides = "1";
  std::string max_events;
  std::string out;  // samples CSV
  std::string output_interval;
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_simulate

namespace cmd_find_cycle {
struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::vector<std::string> free;      // empty: the model's section().free
  std::vector<std::string> periodic;  // empty: the model's section().periodic
  std::string floquet = "fd";
  bool fixed_period = false;  // --fixed-period: the classical multiplier 1 along the flow
  std::string strides;
  std::string max_iterations;
  std::string residual_tolerance;
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_find_cycle

namespace cmd_continue {
struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::string param;
  std::string to;
  std::string from;
  std::string step;
  std::string max_step;
  std::string max_points;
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
  std::vector<std::string> bounds;
  std::string algorithm = "bobyqa";
  std::string max_evals;
  std::string floquet = "fd";
  bool quiet = false;
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_optimize

// The study's summary document goes to control.document if set (the Python module's study()).
namespace cmd_study {
struct Options {
  std::string file;
  std::string out;
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_study

}  // namespace hybridgait::cli
