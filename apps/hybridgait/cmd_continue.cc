// hybridgait continue MODEL --param NAME --to VALUE [--from VALUE] [--step H] [--max-points N]
//   [--set NAME=VALUE]... [--init NAME=VALUE]... [--rtol X] [--atol X] [--t-max X]
//   [--max-step H] [--out FILE.csv] [--plot FILE.svg] [--plot-y NAME] [--save FILE.json] [--resume FILE.json]
//   [--json]
//
// Pseudo-arclength continuation of the limit cycle found at the start value of a parameter
// (hybridgait::Continue on a LimitCycleProblem): prints the branch with stability and the
// bifurcations (fold, period doubling, Neimark-Sacker), and writes it as CSV, SVG and the
// `continue` JSON (README), which --resume reads back to go on from the last two points.
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>

#include "commands.h"
#include "common.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/io/assignments.h"
#include "hybridgait/io/atomic_file.h"
#include "hybridgait/io/branch_output.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::cli::cmd_continue {
namespace {

// Largest arclength step by default: about 10 points across the simplest walker's stable range,
// so that the plot shows the branch's shape. Arclength is measured in (free state, parameter).
constexpr double kDefaultMaxStep = 0.02;

std::map<std::string, double> NamedParameters(const HybridModel& m, const Eigen::VectorXd& p) {
  std::map<std::string, double> named;
  for (int i = 0; i < m.np(); ++i) named[m.parameters()[i].name] = p(i);
  return named;
}

void PrintTable(const HybridModel& m, const BranchDocument& doc) {
  const Branch& b = doc.branch;
  std::cout << m.name() << ": continuation in " << b.parameter << ", status " << doc.status
            << ", " << b.points.size() << " points, " << b.bifurcations.size() << " bifurcation"
            << (b.bifurcations.size() == 1 ? "" : "s") << "\n";
  std::vector<std::string> header{"#", b.parameter};
  for (const std::string& name : b.unknown_names) header.push_back(name);
  for (const char* h : {"stride_time", "max|mu|", "stable"}) header.emplace_back(h);
  std::vector<std::vector<std::string>> rows{header};
  const int stride_time = b.OutputIndex("stride_time");
  for (size_t k = 0; k < b.points.size(); ++k) {
    const BranchPoint& p = b.points[k];
    std::vector<std::string> row{std::to_string(k), FormatNumber(p.parameter)};
    for (Eigen::Index i = 0; i < p.x.size(); ++i) row.push_back(FormatNumber(p.x(i)));
    row.push_back(stride_time >= 0 && stride_time < p.data.outputs.size()
                      ? FormatNumber(p.data.outputs(stride_time))
                      : "-");
    row.push_back(p.has_multipliers ? FormatNumber(p.MaxAbsMultiplier()) : "-");
    row.push_back(p.has_multipliers ? (p.stable ? "yes" : "no") : "-");
    rows.push_back(std::move(row));
  }
  std::cout << FormatTable(rows, 2);
  for (const Bifurcation& f : b.bifurcations) {
    std::cout << "bifurcation: " << ToString(f.type) << " at " << b.parameter << " = "
              << FormatNumber(f.parameter) << " (near point " << f.index << ")"
              << (f.located ? "" : " [detected only, not located]") << "\n";
  }
  const ContinuationCounters& c = doc.counters;
  std::cout << "counters: points " << c.points << ", steps_rejected " << c.steps_rejected
            << ", corrector_iterations " << c.corrector_iterations << ", jacobians "
            << c.jacobian_evaluations << ", strides " << c.problem_work << "\n";
  std::cout << "message: " << doc.message << "\n";
}

}  // namespace

