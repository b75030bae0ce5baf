// hybridgait optimize MODEL --objective NAME --vary NAMES [--bounds NAME=LO:HI]...
//   [--algorithm NAME] [--max-evals N] [--set ...] [--init ...] [--floquet fd|exact|none]
//   [--rtol X] [--atol X] [--t-max X] [--method M] [--json]
//
// Minimizes a stride output (COT first) over the varied parameters while the gait stays periodic
// (hybridgait::Optimize, NLopt; the library's optimize job, hybridgait/jobs/jobs.h), prints the
// start and final objective, the parameters, the final gait and its Floquet multipliers. Progress
// on stderr, one line per evaluation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "builtin_models.h"
#include "cli_fields.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/jobs/progress_lines.h"
#include "hybridgait/optimize/optimize.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/text/assignments.h"

namespace hybridgait::cli::cmd_optimize {
ParameterBounds ParseBounds(const std::string& text) {
  const size_t eq = text.find('=');
  const size_t colon = text.find(':', eq == std::string::npos ? 0 : eq);
  Require(eq != std::string::npos && eq > 0 && colon != std::string::npos,
          "invalid --bounds '" + text + "': give NAME=LO:HI, e.g. --bounds sinalphaF_1=0:0.3");
  ParameterBounds b;
  b.name = text.substr(0, eq);
  const std::string what = "--bounds " + b.name;
  b.lower = ParseFiniteNumber(text.substr(eq + 1, colon - eq - 1), what + " (LO)", "0");
  b.upper = ParseFiniteNumber(text.substr(colon + 1), what + " (HI)", "0.3");
  // The example is an interval that passes: the two ends swapped, or one widened around LO.
  const double lo = std::min(b.lower, b.upper);
  const double hi = b.lower == b.upper ? lo + std::max(0.1, 0.1 * std::abs(lo)) : b.lower;
  Require(b.lower < b.upper, "invalid --bounds '" + text + "': LO must be below HI; give e.g. "
                             "--bounds " + b.name + "=" + NumberForMessage(lo) + ":" +
                             NumberForMessage(hi));
  return b;
}

namespace {

void PrintTable(const HybridModel& m, const OptimizeResult& r) {
  std::cout << m.name() << ": " << (r.ok() ? "optimized" : "not optimized") << " (status "
            << ToString(r.status) << "), " << r.objective << " " << FormatNumber(r.start_objective)
            << " -> " << FormatNumber(r.final_objective) << "\n";
  std::cout << "algorithm: " << ToString(r.options.algorithm) << " (periodicity "
            << ToString(r.options.formulation()) << "), " << r.evaluations
            << " evaluations (" << r.rejected << " without a gait), NLopt " << r.nlopt_result_name
            << " (" << r.nlopt_result << "): " << r.nlopt_result_meaning << "\n";
  std::vector<std::vector<std::string>> rows = {{"parameter", "start", "final", "bounds"}};
  for (size_t i = 0; i < r.varied.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    rows.push_back({r.varied[i], FormatNumber(r.start_values[k]),
                    k < r.final_values.size() ? FormatNumber(r.final_values[k]) : "",
                    FormatNumber(r.bounds[i].lower) + ":" + FormatNumber(r.bounds[i].upper)});
  }
  std::cout << FormatTable(rows);
  std::cout << "periodicity residual: " << FormatNumber(r.periodicity_residual) << "\n";
  const CycleResult& c = r.cycle;
  if (c.outputs.size() == m.num_outputs()) {
    std::cout << "outputs:";
    for (int i = 0; i < m.num_outputs(); ++i) {
      std::cout << (i ? ", " : " ") << m.outputs()[static_cast<size_t>(i)].name << " = "
                << FormatNumber(c.outputs[i]);
    }
    std::cout << "\n";
  }
  if (c.floquet_computed && c.floquet.ok()) {
    std::cout << "floquet (" << ToString(c.floquet.method) << "): "
              << (c.floquet.stable ? "stable" : "unstable") << ", max |multiplier| "
              << FormatNumber(c.floquet.max_abs) << "\n";
  }
  if (std::isfinite(r.start_stability_measure) && std::isfinite(r.final_stability_measure)) {
    std::cout << "stability measure ||M^64||_F^(1/64): " << FormatNumber(r.start_stability_measure)
              << " -> " << FormatNumber(r.final_stability_measure);
    if (r.options.max_multiplier) std::cout << " (bound " << FormatNumber(*r.options.max_multiplier) << ")";
    std::cout << "\n";
  }
  if (r.gradient_check.computed) {
    const GradientCheck& g = r.gradient_check;
    std::cout << "gradient check: " << g.entries << " derivatives, worst d " << g.function
              << " / d " << g.variable << ": exact " << FormatNumber(g.exact) << ", central "
              << FormatNumber(g.central) << ", relative error " << FormatNumber(g.error) << "\n";
  }
  std::cout << "message: " << r.message << "\n";
}

}  // namespace

int Run(const Options& o, const RunControl& control) {
  ResolvedOptimizeJob job = ResolveOptimizeJob(o, Models());
  if (control.check_only) return kExitSuccess;
  const std::string objective = job.options.objective;
  const OptimizeJobResult r =
      RunOptimizeJob(std::move(job), o.quiet ? OptimizeCallback{} : OptimizeProgressLines(objective));
  ShowResult(control, o.json, [&r] { return OptimizeJobToJson(r); },
             [&r] { PrintTable(*r.job.in.model, r.optimize); });
  return OptimizeJobSucceeded(r) ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  const auto [app, o] = commands.Add(parent, "optimize",
                                     "Minimize a stride output (e.g. COT) over chosen parameters "
                                     "while the gait stays periodic (NLopt)",
                                     Run);
  AddJobOptions<OptimizeJob>(app, o);
  app->add_flag("-q,--quiet", o->quiet, "No progress lines on stderr");
  AddJsonFlag(app, &o->json);
}

}  // namespace hybridgait::cli::cmd_optimize
