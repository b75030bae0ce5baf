// What every job starts from: the model by name with its parameter and initial-state settings
// (the command line's MODEL, --set, --init, --raw-init; a study's [set] and [init]), the
// integrator settings (--rtol, --atol, --t-max, --method; a study's [integrator]) and the
// option schema's check of a typed value. Shared by the job layer (hybridgait/jobs/jobs.h), the
// study runner and the command line, so that a value is judged by one rule however it was given.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/model.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/registry.h"
#include "hybridgait/jobs/field_kinds.h"
#include "hybridgait/sim/simulator_options.h"

namespace hybridgait {

// ---- Model and its values: MODEL, --set NAME=VALUE..., --init NAME=VALUE... ----
struct ModelInputOptions {
  std::string model;
  std::vector<std::string> set;   // parameters, NAME=VALUE texts of --set
  std::vector<std::string> init;  // continuous or discrete states, NAME=VALUE texts of --init
  // The same as typed values (a study's [set] and [init], a job's start state), applied after
  // the texts.
  std::vector<std::pair<std::string, double>> set_values;
  std::vector<std::pair<std::string, double>> init_values;
  bool raw_init = false;  // do not complete the section's dependent coordinates
};

struct ModelInputs {
  std::unique_ptr<HybridModel> model;
  Eigen::VectorXd p;                     // default parameters with --set applied
  Eigen::VectorXd y0;                    // default (or given) initial continuous state
  Eigen::VectorXd z0;                    // default (or given) initial discrete state
  std::vector<std::string> initialized;  // names given by --init
};

// Creates the model from `models` and applies --set and --init. If --init names some continuous
// states but none of the section's dependent ones, and raw_init is not set, the dependent
// coordinates are recomputed from the others (HybridModel::CompleteSection), so that a walker
// starts on its Poincare section. Throws UnknownName / InvalidArgument (checked parameters
// included).
ModelInputs ResolveModelInputs(const ModelInputOptions& options, const ModelRegistry& models);

// The parameter values p of model m by name, as a branch document lists its fixed parameters.
std::map<std::string, double> NamedParameters(const HybridModel& m, const Eigen::VectorXd& p);

// ---- Where options were given, for messages ----
// A description's options by the option schema's key ("strides", "rtol"), each with the place it
// was given at: a study file's "FILE:LINE: jobs[K].strides". Empty (the command line, the Python
// module): messages name the flag (--strides). The ranges are the schema's either way; only the
// message names the option as the user wrote it.
// A value given on the command line keeps the text it was given as instead (the flag's parse
// checks only its type), so that the range is checked once, when the job is resolved, with the
// message naming the value as the user wrote it.
struct OptionPlaces {
  std::vector<std::pair<std::string, std::string>> places;  // (key, place)
  std::vector<std::pair<std::string, std::string>> texts;   // (key, text as given)
  void Set(const std::string& key, const std::string& place);  // in place of an earlier one
  const std::string* Find(const char* key) const;                // nullptr: not given there
  void SetText(const std::string& key, const std::string& text);  // in place of an earlier one
  const std::string* Text(const char* key) const;                   // nullptr: not given so
};

// An input error whose message already names its place in a study file ("FILE:LINE: PATH: ..."):
// callers that prefix messages with a job's place leave it as it is.
class PlacedInvalidArgument : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

// ---- Integrator settings shared by every numerical job: --rtol, --atol, --t-max, --method ----
struct IntegratorFlags {
  std::optional<double> rtol;  // unset: SimulatorOptions default
  std::optional<double> atol;
  std::optional<double> t_max;  // per stride [model time]
  std::optional<IntegratorMethod> method;  // unset: SimulatorOptions default
  OptionPlaces places;          // where rtol, atol, t_max were given (a study file); empty: flags
};
// `base` with the given flags applied; throws InvalidArgument naming the flag on a malformed or
// out-of-range value (SimulatorOptions::IsValid decides the range).
SimulatorOptions ResolveIntegratorFlags(const IntegratorFlags& flags, const SimulatorOptions& base);


// The fields of the model inputs and of the integrator settings (hybridgait/jobs/job_fields.h),
// declared once for every job.
template <typename M, typename V>
auto VisitFields(M& m, V&& v) -> field::IfJob<M, ModelInputOptions> {
  v(ModelField{field::Info("model", "Model name (see 'hybridgait models')", "", "",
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

// The value of a set option checked against its schema (a value typed by a study file or a
// caller did not pass the command line's parser); `fallback` if it is unset. Throws
// InvalidArgument naming the option's flag.
double OptionValue(const OptionSpec& spec, const std::optional<double>& value, double fallback);
long OptionValue(const OptionSpec& spec, const std::optional<long>& value, long fallback);
// Same; an option given at a place of `places` is named there (PlacedInvalidArgument "PLACE:
// RANGE, got X; write e.g. KEY = EXAMPLE"), any other by its flag, with the text it was given as
// if `places` has one (the command line's message, "invalid value 'TEXT' for FLAG: ...").
double OptionValue(const OptionSpec& spec, const std::optional<double>& value, double fallback,
                   const OptionPlaces& places);
long OptionValue(const OptionSpec& spec, const std::optional<long>& value, long fallback,
                 const OptionPlaces& places);

}  // namespace hybridgait
