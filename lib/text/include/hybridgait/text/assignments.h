// Strict parsing of numbers and of NAME=VALUE assignments (command-line --set / --init, study
// files).
//
// Parsing is strict: the whole text must be one finite decimal number ("0.02", "-1e-3", "+5"); a
// trailing character ("0.02x"), whitespace, an empty text, "nan", "inf" and numbers out of the
// range of double are errors. Every error is an InvalidArgument (UnknownName for names) whose
// message names the flag, the bad text and the fix, on one line.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "hybridgait/core/layout.h"
#include "hybridgait/core/option_schema.h"

namespace hybridgait {

// The finite number in `text`. `what` names it in messages ("--rtol", "--set slope"); `example` is
// a valid value to suggest. Throws InvalidArgument "invalid value 'abc' for --rtol: not a number;
// give a finite decimal number such as 1e-10".
double ParseFiniteNumber(std::string_view text, std::string_view what,
                         std::string_view example = "0.02");

// The integer in `text`, which must lie in [min, max]. Throws InvalidArgument naming `what`, the
// text and the valid range ("invalid value '-1' for --strides: must be at least 1").
long ParseInteger(std::string_view text, std::string_view what, long min, long max);

// The value of option `spec` in `text`, parsed as its type and checked against its range
// (ParseInteger / ParseFiniteNumber, then CheckOption). `what` names it in messages (default: its
// flag). Throws InvalidArgument.
double ParseOption(const OptionSpec& spec, std::string_view text, const std::string& what = "");
// The same parse without the range check: an integer (any long) for an integer spec, a finite
// number for a real one, with ParseOption's messages (the spec's range named as the fix). For the
// command line, whose values are range-checked once, when their job is resolved.
double ParseOptionType(const OptionSpec& spec, std::string_view text,
                       const std::string& what = "");

struct Assignment {
  std::string name;
  double value = 0;
  std::string text;  // as the user wrote it, for messages; empty: NAME=VALUE formatted
};

// "slope=0.02" -> {"slope", 0.02}. `flag` names the source in messages ("--set"). Throws
// InvalidArgument if there is no '=', the name is empty or the value is not a finite number.
Assignment ParseAssignment(std::string_view text, std::string_view flag);

// One layout and the values it names (values->size() must equal layout->size()).
struct AssignmentTarget {
  const Layout* layout = nullptr;
  Eigen::VectorXd* values = nullptr;
};

// Parses every "NAME=VALUE" of `texts` and writes VALUE into the first target whose layout has
// NAME. `flag` ("--init") and `owner` ("model simplest_walker") name the source in messages.
// Throws UnknownName listing every known name of the targets if NAME is in none of them, and
// InvalidArgument on a malformed assignment or a name given twice. On a throw, no value is changed.
// Returns the names assigned, in order.
std::vector<std::string> ApplyAssignments(const std::vector<std::string>& texts,
                                          std::string_view flag, std::string_view owner,
                                          const std::vector<AssignmentTarget>& targets);
// The same for assignments already parsed (e.g. from a study file's typed values); a typed value
// (empty text) that is not finite is refused as ParseFiniteNumber refuses it.
std::vector<std::string> ApplyParsedAssignments(const std::vector<Assignment>& assignments,
                                                std::string_view flag, std::string_view owner,
                                                const std::vector<AssignmentTarget>& targets);

}  // namespace hybridgait
