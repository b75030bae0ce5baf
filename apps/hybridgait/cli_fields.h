// The command line's side of the job fields (hybridgait/jobs/job_fields.h): a visitor that adds
// one CLI11 option per field offered on the command line, in declaration order, so that a
// subcommand registers its job's flags with one call, AddJobOptions(app, &job).
//
// A number's flag parses its text as the spec's type only (a number, an integer) and keeps the
// text in the job's OptionPlaces; its range is checked once, when the job is resolved
// (hybridgait::OptionValue), with the message naming the value as it was typed.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common.h"
#include "hybridgait/jobs/job_fields.h"
#include "hybridgait/text/assignments.h"

namespace hybridgait::cli {

class CliFields {
 public:
  explicit CliFields(CLI::App* app) : app_(app) {}

  template <typename T>
  void operator()(const NumberField& f, std::optional<T>& value, OptionPlaces& places) {
    if (!f.info.On(kCliField)) return;
    const OptionSpec& spec = f.spec;
    Finish(f.info, app_->add_option_function<std::string>(
                       f.info.Flag(),
                       [&spec, &value, &places](const std::string& text) {
                         if (text.empty()) return;  // RejectEmptyValues
                         value = static_cast<T>(ParseOptionType(spec, text));
                         places.SetText(spec.key, text);
                       },
                       f.info.help));
  }
  template <typename E>
  void operator()(const ChoiceField<E>& f, std::optional<E>& value) {
    if (!f.info.On(kCliField)) return;
    Finish(f.info, AddChoiceOption(app_, f.info.Flag(), &value, f.table, f.info.help,
                                   f.info.type_name));
  }
  void operator()(const FlagField& f, bool& value);
  void operator()(const TextField& f, std::string& value);
  void operator()(const TextField& f, std::optional<std::string>& value);
  void operator()(const NamesField& f, std::vector<std::string>& names);
  void operator()(const BoundsField& f, std::vector<ParameterBounds>& bounds);
  void operator()(const NearField& f, std::optional<CurveNear>& near, const std::string& with);
  void operator()(const ModelField& f, std::string& model);
  void operator()(const AssignmentsField& f, std::vector<std::string>& texts,
                  std::vector<std::pair<std::string, double>>& values);
  void operator()(const GroupField&, ModelInputOptions& model) { VisitFields(model, *this); }
  void operator()(const GroupField&, IntegratorFlags& integrator) {
    VisitFields(integrator, *this);
  }

 private:
  // The field's type name, required() and needs() on the option; remembers it by key.
  void Finish(const FieldInfo& f, CLI::Option* option);

  CLI::App* app_;
  std::vector<std::pair<std::string, CLI::Option*>> added_;  // (key, option)
};

// Adds the command-line flags of `job`'s fields to `app`; `job` must outlive the parse.
template <typename Job>
void AddJobOptions(CLI::App* app, Job* job) {
  VisitFields(*job, CliFields(app));
}

// A job's subcommand, run as `run(options, control)`: the flags of the job's fields, then --json,
// on the Options (the job and how its result is shown) that `run` takes.
template <typename Job, typename Options>
void AddJobCommand(CLI::App& parent, CommandList& commands, const std::string& name,
                   const std::string& description, int (*run)(const Options&, const RunControl&)) {
  const auto [app, options] = commands.Add(parent, name, description, run);
  AddJobOptions<Job>(app, options);
  AddJsonFlag(app, &options->json);
}

}  // namespace hybridgait::cli