int Run(const Options& o, const RunControl& control) {
  // Every input is checked before the continuation starts.
  Require(!o.param.empty(), "--param is required; name the continued parameter, e.g. --param slope");
  Require(o.to.has_value(), "--to is required; give the parameter value where the branch ends");
  const bool resuming = !o.resume.empty();
  Require(!(resuming && o.from),
          "--from cannot be combined with --resume: the branch goes on from its last two points");
  Require(!(resuming && !o.model.set.empty()),
          "--set cannot be combined with --resume: the saved branch fixes the parameters");
  ModelInputs in = ResolveModelInputs(o.model);
  const HybridModel& m = *in.model;
  const int param = m.parameters().IndexOf(o.param, "model " + m.name());

  BranchDocument saved;
  if (resuming) {
    // Only a regular file: a device such as /dev/zero would be read forever.
    std::error_code ec;
    const auto st = std::filesystem::status(o.resume, ec);
    Require(std::filesystem::is_regular_file(st),
            "cannot read --resume '" + o.resume + "': " +
                (std::filesystem::exists(st) ? "it is not a regular file" : "it does not exist") +
                "; give the JSON file written by --save or --json");
    try {
      saved = ReadBranchJson(o.resume);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string("--resume: ") + e.what() +
                            "; give the JSON file written by --save or --json");
    }
    Require(saved.model == m.name(), "--resume " + o.resume + " holds a branch of model '" +
                                         saved.model + "', not " + m.name() +
                                         "; give the same MODEL as when it was saved");
    Require(saved.branch.parameter == o.param,
            "--resume " + o.resume + " continues '" + saved.branch.parameter + "', not '" +
                o.param + "'; give --param " + saved.branch.parameter);
    for (const auto& [name, value] : saved.parameters) {
      in.p(m.parameters().IndexOf(name, "model " + m.name() + " (in " + o.resume + ")")) = value;
    }
    m.CheckParameters(in.p.data());
  }

  ContinuationOptions copt;
  copt.target = OptionValue(option::kTo, o.to, 0);
  copt.max_step = kDefaultMaxStep;
  if (o.max_step) {
    copt.max_step = OptionValue(option::kMaxStep, o.max_step, kDefaultMaxStep);
    copt.initial_step = std::min(copt.initial_step, copt.max_step);
    copt.min_step = std::min(copt.min_step, copt.max_step);
  }
  const double base = in.p(param);
  const double from = OptionValue(option::kFrom, o.from, base);
  if (o.step) {
    const double h = OptionValue(option::kStep, o.step, 0);
    copt.initial_step = h;
    copt.max_step = std::max(copt.max_step, h);
    copt.min_step = std::min(copt.min_step, h);
  }
  copt.max_points = static_cast<int>(OptionValue(option::kMaxPoints, o.max_points, copt.max_points));
  LimitCycleProblemOptions lopt;
  lopt.parameter = o.param;
  lopt.stride_map.simulator = ResolveIntegratorFlags(o.integrator, SimulatorOptions{});
  // The stride map is accurate to about rtol, so F = P(x) - x is resolved to 10 rtol.
  copt.residual_tolerance = 10 * lopt.stride_map.simulator.rtol;
  copt.fd_step = 1e-6;
  std::string why;
  Require(copt.IsValid(&why), why);
  Require(resuming || from != copt.target,
          "--from and --to are both " + FormatNumber(from) + "; give a different --to");
  // Outputs: each a writable path, no two the same.
  if (control.check_paths) {
    CheckOutputPaths({{"--out", o.out}, {"--plot", o.plot}, {"--save", o.save}});
  }
  if (!o.plot_y.empty() && !m.HasOutput(o.plot_y) &&
      !m.continuous_states().Find(o.plot_y)) {
    std::vector<std::string> known;
    for (const OutputSpec& out : m.outputs()) known.push_back(out.name);
    for (int i = 0; i < m.ny(); ++i) known.push_back(m.continuous_states()[i].name);
    throw UnknownName("unknown plot quantity '" + o.plot_y + "' for --plot-y of model " +
                      m.name() + "; known: " + JoinNames(known));
  }
  BranchPlotOptions plot;
  plot.y = o.plot_y;
  plot.title = m.name() + ": " + (o.plot_y.empty() ? std::string("stride_time") : o.plot_y) +
               " vs " + o.param;
  // Units on the plot's axes, from the model's layouts (stride_time and speed have none there).
  if (const auto k = m.parameters().Find(o.param)) plot.x_unit = m.parameters()[*k].unit;
  if (const auto k = m.continuous_states().Find(o.plot_y)) plot.y_unit = m.continuous_states()[*k].unit;

  LimitCycleProblem problem(m, lopt, in.p, in.y0, in.z0);
  if (control.check_only) return kExitSuccess;
  const ContinuationCallback progress = [&](const Branch& b) {
    Logger().debug("continue {}: point {} at {} = {}", m.name(), b.points.size() - 1, o.param,
                   b.points.back().parameter);
    return true;
  };
  ContinuationResult r;
  if (resuming) {
    r = Resume(problem, saved.branch, copt, progress);
  } else {
    // The cycle at the parameter's own value, from the default (or --init) state, found as
    // `hybridgait find-cycle` finds it.
    CycleOptions find;
    find.residual_tolerance = copt.residual_tolerance;
    find.compute_floquet = false;
    const CycleResult cycle = problem.FindCycle(in.y0, base, find);
    Eigen::VectorXd x0 = problem.FreeCoordinates(cycle.state.size() == m.ny() ? cycle.state : in.y0);
    double lambda0 = base;
    if (!cycle.converged()) {
      r.status = ContinuationStatus::kNoStartPoint;
      r.message = "no cycle at " + o.param + " = " + FormatNumber(base) + " from the " +
                  (in.initialized.empty() ? "model's default" : "given") + " state: " +
                  ToString(cycle.status) + " (" + cycle.message + ")";
      r.branch.parameter = o.param;
    } else if (from != base) {
      // The default (or given) state is a guess for the cycle at the parameter's own value: the
      // start at --from is reached by continuing there first, along the same family of gaits.
      ContinuationOptions reach = copt;
      reach.target = from;
      reach.initial_direction = 0;
      reach.detect_bifurcations = false;
      const ContinuationResult pre = Continue(problem, x0, base, reach);
      Logger().debug("continue {}: reaching the start {} = {}: {}", m.name(), o.param, from,
                     pre.message);
      if (pre.status != ContinuationStatus::kReachedEnd) {
        r = pre;
        r.status = ContinuationStatus::kNoStartPoint;
        r.message = "no cycle at the start " + o.param + " = " + FormatNumber(from) +
                    ": continuing from the model's gait at " + o.param + " = " +
                    FormatNumber(base) + " failed (" + pre.message + ")";
        r.branch.points.clear();
        r.branch.bifurcations.clear();
      } else {
        x0 = pre.branch.points.back().x;
        lambda0 = from;
      }
    }
    if (r.message.empty()) r = Continue(problem, x0, lambda0, copt, progress);
  }

  const BranchDocument doc = MakeBranchDocument(r, m.name(), NamedParameters(m, problem.Parameters(
                                                                                 base)));
  // Every output rendered first, then all written together: all or nothing.
  std::vector<OutputFile> outputs;
  if (!r.branch.points.empty()) {
    if (!o.out.empty()) outputs.push_back({o.out, BranchToCsv(r.branch)});
    if (!o.plot.empty()) outputs.push_back({o.plot, BranchToSvg(r.branch, plot)});
  }
  if (!o.save.empty()) outputs.push_back({o.save, BranchToJson(doc)});
  WriteFilesAtomically(outputs);
  if (control.document != nullptr) {
    *control.document = BranchToJsonDocument(doc);
  } else if (o.json) {
    PrintJson(BranchToJsonDocument(doc));
  } else {
    PrintTable(m, doc);
  }
  return r.status == ContinuationStatus::kReachedEnd ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  auto o = std::make_shared<Options>();
  CLI::App* app = commands.Add(parent, "continue",
                               "Pseudo-arclength continuation of a limit cycle in one parameter",
                               [o](const RunControl& c) { return Run(*o, c); });
  AddModelInputOptions(app, &o->model);
  app->add_option("--param", o->param, "Continued parameter (e.g. slope)")->type_name("NAME");
  const ContinuationOptions defaults;
  AddNumberOption(app, option::kTo, &o->to, "required", "VALUE");
  AddNumberOption(app, option::kFrom, &o->from,
                  "default: the parameter's default or --set value; the cycle there is reached "
                  "by continuation from it",
                  "VALUE");
  AddNumberOption(app, option::kStep, &o->step,
                  "default " + FormatNumber(defaults.initial_step), "H");
  AddNumberOption(app, option::kMaxStep, &o->max_step,
                  "default " + FormatNumber(kDefaultMaxStep), "H");
  AddNumberOption(app, option::kMaxPoints, &o->max_points,
                  "default " + std::to_string(defaults.max_points));
  AddIntegratorFlags(app, &o->integrator);
  app->add_option("--out", o->out, "Write the branch as CSV, one row per point")
      ->type_name("FILE.csv");
  app->add_option("--plot", o->plot, "Write an SVG plot of the branch and its multipliers")
      ->type_name("FILE.svg");
  app->add_option("--plot-y", o->plot_y,
                  "Quantity on the plot's vertical axis: a stride output (stride_time, the default; "
                  "speed, ...) or a state")
      ->type_name("NAME");
  app->add_option("--save", o->save, "Write the continue JSON (the --resume format) to a file")
      ->type_name("FILE.json");
  app->add_option("--resume", o->resume,
                  "Go on from the last two points of a branch saved by --save or --json")
      ->type_name("FILE.json");
  AddJsonFlag(app, &o->json);
}

}  // namespace hybridgait::cli::cmd_continue
