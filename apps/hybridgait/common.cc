#include "common.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/text/assignments.h"

namespace hybridgait::cli {

CLI::App* CommandList::Add(CLI::App& parent, const std::string& name,
                           const std::string& description,
                           std::function<int(const RunControl&)> run) {
  CLI::App* app = parent.add_subcommand(name, description);
  entries_.push_back({app, std::move(run)});
  return app;
}

int CommandList::RunSelected(const RunControl& control) const {
  for (const Entry& e : entries_) {
    if (e.app->parsed()) return e.run(control);
  }
  throw InvalidArgument("no subcommand given; run 'hybridgait --help' to list them");
}

void RejectEmptyValues(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const CLI::Option* opt : sub->get_options()) {
      if (opt->get_type_size_max() == 0) continue;  // a flag such as --json
      for (const std::string& value : opt->results()) {
        if (!value.empty()) continue;
        throw InvalidArgument("empty value for " + opt->get_name() +
                              "; give a value or leave the option out to use its default");
      }
    }
    RejectEmptyValues(*sub);
  }
}

namespace {

std::string NumberHelp(const OptionSpec& spec, const std::string& note) {
  return note.empty() ? spec.HelpText() : spec.HelpText() + " (" + note + ")";
}

}  // namespace

CLI::Option* AddNamesOption(CLI::App* app, const std::string& flag, std::vector<std::string>* names,
                            const std::string& help, const std::string& example) {
  return app
      ->add_option_function<std::vector<std::string>>(
          flag,
          [flag, names, example](const std::vector<std::string>& texts) {
            for (const std::string& text : texts) {
              if (text.empty()) continue;  // RejectEmptyValues
              std::vector<std::string> parts;
              bool empty_name = false;
              for (size_t begin = 0;;) {
                const size_t comma = text.find(',', begin);
                const std::string part = text.substr(begin, comma - begin);
                empty_name |= part.empty();
                if (!part.empty()) parts.push_back(part);
                if (comma == std::string::npos) break;
                begin = comma + 1;
              }
              if (empty_name) {
                throw InvalidArgument(flag + " '" + text + "' has an empty name; give " +
                                      "comma-separated names, e.g. " + flag + " " +
                                      (parts.empty() ? example : JoinNames(parts, ",")));
              }
              names->insert(names->end(), parts.begin(), parts.end());
            }
          },
          help)
      ->allow_extra_args(false)
      ->type_name("NAMES");
}

CLI::Option* AddNumberOption(CLI::App* app, const OptionSpec& spec, std::optional<double>* value,
                             const std::string& note, const std::string& type_name) {
  return app
      ->add_option_function<std::string>(
          spec.Flag(),
          [spec, value](const std::string& text) {
            if (!text.empty()) *value = ParseOption(spec, text);  // empty: RejectEmptyValues
          },
          NumberHelp(spec, note))
      ->type_name(type_name);
}

CLI::Option* AddNumberOption(CLI::App* app, const OptionSpec& spec, std::optional<long>* value,
                             const std::string& note, const std::string& type_name) {
  return app
      ->add_option_function<std::string>(
          spec.Flag(),
          [spec, value](const std::string& text) {
            if (!text.empty()) *value = static_cast<long>(ParseOption(spec, text));
          },
          NumberHelp(spec, note))
      ->type_name(type_name);
}

void AddJsonFlag(CLI::App* app, bool* json) {
  app->add_flag("--json", *json, "Print one JSON document on stdout instead of the table");
}

void PrintJson(const Json& document) {
  std::cout << DumpJson(document);
  std::cout.flush();
}

ModelInputs ResolveModelInputs(const ModelInputOptions& options) {
  return hybridgait::ResolveModelInputs(options, Models());
}

std::string FormatNumber(double x) {
  if (!std::isfinite(x)) return "non-finite";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

std::string FormatTable(const std::vector<std::vector<std::string>>& rows, int indent) {
  std::vector<size_t> widths;
  for (const auto& row : rows) {
    if (row.size() > widths.size()) widths.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line(static_cast<size_t>(indent), ' ');
    for (size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(widths[c] - row[c].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string FormatNamedValues(const Layout& layout, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (layout.empty()) return "none";
  std::string out;
  for (int i = 0; i < layout.size() && i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += layout[i].name + " = " + FormatNumber(v[i]);
  }
  return out;
}

}  // namespace hybridgait::cli
