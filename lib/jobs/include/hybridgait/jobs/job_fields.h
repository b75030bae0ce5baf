// One declaration per job field: the key (the study file's key, the Python keyword; the flag is
// "--" + key with '-' for '_'), the --help text, the default in words, an example value, where
// the field is offered (command line, study file, Python), and a reference to the member of the
// job description (jobs.h) it fills. The command line's flags (apps/hybridgait), the study
// reader's keys (lib/study) and the Python module's keywords are each one visitor over these
// declarations, so that adding an option to a job is: its Options field and OptionSpec in its
// layer's header, the job field and its line here, and its resolution in jobs.cc.
//
//   VisitFields(job, v) calls v once per field, in the order of the command's --help:
//     v(const NumberField&, std::optional<long>& or std::optional<double>&, OptionPlaces&)
//     v(const ChoiceField<E>&, std::optional<E>&)
//     v(const FlagField&, bool&)
//     v(const TextField&, std::string& or std::optional<std::string>&)
//     v(const NamesField&, std::vector<std::string>&)
//     v(const BoundsField&, std::vector<ParameterBounds>&)          (optimize)
//     v(const NearField&, std::string& near, const std::string& with)  (curve)
//     v(const GroupField&, ModelInputOptions&)   the model inputs, declared once below
//     v(const GroupField&, IntegratorFlags&)     the integrator settings, declared once below
//   and VisitFields(ModelInputOptions&, v), VisitFields(IntegratorFlags&, v) visit the groups'
//   own fields (a visitor that wants them recurses; the study reader reads them as the job's
//   [set], [init] and [integrator] tables instead):
//     v(const ModelField&, std::string&)   MODEL, the positional model name
//     v(const AssignmentsField&, std::vector<std::string>& texts,
//       std::vector<std::pair<std::string, double>>& values)   --set, --init
// The job may be const (a visitor that reads a description): the members are then const too.
//
// Values are not range-checked by a visitor: a visitor parses the type (a number, an integer, a
// known name) and records where a number was given (OptionPlaces: a study file's FILE:LINE, or
// the text a flag was given with), and ResolveXJob checks every range once, naming that place.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hybridgait/core/name_table.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/jobs/bifurcation_job.h"
#include "hybridgait/jobs/curve_job.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads

namespace hybridgait {

// Where a field is offered (a bit set).
enum FieldUse : unsigned {
  kCliField = 1u,     // a flag of the subcommand
  kStudyField = 2u,   // a key of the study file's [[jobs]] table of that kind
  kPythonField = 4u,  // a keyword argument of the Python call
  kEveryField = kCliField | kStudyField | kPythonField,
  // Output paths: the study runner names a job's files itself.
  kCliAndPython = kCliField | kPythonField,
};

// What every field declares.
struct FieldInfo {
  const char* key = "";          // "max_iterations"; the flag is Flag()
  std::string help;              // the complete --help text
  std::string default_text;      // the default in words ("5", "fd"); empty: none (required, the
                                 // model's own, or nothing written)
  const char* type_name = "";    // the value's name in --help ("N", "X", "NAME", "FILE.csv")
  const char* example = "";      // a valid value as a study file writes it, without quotes
  unsigned use = kEveryField;
  // A study job without this key is refused with this message (nullptr: the key is optional).
  const char* required = nullptr;
  bool cli_required = false;     // the flag must be given on the command line
  const char* cli_needs = nullptr;  // the flag is accepted only with this other flag ("out")

