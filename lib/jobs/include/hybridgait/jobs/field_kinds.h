// The kinds of a job field's declaration (FieldInfo and NumberField, ChoiceField, ...) that
// VisitFields gives a visitor; hybridgait/jobs/job_fields.h describes the scheme. Each job's
// declaration, VisitFields(job, v), stands beside the job's struct (model_inputs.h, jobs.h,
// curve_job.h, bifurcation_job.h), so that a job field and its declaration are written together.
#pragma once

#include <cstdio>
#include <string>
#include <type_traits>
#include <utility>

#include "hybridgait/core/name_table.h"
#include "hybridgait/core/option_schema.h"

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
// The curve's start (CurveNear: a parameter's name and a value): NAME2=VALUE on the command line,
// a number (the value of `with`) in a study and in Python.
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

}  // namespace hybridgait
