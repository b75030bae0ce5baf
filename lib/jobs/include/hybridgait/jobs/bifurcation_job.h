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

// Its fields (hybridgait/jobs/job_fields.h).
// The tree's fields and its first branch's (job.branch: a continue job's without its files).
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, BifurcationsJob> {
  auto& branch = job.branch;
  v(GroupField{"model"}, branch.model);
  field::BranchTexts texts = ContinueBranchTexts();
  texts.max_points_note = "per branch, default " + texts.max_points_default;
  field::VisitBranchFields(
      v, texts, branch.param, branch.to, branch.step, branch.max_step, branch.max_points,
      branch.places, [&] {
        v(field::Num(option::kFrom, "", "default: the parameter's default or --set value", "VALUE"),
          branch.from, branch.places);
        v(field::Num(option::kTreeMaxPeriod, std::to_string(kBifurcationsDefaultMaxPeriod), "N"),
          job.max_period, branch.places);
        v(field::Num(option::kMaxDepth, std::to_string(kBifurcationsDefaultMaxDepth), "N"),
          job.max_depth, branch.places);
        v(field::Num(option::kSwitchAt, "", "default: every one", "VALUE"), job.switch_at,
          branch.places);
      });
  v(GroupField{"integrator"}, branch.integrator);
  v(TextField{field::Info("out", "Write every branch's points as one CSV with a branch column",
                          "", "FILE.csv", "tree.csv", kCliAndPython)},
    job.out);
  v(TextField{field::Info("plot", "Write an SVG of all branches over the parameter", "",
                          "FILE.svg", "tree.svg", kCliAndPython)},
    job.plot);
  v(TextField{field::Info("plot_y",
                          "Quantity on the plot's vertical axis: a state (the first, default) or "
                          "a stride output",
                          "", "NAME", "stride_time"),
              true},
    job.plot_y);
  v(TextField{field::Info("save", "Write the tree JSON to a file", "", "FILE.json", "tree.json",
                          kCliAndPython)},
    job.save);
}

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
// The diagram (SVG) the job's plot path gets; empty if it names none or the first branch has no
// points.
std::string BifurcationsJobPlot(const BifurcationsJobResult& r);
// Writes the CSV, SVG and JSON the job names, all or nothing.
void WriteBifurcationsJobFiles(const BifurcationsJobResult& r);

}  // namespace hybridgait