  bool On(FieldUse where) const { return (use & where) != 0; }
  // "--max-iterations"
  std::string Flag() const {
    std::string flag = std::string("--") + key;
    for (char& ch : flag) {
      if (ch == '_') ch = '-';
    }
    return flag;
  }
};

// A number (std::optional<long> for an integer spec, std::optional<double> for a real one); its
// key, example and range are the spec's.
struct NumberField {
  FieldInfo info;
  const OptionSpec& spec;
};
// One name of an enum's name table.
template <typename E>
struct ChoiceField {
  FieldInfo info;
  const NameTable<E>& table;
};
// A boolean; on the command line a flag without a value.
struct FlagField {
  FieldInfo info;
};
// A text: a name (a parameter, a plot quantity) or a path.
struct TextField {
  FieldInfo info;
  // The study refuses an empty string ("must not be empty; write e.g. KEY = "EXAMPLE" or leave it
  // out for the default").
  bool nonempty = false;
};
// A list of names: comma-separated on the command line (the flag repeatable), an array of
// strings in a study file, each name once.
struct NamesField {
  FieldInfo info;
  const char* what = "state";        // what a name is, in messages ("state", "parameter")
  const char* cli_example = "";      // a list that would pass, as the flag takes it ("a,b")
  const char* study_example = "";    // the same as a study array's inside ("\"a\", \"b\"")
};
// Bounds of varied parameters: NAME=LO:HI (repeatable) on the command line, a table of
// NAME = [LO, HI] in a study file.
struct BoundsField {
  FieldInfo info;
};
// The curve's start: NAME2=VALUE on the command line, a number (the value of `with`) in a study.
struct NearField {
  FieldInfo info;
};
// A group of fields declared once for every job (the model inputs, the integrator settings).
struct GroupField {
  const char* name;  // "model", "integrator"
};
// MODEL: the positional model name.
struct ModelField {
  FieldInfo info;
};
// --set / --init: NAME=VALUE texts (repeatable) or typed (name, value) pairs.
struct AssignmentsField {
  FieldInfo info;
};

namespace field {

// "%.10g", as the command line prints numbers in its help.
inline std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

// A number field: the spec's help and range, then "(note)" if there is a note.
inline NumberField Num(const OptionSpec& spec, std::string default_text, std::string note,
                       const char* type_name, unsigned use = kEveryField) {
  FieldInfo info;
  info.key = spec.key;
  info.help = note.empty() ? spec.HelpText() : spec.HelpText() + " (" + note + ")";
  info.default_text = std::move(default_text);
  info.type_name = type_name;
  info.example = spec.example;
  info.use = use;
  return NumberField{std::move(info), spec};
}
// The usual note: "default X".
inline NumberField Num(const OptionSpec& spec, const std::string& default_text,
                       const char* type_name) {
  return Num(spec, default_text, "default " + default_text, type_name);
}

inline FieldInfo Info(const char* key, std::string help, std::string default_text,
                      const char* type_name, const char* example, unsigned use = kEveryField) {
  FieldInfo info;
  info.key = key;
  info.help = std::move(help);
  info.default_text = std::move(default_text);
  info.type_name = type_name;
  info.example = example;
  info.use = use;
  return info;
}

inline FieldInfo Required(FieldInfo info, const char* message) {
  info.required = message;
  return info;
}

template <typename J, typename T>
using IfJob = std::enable_if_t<std::is_same_v<std::remove_const_t<J>, T>>;

}  // namespace field

// ------------------------------------------------------------------------------ model inputs

template <typename M, typename V>
auto VisitFields(M& m, V&& v) -> field::IfJob<M, ModelInputOptions> {
  v(ModelField{field::Info("model", "Model name (see 'hybridgait models')", "", "MODEL",
                           "simplest_walker")},
    m.model);
  v(AssignmentsField{field::Info("set", "Set a parameter, NAME=VALUE (repeatable)", "",
                                 "NAME=VALUE", "slope=0.01")},
    m.set, m.set_values);
  v(AssignmentsField{field::Info("init",
                                 "Set an initial continuous or discrete state, NAME=VALUE "
                                 "(repeatable)",
                                 "", "NAME=VALUE", "theta=0.2")},
    m.init, m.init_values);
  v(FlagField{field::Info("raw_init",
                          "Use the --init state as given; do not recompute the Poincare "
                          "section's dependent coordinates",
                          "false", "", "true")},
    m.raw_init);
}

template <typename I, typename V>
auto VisitFields(I& f, V&& v) -> field::IfJob<I, IntegratorFlags> {
  const SimulatorOptions defaults;
  v(field::Num(option::kRtol, field::Number(defaults.rtol), "X"), f.rtol, f.places);
  v(field::Num(option::kAtol, field::Number(defaults.atol), "X"), f.atol, f.places);
  v(field::Num(option::kTMax, field::Number(defaults.t_max), "X"), f.t_max, f.places);
  v(ChoiceField<IntegratorMethod>{
        field::Info("method",
                    "Integrator: adams (CVODE Adams, default), bdf (CVODE BDF) or dopri5 "
                    "(Dormand-Prince 5(4), fastest for cheap models)",
                    kIntegratorMethods.Name(defaults.method), "NAME", "adams"),
        kIntegratorMethods},
    f.method);
}

// ---------------------------------------------------------------------------------- simulate

template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, SimulateJob> {
  v(GroupField{"model"}, job.model);
  v(field::Num(option::kSimulateStrides, "1", "N"), job.strides, job.places);
  v(GroupField{"integrator"}, job.integrator);
  v(field::Num(option::kMaxEvents, "",
               "default " + std::to_string(SimulatorOptions{}.max_events) + " or " +
                   std::to_string(kSimulateEventsPerStride) + " per stride, whichever is more",
               "N"),
    job.max_events, job.places);
  v(TextField{field::Info("out", "Write time samples as CSV (t, states, discrete states)", "",
                          "FILE.csv", "samples.csv", kCliAndPython)},
    job.out);
  NumberField interval = field::Num(option::kOutputInterval,
                                    field::Number(kSimulateDefaultOutputInterval),
                                    "default " + field::Number(kSimulateDefaultOutputInterval) +
                                        "; at most " + field::Number(kSimulateMaxOutputRows) +
                                        " rows in all",
                                    "DT");
  interval.info.cli_needs = "out";
  v(interval, job.output_interval, job.places);
}

// -------------------------------------------------------------------------------- find_cycle

template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, FindCycleJob> {
  const CycleOptions defaults;
  v(GroupField{"model"}, job.model);
  v(NamesField{field::Info("free",
                           "Continuous states the search varies, comma-separated (default: the "
                           "model's section)",
                           "", "NAMES", "theta"),
               "state", "theta,theta_dot", "\"theta\", \"dtheta\""},
    job.free);
  v(NamesField{field::Info("periodic",
                           "Continuous states that must be periodic, comma-separated (default: "
                           "the model's section)",
                           "", "NAMES", "theta"),
               "state", "theta,theta_dot", "\"theta\", \"dtheta\""},
    job.periodic);
  v(ChoiceField<FloquetChoice>{
        field::Info("floquet",
                    "Floquet multipliers by central differences (fd, default), exactly from "
                    "sensitivities and saltation matrices (exact), or not at all (none)",
                    "fd", "METHOD", "fd"),
        kFloquetChoices},
    job.floquet);
  v(FlagField{field::Info("fixed_period",
                          "Where the section keeps the flow direction (e.g. every state free), "
                          "report the fixed-period monodromy's multiplier 1 along the flow "
                          "instead of the stride map's 0",
                          "false", "", "true")},
    job.fixed_period);
  v(field::Num(option::kCycleStrides, std::to_string(defaults.stride_map.strides), "N"),
    job.strides, job.places);
  v(ChoiceField<Shooting>{
        field::Info("shooting",
                    "Periodicity as one residual over the whole stride map (single, default) or "
                    "the strides cut into segments, each start an unknown, continuity at every "
                    "junction (multiple)",
                    kShootings.Name(defaults.shooting), "SHOOTING", "single"),
        kShootings},
    job.shooting);
  v(field::Num(option::kSegments, "", "default one per stride", "N"), job.segments, job.places);
  v(field::Num(option::kMaxIterations, std::to_string(defaults.max_iterations), "N"),
    job.max_iterations, job.places);
  v(field::Num(option::kResidualTolerance, field::Number(defaults.residual_tolerance), "X"),
    job.residual_tolerance, job.places);
  v(GroupField{"integrator"}, job.integrator);
}

// ---------------------------------------------------------------------------------- continue

namespace field {
inline constexpr const char* kContinueNeedsParam =
    "a continue job needs param; add e.g. param = \"slope\"";
inline constexpr const char* kContinueNeedsTo =
    "a continue job needs to; add the end value, e.g. to = 0.02";
}  // namespace field

template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, ContinueJob> {
  const ContinuationOptions defaults;
  v(GroupField{"model"}, job.model);
  v(TextField{field::Required(
        field::Info("param", "Continued parameter (e.g. slope)", "", "NAME", "slope"),
        field::kContinueNeedsParam)},
    job.param);
  NumberField to = field::Num(option::kTo, "", "required", "VALUE");
  to.info.required = field::kContinueNeedsTo;
  v(to, job.to, job.places);
  v(field::Num(option::kFrom, "",
               "default: the parameter's default or --set value; the cycle there is reached by "
               "continuation from it",
               "VALUE"),
    job.from, job.places);
  v(field::Num(option::kStep, field::Number(defaults.initial_step), "H"), job.step, job.places);
  v(field::Num(option::kMaxStep, field::Number(kContinueDefaultMaxStep), "H"), job.max_step,
    job.places);
  v(field::Num(option::kMaxPoints, std::to_string(defaults.max_points), "N"), job.max_points,
    job.places);
  v(GroupField{"integrator"}, job.integrator);
  v(TextField{field::Info("out", "Write the branch as CSV, one row per point", "", "FILE.csv",
                          "branch.csv", kCliAndPython)},
    job.out);
  v(TextField{field::Info("plot", "Write an SVG plot of the branch and its multipliers", "",
                          "FILE.svg", "branch.svg", kCliAndPython)},
    job.plot);
  v(TextField{field::Info("plot_y",
                          "Quantity on the plot's vertical axis: a stride output (stride_time, "
                          "the default; speed, ...) or a state",
                          "stride_time", "NAME", "stride_time"),
              true},
    job.plot_y);
  v(TextField{field::Info("save", "Write the continue JSON (the --resume format) to a file", "",
                          "FILE.json", "branch.json", kCliAndPython)},
    job.save);
  v(TextField{field::Info("resume",
                          "Go on from the last two points of a branch saved by --save or --json",
                          "", "FILE.json", "branch.json", kCliAndPython)},
    job.resume);
}

// ------------------------------------------------------------------------------ bifurcations

// The tree's fields and its first branch's (job.branch: a continue job's without its files).
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, BifurcationsJob> {
  const ContinuationOptions defaults;
  auto& branch = job.branch;
  v(GroupField{"model"}, branch.model);
  v(TextField{field::Required(
        field::Info("param", "Continued parameter (e.g. slope)", "", "NAME", "slope"),
        field::kContinueNeedsParam)},
    branch.param);
  NumberField to = field::Num(option::kTo, "", "required", "VALUE");
  to.info.required = field::kContinueNeedsTo;
  v(to, branch.to, branch.places);
  v(field::Num(option::kFrom, "", "default: the parameter's default or --set value", "VALUE"),
    branch.from, branch.places);
  v(field::Num(option::kTreeMaxPeriod, std::to_string(kBifurcationsDefaultMaxPeriod), "N"),
    job.max_period, branch.places);
  v(field::Num(option::kMaxDepth, std::to_string(kBifurcationsDefaultMaxDepth), "N"),
    job.max_depth, branch.places);
  v(field::Num(option::kSwitchAt, "", "default: every one", "VALUE"), job.switch_at,
    branch.places);
  v(field::Num(option::kStep, field::Number(defaults.initial_step), "H"), branch.step,
    branch.places);
  v(field::Num(option::kMaxStep, field::Number(kContinueDefaultMaxStep), "H"), branch.max_step,
    branch.places);
  v(field::Num(option::kMaxPoints, std::to_string(defaults.max_points),
               "per branch, default " + std::to_string(defaults.max_points), "N"),
    branch.max_points, branch.places);
  v(GroupField{"integrator"}, branch.integrator);
  v(TextField{field::Info("out", "Write every branch's points as one CSV with a branch column",
                          "", "FILE.csv", "tree.csv", kCliAndPython)},
    job.out);
  v(TextField{field::Info("plot", "Write an SVG of all branches over the parameter", "",
                          "FILE.svg", "tree.svg", kCliAndPython)},
    job.plot);
  v(TextField{field::Info("plot_y",
                          "Quantity on the plot's vertical axis: a state (the first, default) or "
                          "a stride output",
                          "", "NAME", "stride_time"),
              true},
    job.plot_y);
  v(TextField{field::Info("save", "Write the tree JSON to a file", "", "FILE.json", "tree.json",
                          kCliAndPython)},
    job.save);
}

// ------------------------------------------------------------------------------------- curve

template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, CurveJob> {
  v(GroupField{"model"}, job.model);
  v(ChoiceField<BifurcationType>{
        field::Required(field::Info("type", "fold, period_doubling or neimark_sacker", "",
                                    "TYPE", "period_doubling"),
                        "a bifurcation_curve job needs type; add e.g. type = "
                        "\"period_doubling\""),
        kCurveTypes},
    job.type);
  v(TextField{field::Required(
        field::Info("param", "The parameter the curve is followed in (e.g. mh)", "", "NAME",
                    "mh"),
        "a bifurcation_curve job needs param; add e.g. param = \"mh\"")},
    job.param);
  NumberField to = field::Num(option::kTo, "", "required", "VALUE");
  to.info.required = "a bifurcation_curve job needs to; add e.g. to = 11.0";
  v(to, job.to, job.places);
  v(TextField{field::Required(
        field::Info("with",
                    "The second parameter, free along the curve; the bifurcation is first "
                    "located on the branch in it (e.g. slope)",
                    "", "NAME2", "slope"),
        "a bifurcation_curve job needs with; add e.g. with = \"slope\"")},
    job.with);
  v(NearField{field::Info("near",
                          "Start from the bifurcation on the branch in NAME2 nearest VALUE "
                          "(default: nearest NAME2's start value)",
                          "", "NAME2=VALUE", "0.0766")},
    job.near, job.with);
  v(field::Num(option::kStep, "0.01", "H"), job.step, job.places);
  v(field::Num(option::kMaxStep, "0.1", "H"), job.max_step, job.places);
  v(field::Num(option::kMaxPoints, "200", "N"), job.max_points, job.places);
  v(GroupField{"integrator"}, job.integrator);
  v(TextField{field::Info("out", "Write the curve as CSV, one row per point", "", "FILE.csv",
                          "curve.csv", kCliAndPython)},
    job.out);
  v(TextField{field::Info("plot", "Write an SVG of the curve in the parameter plane", "",
                          "FILE.svg", "curve.svg", kCliAndPython)},
    job.plot);
}

// ---------------------------------------------------------------------------------- optimize

template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, OptimizeJob> {
  const OptimizeOptions defaults;
  v(GroupField{"model"}, job.model);
  v(TextField{field::Info("objective",
                          "Stride output to minimize (default " + defaults.objective +
                              "; see 'hybridgait models MODEL'), or max_abs_multiplier (the "
                              "largest Floquet multiplier modulus; derivative-free algorithms)",
                          defaults.objective, "NAME", "COT"),
              true},
    job.objective);
  FieldInfo vary = field::Required(
      field::Info("vary", "Parameters to vary, comma-separated", "", "NAMES", "sinalphaF_1"),
      "an optimize job needs vary; add e.g. vary = [\"sinalphaF_1\"]");
  vary.cli_required = true;
  v(NamesField{std::move(vary), "parameter", "sinalphaF_1,cosalphaF_1", "\"sinalphaF_1\""},
    job.vary);
  v(BoundsField{field::Info("bounds",
                            "Bounds of a varied parameter, NAME=LO:HI (repeatable; default: its "
                            "range within value +- max(|value|, 0.1))",
                            "", "NAME=LO:HI", "sinalphaF_1=-0.2:0.4")},
    job.bounds);
  v(ChoiceField<OptimizeAlgorithm>{
        field::Info("algorithm",
                    "bobyqa (default), cobyla, neldermead, sbplx: derivative-free, inner "
                    "periodic solve; mma, ccsaq: exact gradients along the cycles (inner); "
                    "slsqp, auglag: exact gradients, periodicity as equality constraints",
                    kOptimizeAlgorithms.Name(defaults.algorithm), "NAME", "bobyqa"),
        kOptimizeAlgorithms},
    job.algorithm);
  v(ChoiceField<PeriodicityFormulation>{
        field::Info("periodicity",
                    "inner (the cycle found at every evaluation) or constraints (slsqp, auglag); "
                    "default: constraints for slsqp and auglag, else inner",
                    "", "inner|constraints", "inner"),
        kPeriodicityFormulations},
    job.periodicity);
  v(field::Num(option::kStarts, "1", "N"), job.starts, job.places);
  v(field::Num(option::kSeed, "1", "N"), job.seed, job.places);
  v(field::Num(option::kThreads, "", "of the starts; default: all cores", "N", kCliAndPython),
    job.threads, job.places);
  v(field::Num(option::kMaxMultiplier, "",
               "through the smooth bound ||M^64||_F^(1/64) of the exact monodromy matrix", "R"),
    job.max_multiplier, job.places);
  v(FlagField{field::Info("check_gradients",
                          "Only compare the exact gradients with central differences at the "
                          "start and report the worst entry (gradient algorithms)",
                          "false", "", "true")},
    job.check_gradients);
  v(field::Num(option::kMaxEvals, std::to_string(defaults.max_evaluations), "N"), job.max_evals,
    job.places);
  v(ChoiceField<FloquetChoice>{
        field::Info("floquet", "Floquet multipliers of the final gait: fd (default), exact or none",
                    "fd", "METHOD", "fd"),
        kFloquetChoices},
    job.floquet);
  v(GroupField{"integrator"}, job.integrator);
}

}  // namespace hybridgait
