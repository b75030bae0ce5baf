#include "hybridgait/jobs/curve_job.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"
#include "hybridgait/pictures/curve_plot.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "hybridgait/results/curve_output.h"
#include "hybridgait/text/assignments.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {

namespace {

// The continuation's arclength step in the scaled unknowns (x, p2 / scale) is the same default as
// `continue` takes across a parameter; the continued parameter is weighed by its own scale.
constexpr double kCurveDefaultMaxStep = 0.1;

}  // namespace

ResolvedCurveJob ResolveCurveJob(const CurveJob& o, const ModelRegistry& models,
                                 bool check_paths) {
  Require(o.type.has_value(), "--type is required; give fold, period_doubling or neimark_sacker");
  Require(!o.param.empty(), "--param is required; name the parameter the curve is followed in");
  Require(o.to.has_value(), "--to is required; give the value of --param where the curve ends");
  Require(!o.with.empty(),
          "--with is required; name the second parameter, free along the curve (e.g. --with slope)");
  ResolvedCurveJob r;
  r.options.type = *o.type;
  r.in = ResolveModelInputs(o.model, models);
  const HybridModel& m = *r.in.model;
  const int i1 = m.parameters().IndexOf(o.param, "model " + m.name());
  const int i2 = m.parameters().IndexOf(o.with, "model " + m.name());
  Require(i1 != i2, "--with names the continued parameter '" + o.param +
                        "' again; name a second, different parameter");
  r.options.parameter = o.param;
  r.options.second = o.with;
  r.options.stride_map.simulator = ResolveIntegratorFlags(o.integrator, SimulatorOptions{});
  if (o.near) {
    Require(o.near->name == o.with, "--near names '" + o.near->name +
                                        "'; it takes the second parameter: --near " + o.with +
                                        "=VALUE");
    // A non-finite value (from Python) is refused as the flag's text would be.
    if (!std::isfinite(o.near->value)) {
      ParseFiniteNumber(NumberForMessage(o.near->value), "--near " + o.with);
    }
    r.search.near = o.near->value;
  }
  ContinuationOptions& c = r.continuation;
  c.target = OptionValue(option::kTo, o.to, 0, o.places);
  const Variable& v1 = m.parameters()[i1];
  std::string why;
  Require(v1.InBounds(c.target, &why), "--to: " + why + "; give a value inside the parameter's range");
  Require(c.target != r.in.p(i1), "--to " + o.param + " = " + NumberForMessage(c.target, 10) +
                                      " is the start value; give another --to (or --set " +
                                      o.param + "=START)");
  c.max_step = kCurveDefaultMaxStep;
  if (o.max_step) {
    c.max_step = OptionValue(option::kMaxStep, o.max_step, kCurveDefaultMaxStep, o.places);
    c.initial_step = std::min(c.initial_step, c.max_step);
    c.min_step = std::min(c.min_step, c.max_step);
  }
  if (o.step) {
    const double h = OptionValue(option::kStep, o.step, 0, o.places);
    c.initial_step = h;
    c.max_step = std::max(c.max_step, h);
    c.min_step = std::min(c.min_step, h);
  }
  c.max_points = static_cast<int>(OptionValue(option::kMaxPoints, o.max_points, c.max_points, o.places));
  c.residual_tolerance = 10 * r.options.stride_map.simulator.rtol;
  c.parameter_weight = 1 / ParameterScale(v1, r.in.p(i1));
  Require(c.IsValid(&why), why);
  Require(r.options.IsValid(&why), why);
  if (check_paths) CheckOutputPaths({{"--out", o.out}, {"--plot", o.plot}});
  r.out = o.out;
  r.plot = o.plot;
  r.x_unit = v1.unit;
  r.y_unit = m.parameters()[i2].unit;
  // The stride map's names (free and periodic states) checked now, not when the run starts.
  BifurcationCurveProblem check(m, r.options, r.in.p, r.in.y0, r.in.z0);
  return r;
}

CurveJobResult RunCurveJob(ResolvedCurveJob job) {
  const ModelInputs& in = job.in;
  BifurcationCurveResult curve = ContinueBifurcationCurve(*in.model, job.options, in.p, in.y0, in.z0,
                                                          job.continuation, job.search);
  return {std::move(job), std::move(curve)};
}

bool CurveJobSucceeded(const CurveJobResult& r) {
  return r.curve.status == ContinuationStatus::kReachedEnd;
}

std::string CurveJobPlot(const CurveJobResult& r) {
  if (r.curve.points.empty() || r.job.plot.empty()) return "";
  const std::string title = r.job.in.model->name() + ": " + ToString(r.curve.type) +
                            " curve in (" + r.curve.parameter + ", " + r.curve.second + ")";
  return CurveToSvg(r.curve, r.job.x_unit, r.job.y_unit, title);
}

void WriteCurveJobFiles(const CurveJobResult& r) {
  std::vector<OutputFile> outputs;
  if (!r.curve.points.empty()) {
    if (!r.job.out.empty()) outputs.push_back({r.job.out, CurveToCsv(r.curve)});
    if (!r.job.plot.empty()) outputs.push_back({r.job.plot, CurveJobPlot(r)});
  }
  WriteFilesAtomically(outputs);
}

Json CurveJobToJson(const CurveJobResult& r) {
  return CurveToJson(*r.job.in.model, r.job.in.p, r.curve);
}

}  // namespace hybridgait
