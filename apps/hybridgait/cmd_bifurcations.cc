// hybridgait bifurcations MODEL --param NAME --to VALUE [--from VALUE] [--max-period N]
//   [--max-depth N] [--switch-at VALUE] [--step H] [--max-step H] [--max-points N]
//   [--set NAME=VALUE]... [--init NAME=VALUE]... [--rtol X] [--atol X] [--t-max X]
//   [--out FILE.csv] [--plot FILE.svg] [--plot-y NAME] [--save FILE.json] [--json]
//
// The bifurcation diagram in one command (the library's bifurcations job,
// hybridgait/jobs/bifurcation_job.h): the gait found at the start is continued to --to, every
// period doubling and branch point met is switched at (up to --max-period and --max-depth), and
// every new branch is continued in turn; prints the tree, writes its JSON, one CSV of every
// branch (a `branch` column) and one SVG of all branches.
#include <iostream>

#include "builtin_models.h"
#include "cli_fields.h"
#include "commands.h"
#include "common.h"

namespace hybridgait::cli::cmd_bifurcations {
namespace {

void PrintTree(const HybridModel& m, const BifurcationsJobResult& r) {
  const BifurcationTree& t = r.tree;
  const std::string& param = r.job.branch.param;
  std::cout << m.name() << ": bifurcation tree in " << param << ", " << t.branches.size()
            << " branch" << (t.branches.size() == 1 ? "" : "es") << ", " << t.problem_work
            << " strides\n";
  std::vector<std::vector<std::string>> rows{
      {"branch", "parent", "period", "born at", "points", param + " range", "status"}};
  for (const TreeBranch& b : t.branches) {
    const auto& pts = b.result.branch.points;
    double lo = 0, hi = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      lo = k == 0 ? pts[k].parameter : std::min(lo, pts[k].parameter);
      hi = k == 0 ? pts[k].parameter : std::max(hi, pts[k].parameter);
    }
    rows.push_back({std::to_string(b.id), b.parent < 0 ? "-" : std::to_string(b.parent),
                    std::to_string(b.period),
                    b.born_type ? std::string(ToString(*b.born_type)) + " " + FormatNumber(b.born_at)
                                : "start",
                    std::to_string(pts.size()),
                    pts.empty() ? "-" : FormatNumber(lo) + " .. " + FormatNumber(hi),
                    ToString(b.result.status)});
  }
  std::cout << FormatTable(rows, 2);
  for (const TreeBranch& b : t.branches) {
    const auto& bifs = b.result.branch.bifurcations;
    for (size_t i = 0; i < bifs.size(); ++i) {
      const TreeBifurcation& info = b.bifurcations[i];
      std::cout << "branch " << b.id << ": " << ToString(bifs[i].type) << " at " << param << " = "
                << FormatNumber(bifs[i].parameter);
      if (info.criticality != Criticality::kNotApplicable) {
        std::cout << ", " << ToString(info.criticality);
      }
      if (!info.children.empty()) {
        std::cout << " -> branch";
        for (int c : info.children) std::cout << ' ' << c;
      }
      if (!info.note.empty()) std::cout << " (" << info.note << ")";
      std::cout << "\n";
    }
  }
  std::cout << "message: " << (r.started ? t.message : r.start_failure.message) << "\n";
}

}  // namespace

int Run(const Options& o, const RunControl& control) {
  ResolvedBifurcationsJob job = ResolveBifurcationsJob(o, Models(), control.check_paths);
  if (control.check_only) return kExitSuccess;
  const BifurcationsJobResult r = RunBifurcationsJob(std::move(job));
  WriteBifurcationsJobFiles(r);
  ShowResult(control, o.json, [&r] { return BifurcationsJobToJson(r); },
             [&r] { PrintTree(*r.job.branch.in.model, r); });
  if (!BifurcationsJobSucceeded(r)) {
    std::cerr << "hybridgait bifurcations: "
              << (r.started ? r.tree.message : r.start_failure.message) << "\n";
    return kExitNumerical;
  }
  return kExitSuccess;
}

void Register(CLI::App& parent, CommandList& commands) {
  AddJobCommand<BifurcationsJob>(parent, commands, "bifurcations",
                                 "Bifurcation diagram: continue a gait, switch at its period "
                                 "doublings and branch points, continue every new branch",
                                 Run);
}

}  // namespace hybridgait::cli::cmd_bifurcations
