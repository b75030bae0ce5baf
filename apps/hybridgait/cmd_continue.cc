// hybridgait continue MODEL --param NAME --to VALUE [--from VALUE] [--step H] [--max-points N]
//   [--set NAME=VALUE]... [--init NAME=VALUE]... [--rtol X] [--atol X] [--t-max X]
//   [--max-step H] [--out FILE.csv] [--plot FILE.svg] [--plot-y NAME] [--save FILE.json] [--resume FILE.json]
//   [--json]
//
// Pseudo-arclength continuation of the limit cycle found at the start value of a parameter
// (hybridgait::Continue on a LimitCycleProblem, run as the library's continue job,
// hybridgait/jobs/jobs.h): prints the branch with stability and the bifurcations (fold, period
// doubling, Neimark-Sacker), and writes it as CSV, SVG and the `continue` JSON (README), which
// --resume reads back to go on from the last two points.
#include <iostream>

#include "builtin_models.h"
#include "cli_fields.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/results/branch_output.h"

namespace hybridgait::cli::cmd_continue {
namespace {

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
  ResolvedContinueJob job = ResolveContinueJob(o, Models(), control.check_paths);
  if (control.check_only) return kExitSuccess;
  const ContinueJobResult r = RunContinueJob(std::move(job));
  WriteContinueJobFiles(r);
  ShowResult(control, o.json, [&r] { return ContinueJobToJson(r); },
             [&r] { PrintTable(*r.job.in.model, r.document); });
  return ContinueJobSucceeded(r) ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  AddJobCommand<ContinueJob>(parent, commands, "continue",
                             "Pseudo-arclength continuation of a limit cycle in one parameter",
                             Run);
}

}  // namespace hybridgait::cli::cmd_continue
