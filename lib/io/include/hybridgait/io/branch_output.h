// Writing and reading continuation branches: CSV (one row per point), the JSON document of the
// `hybridgait continue` contract (README.md, `continue`), which is also the resume format, and an SVG plot.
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
#include "hybridgait/io/json.h"
#include "hybridgait/io/plot.h"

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

struct BranchPlotOptions {
  // Quantity on the vertical axis of the top panel: an output of the branch (Branch::output_names:
  // stride_time, speed, ...) or a state name. Empty: stride_time if every point has one, else the
  // first state.
  std::string y;
  std::string title;  // empty: "<y> along the <parameter> branch"
  std::string x_unit;  // unit of the parameter, shown as "slope [rad]"; empty: none shown
  std::string y_unit;  // unit of y
  int width = 360;    // [px] (plot::Style::kWidth: a paper column)
  int height = 340;   // [px], both panels

  bool IsValid(std::string* why) const;
};

// Two panels over the parameter: the branch (stable parts solid, unstable dashed, parts without
// stability information grey) with the bifurcations marked (fold: square, period doubling:
// triangle, Neimark-Sacker: diamond) and labelled with their parameter value; below, the largest
// multiplier modulus with the line |mu| = 1; in the shared plot style (hybridgait/io/plot.h).
// Throws UnknownName if options.y names no quantity, InvalidArgument on an empty branch or invalid
// options.
std::string BranchToSvg(const Branch& branch, const BranchPlotOptions& options = {});

// The marker of a bifurcation of `type` centred at (px, py) [px] (fold: square, period doubling:
// triangle, Neimark-Sacker: diamond, branch point: circle), and its short label (LP, PD, NS, BP),
// shared by the branch plot and the bifurcation diagram.
void BifurcationMarker(std::ostringstream& os, BifurcationType type, double px, double py);
const char* BifurcationShortName(BifurcationType type);
// Line segments through (xs[k], ys[k]) in the panel, each entry with its style: a segment takes
// the style of its ends, split at its middle where they differ; an entry that is a bifurcation
// (is_bif) takes the style of its other end, so that the style changes exactly there.
void DrawStyled(std::ostringstream& os, const plot::Panel& panel, const std::vector<double>& xs,
                const std::vector<double>& ys, const std::vector<plot::Line>& styles,
                const std::vector<bool>& is_bif);

void WriteBranchJson(const std::string& path, const BranchDocument& doc);
void WriteBranchCsv(const std::string& path, const Branch& branch);
void WriteBranchSvg(const std::string& path, const Branch& branch,
                    const BranchPlotOptions& options = {});
// Reads a file written by WriteBranchJson; throws InvalidArgument if it cannot be read or parsed.
BranchDocument ReadBranchJson(const std::string& path);

}  // namespace hybridgait
