// Writing and reading continuation branches: CSV (one row per point) and the JSON document of the
// `hybridgait continue` contract (README.md, `continue`), which is also the resume format. The
// branch plot (SVG) is in hybridgait/pictures/branch_plot.h.
//
// Every Write* function writes atomically (WriteFileAtomically: temporary file in the same
// directory, fsync, rename), so a reader never sees a half-written file; they throw InvalidArgument
// or hybridgait::Error naming the path and the reason when the file cannot be written.
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hybridgait/continuation/continuation.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// A branch with what the `continue` JSON says about its provenance.
struct BranchDocument {
  std::string model;                        // model name ("" for a generic problem)
  std::map<std::string, double> parameters;  // values of the model's other parameters
  std::string status;                       // ToString(ContinuationStatus)
  std::string message;
  ContinuationCounters counters;
  Branch branch;
};

BranchDocument MakeBranchDocument(const ContinuationResult& result, const std::string& model = "",
                                  const std::map<std::string, double>& parameters = {});

// The `continue` JSON (README.md, `continue`):
// {"model", "parameter", "status", "message", "parameters": {...}, "unknowns": [names],
//  "outputs": [names], "parameter_weight", "points": [{"value", "state": {name: value},
//  "unknowns": {name: value}, "outputs": {name: value}, "stride_time", "speed",
//  "multipliers": [[re, im], ...], "max_abs_multiplier", "stable", "arclength", "step",
//  "tangent": [...], "residual", "iterations"}],
//  "bifurcations": [{"type", "value", "index", "located", "value_low", "value_high", "arclength",
//  "unknowns": {...}, "state": {...}, "outputs": {...}, "stride_time", "speed",
//  "multipliers": [...]}], "counters": {...}}
// "outputs" are the branch's output_names (a model's stride outputs); "stride_time" and "speed"
// repeat those two outputs as keys of their own, as in the find-cycle document.
// Undefined numbers (an output that is not defined, stable without multipliers) are null.
Json BranchToJsonDocument(const BranchDocument& doc);
// DumpJson(BranchToJsonDocument(doc)).
std::string BranchToJson(const BranchDocument& doc);
// Inverse of BranchToJson (fields beyond the contract are optional). Throws InvalidArgument naming
// the missing or malformed field. `source` names the input in messages (e.g. the file name).
BranchDocument BranchFromJson(const std::string& text, const std::string& source = "branch JSON");

// CSV, one row per point, header:
//   index,<parameter>,<state names...>,<output names...>,abs_mu_1..abs_mu_K,stable
// The outputs are the branch's output_names (a model's stride outputs: stride_time, step_length,
// speed, ...; none for a generic problem).
// K is the largest number of multipliers of any point; cells that are not defined are empty;
// stable is "true"/"false" (empty without multipliers). Numbers as FormatCsvNumber (%.17g).
std::string BranchToCsv(const Branch& branch);

void WriteBranchJson(const std::string& path, const BranchDocument& doc);
void WriteBranchCsv(const std::string& path, const Branch& branch);
// Reads a file written by WriteBranchJson; throws InvalidArgument if it cannot be read or parsed.
BranchDocument ReadBranchJson(const std::string& path);

}  // namespace hybridgait
