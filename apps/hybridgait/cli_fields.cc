#include "cli_fields.h"

#include "commands.h"  // cmd_optimize::ParseBounds

namespace hybridgait::cli {

void CliFields::Finish(const FieldInfo& f, CLI::Option* option) {
  if (f.type_name[0] != '\0') option->type_name(f.type_name);
  if (f.cli_required) option->required();
  if (f.cli_needs != nullptr) {
    for (const auto& [key, other] : added_) {
      if (key == f.cli_needs) option->needs(other);
    }
  }
  added_.emplace_back(f.key, option);
}

void CliFields::operator()(const FlagField& f, bool& value) {
  if (f.info.On(kCliField)) Finish(f.info, app_->add_flag(f.info.Flag(), value, f.info.help));
}

void CliFields::operator()(const TextField& f, std::string& value) {
  if (f.info.On(kCliField)) Finish(f.info, app_->add_option(f.info.Flag(), value, f.info.help));
}

void CliFields::operator()(const TextField& f, std::optional<std::string>& value) {
  if (!f.info.On(kCliField)) return;
  Finish(f.info, app_->add_option_function<std::string>(
                     f.info.Flag(),
                     [&value](const std::string& text) {
                       if (!text.empty()) value = text;  // empty: RejectEmptyValues
                     },
                     f.info.help));
}

void CliFields::operator()(const NamesField& f, std::vector<std::string>& names) {
  if (!f.info.On(kCliField)) return;
  Finish(f.info, AddNamesOption(app_, f.info.Flag(), &names, f.info.help, f.cli_example));
}

void CliFields::operator()(const BoundsField& f, std::vector<ParameterBounds>& bounds) {
  if (!f.info.On(kCliField)) return;
  Finish(f.info, app_->add_option_function<std::vector<std::string>>(
                         f.info.Flag(),
                         [&bounds](const std::vector<std::string>& texts) {
                           for (const std::string& t : texts) {
                             // empty: RejectEmptyValues
                             if (!t.empty()) bounds.push_back(cmd_optimize::ParseBounds(t));
                           }
                         },
                         f.info.help)
                     ->allow_extra_args(false));
}

// NAME2=VALUE, parsed as --set's assignments are; that NAME2 is --with's is checked when the job
// is resolved.
void CliFields::operator()(const NearField& f, std::optional<CurveNear>& near,
                           const std::string&) {
  if (!f.info.On(kCliField)) return;
  Finish(f.info, app_->add_option_function<std::string>(
                     f.info.Flag(),
                     [&near](const std::string& text) {
                       if (text.empty()) return;  // RejectEmptyValues
                       const Assignment a = ParseAssignment(text, "--near");
                       near = CurveNear{a.name, a.value};
                     },
                     f.info.help));
}

void CliFields::operator()(const ModelField& f, std::string& model) {
  if (f.info.On(kCliField)) Finish(f.info, app_->add_option("MODEL", model, f.info.help)->required());
}

void CliFields::operator()(const AssignmentsField& f, std::vector<std::string>& texts,
                           std::vector<std::pair<std::string, double>>&) {
  if (!f.info.On(kCliField)) return;
  // allow_extra_args(false): each --set takes exactly one NAME=VALUE, so that a positional
  // argument after it is not swallowed.
  Finish(f.info, app_->add_option(f.info.Flag(), texts, f.info.help)->allow_extra_args(false));
}

void AddModelInputOptions(CLI::App* app, ModelInputOptions* options) {
  VisitFields(*options, CliFields(app));
}

void AddIntegratorFlags(CLI::App* app, IntegratorFlags* flags) {
  VisitFields(*flags, CliFields(app));
}

}  // namespace hybridgait::cli
