#include "hybridgait/study/study_report.h"

#include <cmath>
#include <cstdio>
#include <variant>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/jobs/bifurcation_job.h"
#include "hybridgait/jobs/curve_job.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/jobs/optimal_gaits_job.h"
#include "hybridgait/modelfile/model_file.h"
#include "hybridgait/pictures/animation.h"
#include "hybridgait/sim/simulator.h"
#include "hybridgait/pictures/report.h"
#include "hybridgait/results/scan_output.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {
namespace {

// As the command line's tables print numbers (%.10g; never a NaN as if it were a number).
std::string FormatNumber(double x) {
  if (!std::isfinite(x)) return "non-finite";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

constexpr int kAnimationStrides = 3;
constexpr double kAnimationFps = 25;

// A result's number as its document holds it: empty where the document has null (not finite).
std::string Number(double x) { return std::isfinite(x) ? FormatNumber(x) : ""; }
// A count, as the document's integer reads back.
std::string Count(long n) { return FormatNumber(static_cast<double>(n)); }
std::string YesNo(bool b) { return b ? "yes" : "no"; }

// An SVG file's markup without its XML prolog, for inlining.
std::string InlineSvg(const std::string& svg) {
  const size_t start = svg.find("<svg");
  return start == std::string::npos ? std::string() : svg.substr(start);
}

void AddNumber(ReportJob* job, const std::string& label, const std::string& value) {
  if (!value.empty()) job->numbers.emplace_back(label, value);
}

void AddFigure(ReportJob* job, const std::string& caption, const std::string& svg) {
  if (!svg.empty()) job->figures.push_back({caption, InlineSvg(svg)});
}

// Whether v has the layout's size and every value is finite (the document names every one).
bool Complete(const Eigen::VectorXd& v, const Layout& layout) {
  return v.size() == layout.size() && v.allFinite();
}

// The animated SVG of a found cycle; empty (and why in the log) if there is no drawing or the
// cycle is not complete.
std::string CycleAnimation(const HybridModel& model, const CycleResult& c,
                           const SimulatorOptions& simulator, const ModelRegistry& models) {
  const ModelDrawing* drawing = models.Drawing(model.name());
  if (drawing == nullptr) drawing = modelfile::FileModelDrawing(model);  // a [drawing] section
  if (drawing == nullptr || !Complete(c.state, model.continuous_states()) ||
      !Complete(c.discrete_state, model.discrete_states()) ||
      !Complete(c.parameters, model.parameters())) {
    Logger().info("study report: no animation of the {} cycle", model.name());
    return "";
  }
  AnimationOptions view;
  view.fps = kAnimationFps;
  view.width = 480;
  view.height = 270;
  try {
    SimulationResult r;
    return SceneToInlineSvg(SimulateScene(model, *drawing, c.state, c.discrete_state, c.parameters,
                                          kAnimationStrides, simulator, view, &r));
  } catch (const Error& e) {  // a drawing that cannot be made costs the picture, not the report
    Logger().warn("study report: no animation of the {} cycle: {}", model.name(), e.what());
    return "";
  }
}

void AddBifurcations(ReportJob* job, const std::string& prefix,
                     const std::vector<Bifurcation>& bifurcations) {
  for (const Bifurcation& b : bifurcations) {
    AddNumber(job, prefix + ToString(b.type) + " at", Number(b.parameter));
  }
}

// The job's key numbers and pictures from its typed result, one function per kind of result.
struct JobContent {
  ReportJob* job;
  const StudyJob& spec;
  const HybridModel& model;
  const SimulatorOptions& simulator;
  const ModelRegistry& models;

  void operator()(const std::monostate&) const {}  // skipped: nothing ran
  void operator()(const SimulateJobResult& r) const {
    AddNumber(job, "strides", Count(r.simulation.strides));
    AddNumber(job, "t_final", Number(r.simulation.t_final));
  }
  void operator()(const FindCycleJobResult& r) const {
    const CycleResult& c = r.cycle;
    AddNumber(job, "stride time", Number(c.stride_time));
    if (c.speed) AddNumber(job, "speed", Number(*c.speed));
    if (c.floquet_computed) {
      AddNumber(job, "max |mu|", Number(c.floquet.max_abs));
      AddNumber(job, "stable", YesNo(c.floquet.ok() && c.floquet.stable));
    }
    if (job->status == "ok") {
      job->figures.push_back({"The limit cycle of " + job->name + ", " +
                                  std::to_string(kAnimationStrides) +
                                  " strides at real time (animated SVG)",
                              CycleAnimation(*r.job.in.model, c, simulator, models)});
    }
  }
  void operator()(const OptimizeJobResult& r) const {
    const OptimizeResult& o = r.optimize;
    AddNumber(job, o.objective + " at the start", Number(o.start_objective));
    AddNumber(job, o.objective + " optimized", Number(o.final_objective));
    AddNumber(job, "evaluations", Count(o.evaluations));
  }
  void operator()(const OptimalGaitsJobResult& r) const {
    const OptimalGaitsResult& g = r.gaits;
    AddFigure(job, "Optimal gaits " + job->name + ": the least " +
                       r.job.optimize.options.objective + " at each value of " + g.param +
                       (g.param == kAlongMaxMultiplier ? " (solid: against the bound; dashed: "
                                                         "against the achieved largest modulus)"
                                                       : ""),
              OptimalGaitsJobPlot(r));
    AddNumber(job, "values", Count(static_cast<long>(g.points.size())));
    AddNumber(job, "optimized", Count(g.succeeded()));
  }
  void operator()(const ContinueJobResult& r) const {
    AddFigure(job, "Branch of " + job->name + ": the gait along the parameter "
                   "(stable solid, unstable dashed) and its largest multiplier",
              ContinueJobPlot(r));
    const Branch& b = r.document.branch;
    AddNumber(job, "points", std::to_string(b.points.size()));
    AddBifurcations(job, "", b.bifurcations);
  }
  void operator()(const BifurcationsJobResult& r) const {
    AddFigure(job, "Bifurcation diagram " + job->name + ": every branch (stable solid, unstable "
                   "dashed) with its bifurcations",
              BifurcationsJobPlot(r));
    AddNumber(job, "branches", std::to_string(r.tree.branches.size()));
    for (const TreeBranch& b : r.tree.branches) {
      AddBifurcations(job, "P" + Count(b.period) + " ", b.result.branch.bifurcations);
    }
  }
  void operator()(const CurveJobResult& r) const {
    const BifurcationCurveResult& c = r.curve;
    AddFigure(job, "Bifurcation curve " + job->name + " in the parameter plane (solid where the "
                   "gait's other multipliers are inside the unit circle), its start on the "
                   "one-parameter branch and its codimension-two points",
              CurveJobPlot(r));
    AddNumber(job, "points", std::to_string(c.points.size()));
    AddNumber(job, "start " + c.second, Number(c.start.parameter));
    for (const CodimTwoPoint& p : c.codim2) {
      AddNumber(job, p.type + " at " + c.parameter, Number(p.parameter));
    }
  }
  void operator()(const GridJobResult& r) const {
    const std::string caption =
        spec.kind == StudyJobKind::kSweep
            ? "Sweep " + job->name + ": the largest multiplier modulus over the grid"
        : spec.kind == StudyJobKind::kBasin
            ? "Basin of attraction " + job->name + " of the cycle (circle)"
            : "Orbit diagram " + job->name + ": the section states after the transient";
    AddFigure(job, caption, GridJobPlot(spec, model, r));
    if (spec.kind == StudyJobKind::kSweep) {
      const SweepTally tally = TallySweep(r.sweep);
      AddNumber(job, "points", Count(static_cast<long>(r.sweep.points.size())));
      AddNumber(job, "converged", Count(tally.converged));
      AddNumber(job, "stable", Count(tally.stable));
    } else if (spec.kind == StudyJobKind::kBasin) {
      AddNumber(job, "return fraction", Number(ReturnFraction(r.basin)));
    }
  }
};

}  // namespace

void WriteStudyReport(const Study& study, const std::string& dir, const StudyOutcome& outcome,
                      const SimulatorOptions& simulator, const ModelRegistry& models) {
  Require(outcome.records.size() == study.jobs.size() && outcome.results.size() == study.jobs.size(),
          "WriteStudyReport: the outcome has " + std::to_string(outcome.results.size()) +
              " results for " + std::to_string(study.jobs.size()) + " jobs; give RunStudy's "
              "outcome of this study");
  const auto model = models.Create(study.model);
  Report report;
  report.title = "Study " + study.name;
  report.description = study.description;
  report.status = ToString(outcome.status);
  report.settings.emplace_back("study file", study.file);
  report.settings.emplace_back("model", study.model + ": " + model->description());
  for (const auto& [name, value] : study.set) {
    report.settings.emplace_back("set " + name, FormatNumber(value));
  }
  for (const auto& [name, value] : study.init) {
    report.settings.emplace_back("init " + name, FormatNumber(value));
  }
  report.settings.emplace_back("integrator",
                               std::string(ToString(simulator.method)) + ", rtol " +
                                   FormatNumber(simulator.rtol) + ", atol " +
                                   FormatNumber(simulator.atol) + ", t_max " +
                                   FormatNumber(simulator.t_max));
  for (size_t k = 0; k < study.jobs.size(); ++k) {
    const StudyJob& spec = study.jobs[k];
    const StudyJobRecord& record = outcome.records[k];
    ReportJob job;
    job.name = spec.name;
    job.kind = ToString(spec.kind);
    job.status = ToString(record.status);
    job.result_status = record.result_status;
    job.message = record.message;
    for (const auto& [kind, file] : record.files) job.files.push_back(file);
    std::visit(JobContent{&job, spec, *model, simulator, models}, outcome.results[k]);
    report.jobs.push_back(std::move(job));
  }
  WriteFileAtomically(dir + "/index.html", ReportHtml(report));
}

}  // namespace hybridgait
