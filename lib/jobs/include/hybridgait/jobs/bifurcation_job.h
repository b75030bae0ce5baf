// The bifurcations job (`hybridgait bifurcations`, the study's `bifurcation_diagram` job, the
// Python module's bifurcations()): the tree of gait branches of a model in one parameter
// (hybridgait/continuation/bifurcation_tree.h), as a job of the library (jobs.h's three steps),
// and its outputs: the tree JSON, one CSV of every branch's points with a branch column, and one
// SVG of all branches over the parameter.
#pragma once

#include <optional>
#include <string>

#include "hybridgait/continuation/bifurcation_tree.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

constexpr int kBifurcationsDefaultMaxPeriod = 8;
constexpr int kBifurcationsDefaultMaxDepth = 3;

struct BifurcationsJob {
  // The first branch: model, integrator, param, to, from, step, max_step, max_points (its out,
  // plot, save and resume must be empty: this job writes its own files).
  ContinueJob branch;
  std::optional<long> max_period;  // unset: kBifurcationsDefaultMaxPeriod
  std::optional<long> max_depth;   // unset: kBifurcationsDefaultMaxDepth
  std::optional<double> switch_at;  // switch the first branch only at this bifurcation
  std::string out;   // CSV of every branch; empty: none
  std::string plot;  // SVG; empty: none
  std::string plot_y;  // quantity on the plot's vertical axis (a state or output); empty: the first state
  std::string save;  // tree JSON; empty: none
};

struct ResolvedBifurcationsJob {
  ResolvedContinueJob branch;
  BifurcationTreeOptions tree;
  std::string out, plot_path, plot_y, save;
};
ResolvedBifurcationsJob ResolveBifurcationsJob(const BifurcationsJob& job,
                                               const ModelRegistry& models, bool check_paths = true);

struct BifurcationsJobResult {
  ResolvedBifurcationsJob job;
  bool started = false;         // the start cycle was found
  ContinuationResult start_failure;  // !started: why
  BifurcationTree tree;
};
BifurcationsJobResult RunBifurcationsJob(ResolvedBifurcationsJob job);
// The start was found, the first branch reached the end and every switch found its branch.
bool BifurcationsJobSucceeded(const BifurcationsJobResult& r);
// The JSON (README, `bifurcations`): {"model", "parameter", "from", "to", "max_period",
// "max_depth", "parameters", "unknowns", "outputs", "status", "message", "strides",
// "branches": [{"id", "parent", "period", "depth", "born_at": {"type", "value"} | null, "status",
// "message", "points": [...as in the continue document], "bifurcations": [{...as in the continue
// document, "criticality", "normal_form_coefficient", "side", "switched", "children", "agrees",
// "note"}], "counters"}]}.
Json BifurcationsJobToJson(const BifurcationsJobResult& r);
// CSV of every branch's points, header "branch,period," + the continue CSV's columns.
std::string BifurcationTreeToCsv(const BifurcationTree& tree);
// All branches over the parameter (stable solid, unstable dashed), a marker per bifurcation kind,
// the line of each branch from the bifurcation it was born at. `y`: a state or output name
// (empty: the first state). Throws UnknownName for an unknown y, InvalidArgument for a tree
// without points.
std::string BifurcationTreeToSvg(const BifurcationTree& tree, const std::string& y,
                                 const std::string& title, const std::string& x_unit);
// Writes the CSV, SVG and JSON the job names, all or nothing.
void WriteBifurcationsJobFiles(const BifurcationsJobResult& r);

}  // namespace hybridgait
