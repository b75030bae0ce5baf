// The options and Run() of the numerical subcommands, also run by the Python module (python/),
// which fills the same Options from keyword arguments.
//
// Each subcommand's Options is the library's job description (hybridgait/jobs/jobs.h) plus how the
// result is shown (--json, --quiet); Run() resolves the job (every value checked against the
// option schema, hybridgait/core/option_schema.h, and the model), runs it, writes its files and
// prints the table or the JSON document. `hybridgait study` runs the same jobs through the
// library's study runner (hybridgait/study/study_run.h). Run() returns the exit code (kExitSuccess,
// kExitNumerical) and throws InvalidArgument / UnknownName on bad input, before any work is done.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "hybridgait/jobs/bifurcation_job.h"
#include "hybridgait/jobs/curve_job.h"
#include "hybridgait/jobs/jobs.h"

namespace hybridgait::cli {

namespace cmd_simulate {
// The library's job description (hybridgait/jobs/jobs.h) and how it is printed.
struct Options : SimulateJob {
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
// The simulator options and the stride count that `o` asks for, every value checked (and, with
// check_paths, --out writable); throws InvalidArgument naming the flag and the fix.
SimulatorOptions ResolveOptions(const Options& o, bool check_paths, int* strides);
}  // namespace cmd_simulate

namespace cmd_find_cycle {
struct Options : FindCycleJob {
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_find_cycle

namespace cmd_continue {
struct Options : ContinueJob {
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_continue

namespace cmd_curve {
struct Options : CurveJob {
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_curve

namespace cmd_bifurcations {
struct Options : BifurcationsJob {
  bool json = false;
};
int Run(const Options& o, const RunControl& control = {});
}  // namespace cmd_bifurcations

namespace cmd_optimize {
struct Options : OptimizeJob {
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
