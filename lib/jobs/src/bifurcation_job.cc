// The bifurcations job: resolve (the first branch as a continue job, the tree's limits), run (the
// start cycle, then the tree over limit-cycle problems of every period), the JSON and the files.
#include "hybridgait/jobs/bifurcation_job.h"

#include <cmath>
#include <memory>
#include <utility>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/text/atomic_file.h"
#include "hybridgait/results/branch_output.h"

namespace hybridgait {

ResolvedBifurcationsJob ResolveBifurcationsJob(const BifurcationsJob& o, const ModelRegistry& models,
                                               bool check_paths) {
  Require(o.branch.out.empty() && o.branch.plot.empty() && o.branch.save.empty() &&
              o.branch.resume.empty(),
          "bifurcations: the first branch's out, plot, save and resume are not options of this "
          "job; give --out, --plot and --save of the tree");
  ResolvedBifurcationsJob r;
  const long max_period = OptionValue(option::kTreeMaxPeriod, o.max_period,
                                      static_cast<long>(kBifurcationsDefaultMaxPeriod),
                                      o.branch.places);
  const long max_depth = OptionValue(option::kMaxDepth, o.max_depth,
                                     static_cast<long>(kBifurcationsDefaultMaxDepth),
                                     o.branch.places);
  if (o.switch_at) OptionValue(option::kSwitchAt, o.switch_at, 0.0, o.branch.places);
  // The continue job checks plot_y against the model's states and outputs.
  ContinueJob first = o.branch;
  first.plot_y = o.plot_y;
  r.branch = ResolveContinueJob(first, models, false);
  if (check_paths) CheckOutputPaths({{"--out", o.out}, {"--plot", o.plot}, {"--save", o.save}});
  BifurcationTreeOptions& t = r.tree;
  t.continuation = r.branch.continuation;
  t.max_period = static_cast<int>(max_period);
  t.max_depth = static_cast<int>(max_depth);
  t.switch_at = o.switch_at;
  std::string why;
  Require(t.IsValid(&why), why);
  r.out = o.out;
  r.plot_path = o.plot;
  r.plot_y = o.plot_y;
  r.save = o.save;
  return r;
}

BifurcationsJobResult RunBifurcationsJob(ResolvedBifurcationsJob job) {
  BifurcationsJobResult r;
  Eigen::VectorXd x0;
  double lambda0 = 0;
  r.started = FindContinueStart(job.branch, &x0, &lambda0, &r.start_failure);
  if (r.started) {
    const ResolvedContinueJob& b = job.branch;
    const HybridModel& m = *b.in.model;
    const PeriodicProblemFactory make = [&b, &m](int period) -> std::unique_ptr<ContinuationProblem> {
      LimitCycleProblemOptions o = b.problem_options;
      o.stride_map.strides = period;
      return std::make_unique<LimitCycleProblem>(m, o, b.in.p, b.in.y0, b.in.z0);
    };
    r.tree = ContinueBifurcationTree(make, x0, lambda0, job.tree);
    Logger().debug("bifurcations {}: {}", m.name(), r.tree.message);
  }
  r.job = std::move(job);
  return r;
}

bool BifurcationsJobSucceeded(const BifurcationsJobResult& r) { return r.started && r.tree.ok; }

Json BifurcationsJobToJson(const BifurcationsJobResult& r) {
  const ResolvedContinueJob& b = r.job.branch;
  const HybridModel& m = *b.in.model;
  const std::map<std::string, double> parameters =
      NamedParameters(m, b.problem->Parameters(b.base));
  Json j;
  j["model"] = m.name();
  j["parameter"] = b.param;
  j["from"] = JsonNumber(b.from);
  j["to"] = JsonNumber(b.continuation.target);
  j["max_period"] = r.job.tree.max_period;
  j["max_depth"] = r.job.tree.max_depth;
  j["parameters"] = parameters;
  j["unknowns"] = b.problem->UnknownNames();
  j["outputs"] = b.problem->OutputNames();
  j["status"] = BifurcationsJobSucceeded(r) ? "ok" : (r.started ? "incomplete" : "no_start_point");
  j["message"] = r.started ? r.tree.message : r.start_failure.message;
  j["strides"] = r.tree.problem_work;
  Json branches = Json::array();
  for (const TreeBranch& tb : r.tree.branches) {
    const Json doc = BranchToJsonDocument(MakeBranchDocument(tb.result, m.name(), parameters));
    Json e;
    e["id"] = tb.id;
    e["parent"] = tb.parent < 0 ? Json(nullptr) : Json(tb.parent);
    e["period"] = tb.period;
    e["depth"] = tb.depth;
    if (tb.born_type) {
      e["born_at"] = {{"type", ToString(*tb.born_type)}, {"value", JsonNumber(tb.born_at)},
                      {"index", tb.born_index}};
    } else {
      e["born_at"] = nullptr;
    }
    e["status"] = doc["status"];
    e["message"] = doc["message"];
    e["points"] = doc["points"];
    Json bifs = doc["bifurcations"];
    for (size_t i = 0; i < bifs.size() && i < tb.bifurcations.size(); ++i) {
      const TreeBifurcation& info = tb.bifurcations[i];
      Json& f = bifs[i];
      f["criticality"] = ToString(info.criticality);
      const bool has_nf = info.normal_form.ok && (f["type"] == "period_doubling" || f["type"] == "fold");
      f["normal_form_coefficient"] = has_nf ? JsonNumber(info.normal_form.coefficient) : Json(nullptr);
      f["side"] = has_nf && info.normal_form.side != 0 ? Json(info.normal_form.side) : Json(nullptr);
      f["switched"] = info.switched;
      f["switched_side"] = info.switched_side != 0 ? Json(info.switched_side) : Json(nullptr);
      f["children"] = info.children;
      f["agrees"] = info.agrees ? Json(*info.agrees) : Json(nullptr);
      f["note"] = info.note;
    }
    e["bifurcations"] = bifs;
    e["counters"] = doc["counters"];
    branches.push_back(std::move(e));
  }
  j["branches"] = std::move(branches);
  return j;
}

namespace {

bool AnyPoints(const BifurcationsJobResult& r) {
  return !r.tree.branches.empty() && !r.tree.branches[0].result.branch.points.empty();
}

}  // namespace

std::string BifurcationsJobPlot(const BifurcationsJobResult& r) {
  if (!AnyPoints(r) || r.job.plot_path.empty()) return "";
  const ResolvedContinueJob& b = r.job.branch;
  const HybridModel& m = *b.in.model;
  std::string x_unit;
  if (const auto k = m.parameters().Find(b.param)) x_unit = m.parameters()[*k].unit;
  return BifurcationTreeToSvg(r.tree, r.job.plot_y, m.name() + ": bifurcation diagram in " + b.param,
                              x_unit);
}

void WriteBifurcationsJobFiles(const BifurcationsJobResult& r) {
  std::vector<OutputFile> outputs;
  if (AnyPoints(r)) {
    if (!r.job.out.empty()) outputs.push_back({r.job.out, BifurcationTreeToCsv(r.tree)});
    if (!r.job.plot_path.empty()) outputs.push_back({r.job.plot_path, BifurcationsJobPlot(r)});
  }
  if (!r.job.save.empty()) outputs.push_back({r.job.save, DumpJson(BifurcationsJobToJson(r))});
  WriteFilesAtomically(outputs);
}

}  // namespace hybridgait
