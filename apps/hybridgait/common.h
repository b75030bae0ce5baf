// Shared pieces of the hybridgait subcommands: registration, exit codes, the options every
// numerical subcommand shares (--set, --init, --rtol, --atol, --t-max, --json), and output helpers.
//
// A subcommand parses its options, calls the library, and prints or writes the result; no numerics
// live in apps/. Errors are thrown (hybridgait::InvalidArgument / UnknownName for bad input) and
// mapped to exit codes in one place, RunCommandLine() in main.cc.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hybridgait/core/interrupt.h"
#include "hybridgait/core/model.h"
#include "hybridgait/core/name_table.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/text/json.h"

namespace hybridgait {
struct SimulatorOptions;
}

namespace hybridgait::cli {

// Exit status of the hybridgait command (README, "Command line").
enum ExitCode : int {
  kExitSuccess = 0,
  kExitInternalError = 1,  // a bug: an unexpected exception (never expected in normal use)
  kExitBadInput = 2,       // unknown model or name, malformed value or file, invalid option
  kExitNumerical = 3,      // a numerical outcome that is not a success (the walker fell, ...)
};

// How a subcommand's Run() is driven: from its own command line (the defaults: compute, then print
// the table or, with --json, the JSON document), or by the Python module, which takes the JSON
// document instead of printing it. (`hybridgait study` runs its jobs through the library's study
// runner, hybridgait/study/study_run.h, not through these Run()s.)
struct RunControl {
  bool check_only = false;   // check every input, then return kExitSuccess before computing
  bool check_paths = true;   // false: output paths are not checked
  Json* document = nullptr;  // if set: the --json document is stored here and nothing is printed
};

// The subcommands of the app and what each one runs once its options are parsed.
class CommandList {
 public:
  // Adds subcommand `name` to `parent`; `run` is called after a successful parse if this
  // subcommand was selected and returns the exit code. Options are added to the returned app.
  CLI::App* Add(CLI::App& parent, const std::string& name, const std::string& description,
                std::function<int(const RunControl&)> run);
  // The same for a subcommand run as `run(options, control)`: its Options are made here and kept
  // by the subcommand. Returns the app and the options, for the caller to add the flags to.
  template <typename Options>
  std::pair<CLI::App*, Options*> Add(CLI::App& parent, const std::string& name,
                                     const std::string& description,
                                     int (*run)(const Options&, const RunControl&)) {
    auto options = std::make_shared<Options>();
    CLI::App* app = Add(parent, name, description,
                        [options, run](const RunControl& c) { return run(*options, c); });
    return {app, options.get()};
  }
  // Runs the selected subcommand; kExitBadInput if none was selected.
  int RunSelected(const RunControl& control) const;

 private:
  struct Entry {
    CLI::App* app;
    std::function<int(const RunControl&)> run;
  };
  std::vector<Entry> entries_;
};

// Every option of the selected subcommand given with an empty value (--rtol '', --out=) is an
// error naming the option: an empty value never silently means the default. Throws
// InvalidArgument.
void RejectEmptyValues(const CLI::App& app);

// Adds spec.Flag() (e.g. --max-events) to `app`: its text is parsed and checked against `spec`
// while the command line is parsed (InvalidArgument naming the flag), and stored in `value`. The
// help is spec.HelpText() followed by `note` (e.g. "default 1"). An empty value is left for
// RejectEmptyValues to refuse.
CLI::Option* AddNumberOption(CLI::App* app, const OptionSpec& spec, std::optional<double>* value,
                             const std::string& note, const std::string& type_name = "X");
CLI::Option* AddNumberOption(CLI::App* app, const OptionSpec& spec, std::optional<long>* value,
                             const std::string& note, const std::string& type_name = "N");
// Adds `flag` (e.g. --vary), a comma-separated list of names, appended to *names (the flag may be
// repeated). An empty name in the list (--vary a,, --vary ,a, --vary a,) is refused while the
// line is parsed, InvalidArgument naming the flag and a list that would pass (`example` if no
// name is left); an empty value is left for RejectEmptyValues.
CLI::Option* AddNamesOption(CLI::App* app, const std::string& flag, std::vector<std::string>* names,
                            const std::string& help, const std::string& example);
// Adds `flag` (e.g. --method), one name of `table` (hybridgait/core/name_table.h) parsed into
// *value while the line is parsed; an unknown name is UnknownName "unknown WHAT 'X' for FLAG;
// known: ...". An empty value is left for RejectEmptyValues.
template <typename E>
CLI::Option* AddChoiceOption(CLI::App* app, const std::string& flag, std::optional<E>* value,
                             const NameTable<E>& table, const std::string& help,
                             const std::string& type_name = "NAME") {
  return app
      ->add_option_function<std::string>(
          flag,
          [flag, value, &table](const std::string& text) {
            if (!text.empty()) *value = table.Parse(text, flag);
          },
          help)
      ->type_name(type_name);
}
// The option schema's check of a typed value (hybridgait/jobs/model_inputs.h).
using hybridgait::OptionValue;

// --json: print one JSON document on stdout instead of the human table.
void AddJsonFlag(CLI::App* app, bool* json);
void PrintJson(const Json& document);

// A result shown as the command was asked: its document (`to_json()`) handed to control.document
// (the Python module's calls) or printed with --json, else the table `print_table()` prints.
template <typename ToJson, typename PrintTableFn>
void ShowResult(const RunControl& control, bool json, ToJson to_json, PrintTableFn print_table) {
  // A run cut short by SIGINT or SIGTERM shows nothing: a result it finished all the same (an
  // optimizer whose last evaluations found no gait because their strides were interrupted) is
  // not one.
  ThrowIfInterrupted("the result was shown");
  if (control.document != nullptr) {
    *control.document = to_json();
  } else if (json) {
    PrintJson(to_json());
  } else {
    print_table();
  }
}

// ---- Model and its values: MODEL, --set NAME=VALUE..., --init NAME=VALUE..., --raw-init ----
// The library's (hybridgait/jobs/model_inputs.h), with the app's built-in models.
using hybridgait::ModelInputOptions;
using hybridgait::ModelInputs;
// The model inputs' flags as every job declares them (cli_fields.cc), for a subcommand without a
// job of its own (animate).
void AddModelInputOptions(CLI::App* app, ModelInputOptions* options);
// hybridgait::ResolveModelInputs with the built-in models (models/builtin_models.h).
using hybridgait::ResolveModelInputs;
ModelInputs ResolveModelInputs(const ModelInputOptions& options);

// ---- Integrator options shared by every numerical subcommand: --rtol, --atol, --t-max ----
using hybridgait::IntegratorFlags;
using hybridgait::ResolveIntegratorFlags;
// Their flags as every job declares them (cli_fields.cc); a value's range is checked by
// ResolveIntegratorFlags.
void AddIntegratorFlags(CLI::App* app, IntegratorFlags* flags);

// ---- Output helpers for the human tables ----
// "%.10g" of a finite x; "non-finite" otherwise (a NaN is never printed as if it were a result).
std::string FormatNumber(double x);
// Left-aligned columns separated by two spaces, each row indented by `indent` spaces.
std::string FormatTable(const std::vector<std::vector<std::string>>& rows, int indent = 2);
// "theta = 0.2, dtheta = -0.2" for the entries of `layout`; "none" if it is empty.
std::string FormatNamedValues(const Layout& layout, const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace hybridgait::cli
