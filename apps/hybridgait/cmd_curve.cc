// hybridgait curve MODEL --type fold|period_doubling|neimark_sacker --param NAME --to VALUE
//   --with NAME2 [--near NAME2=VALUE] [--step H] [--max-step H] [--max-points N]
//   [--set NAME=VALUE]... [--init NAME=VALUE]... [--rtol X] [--atol X] [--t-max X] [--method M]
//   [--out FILE.csv] [--plot FILE.svg] [--json]
//
// A gait's fold, period doubling or Neimark-Sacker point followed in two parameters (the library's
// curve job, hybridgait/jobs/curve_job.h): the bifurcation is located on the branch in NAME2 at the
// start, then followed as NAME goes to VALUE with NAME2 free; prints the curve and the
// codimension-two points met, and writes it as CSV, SVG and the `curve` JSON (README).
#include <iostream>
#include <memory>

#include "builtin_models.h"
#include "cli_fields.h"
#include "commands.h"
#include "common.h"

namespace hybridgait::cli::cmd_curve {
namespace {

void PrintTable(const CurveJobResult& r) {
  const BifurcationCurveResult& c = r.curve;
  std::cout << r.job.in.model->name() << ": " << ToString(c.type) << " curve in (" << c.parameter
            << ", " << c.second << "), status " << ToString(c.status) << ", " << c.points.size()
            << " points, " << c.codim2.size() << " codimension-two point"
            << (c.codim2.size() == 1 ? "" : "s") << "\n";
  if (!c.points.empty()) {
    std::cout << "start: " << ToString(c.type) << " at " << c.second << " = "
              << FormatNumber(c.start.parameter) << " on the branch in " << c.second << "\n";
  }
  std::vector<std::vector<std::string>> rows{{"#", c.parameter, c.second, "max|mu|"}};
  for (size_t k = 0; k < c.points.size(); ++k) {
    const BifurcationCurvePoint& p = c.points[k];
    double max_abs = 0;
    for (Eigen::Index i = 0; i < p.multipliers.size(); ++i) {
      max_abs = std::max(max_abs, std::abs(p.multipliers(i)));
    }
    rows.push_back({std::to_string(k), FormatNumber(p.parameter), FormatNumber(p.second),
                    FormatNumber(max_abs)});
  }
  std::cout << FormatTable(rows, 2);
  for (const CodimTwoPoint& p : c.codim2) {
    std::cout << "codimension two: " << p.type << " at " << c.parameter << " = "
              << FormatNumber(p.parameter) << ", " << c.second << " = " << FormatNumber(p.second)
              << " (between points " << p.index << " and " << p.index + 1 << ", "
              << (p.located ? "located in " + std::to_string(p.iterations) + " iterations"
                            : "interpolated: " + p.message)
              << ")\n";
  }
  std::cout << "counters: points " << c.counters.points << ", corrector_iterations "
            << c.counters.corrector_iterations << ", strides " << c.counters.problem_work << "\n";
  std::cout << "message: " << c.message << "\n";
}

}  // namespace

int Run(const Options& o, const RunControl& control) {
  ResolvedCurveJob job = ResolveCurveJob(o, Models(), control.check_paths);
  if (control.check_only) return kExitSuccess;
  const CurveJobResult r = RunCurveJob(std::move(job));
  WriteCurveJobFiles(r);
  ShowResult(control, o.json, [&r] { return CurveJobToJson(r); }, [&r] { PrintTable(r); });
  return CurveJobSucceeded(r) ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  AddJobCommand<CurveJob>(parent, commands, "curve",
                          "A gait's fold, period doubling or Neimark-Sacker point followed in "
                          "two parameters", Run);
}

}  // namespace hybridgait::cli::cmd_curve
