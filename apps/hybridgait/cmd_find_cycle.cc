// hybridgait find-cycle MODEL [--set NAME=VALUE]... [--init NAME=VALUE]... [--free NAMES]
//   [--periodic NAMES] [--floquet fd|exact|none] [--fixed-period] [--strides N]
//   [--shooting single|multiple] [--segments N] [--max-iterations N]
//   [--residual-tolerance X] [--rtol X] [--atol X] [--t-max X] [--json]
//
// Finds a limit cycle (a fixed point of the stride map) from the default or given guess with
// hybridgait::FindCycle (the library's find_cycle job, hybridgait/jobs/jobs.h), and prints the periodic state, stride time, residual and Floquet
// multipliers (the find-cycle JSON in the README).
#include <iostream>

#include "builtin_models.h"
#include "cli_fields.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/cycles/cycle.h"

namespace hybridgait::cli::cmd_find_cycle {
namespace {

std::string FormatMultiplier(const FloquetMultiplier& m) {
  std::string s = FormatNumber(m.value.real());
  if (m.value.imag() != 0) {
    s += (m.value.imag() < 0 ? " - " : " + ") + FormatNumber(std::abs(m.value.imag())) + "i";
  }
  s += "  |" + FormatNumber(m.abs()) + "|";
  if (m.trivial()) s += std::string("  (") + ToString(m.kind) + ")";
  return s;
}

void PrintTable(const HybridModel& m, const CycleResult& c) {
  std::cout << m.name() << ": " << (c.converged() ? "limit cycle found" : "no limit cycle")
            << " (status " << ToString(c.status) << "), residual " << FormatNumber(c.residual)
            << " after " << c.iterations << " iteration" << (c.iterations == 1 ? "" : "s") << "\n";
  if (c.parameters.size() == m.np()) {
    std::cout << "parameters: " << FormatNamedValues(m.parameters(), c.parameters) << "\n";
  }
  if (c.state.size() == m.ny()) {
    std::cout << (c.converged() ? "periodic state: " : "best state: ")
              << FormatNamedValues(m.continuous_states(), c.state) << "\n";
  }
  if (m.nz() > 0 && c.discrete_state.size() == m.nz()) {
    std::cout << "discrete state: " << FormatNamedValues(m.discrete_states(), c.discrete_state)
              << "\n";
  }
  std::cout << "stride time: " << FormatNumber(c.stride_time) << "\n";
  if (c.speed) std::cout << "speed: " << FormatNumber(*c.speed) << "\n";
  if (c.outputs.size() == m.num_outputs() && m.num_outputs() > 1) {
    std::cout << "outputs:";
    for (int i = 1; i < m.num_outputs(); ++i) {
      std::cout << (i > 1 ? ", " : " ") << m.outputs()[static_cast<size_t>(i)].name << " = "
                << FormatNumber(c.outputs[i]);
    }
    std::cout << "\n";
  }
  if (c.floquet_computed) {
    const FloquetResult& f = c.floquet;
    std::cout << "floquet (" << ToString(f.method) << "): ";
    if (!f.ok()) {
      std::cout << "failed (" << ToString(f.status) << "): " << f.message << "\n";
    } else {
      std::cout << (f.stable ? "stable" : "unstable") << ", max |multiplier| "
                << FormatNumber(f.max_abs) << "\n";
      for (const FloquetMultiplier& mu : f.multipliers) {
        std::cout << "  " << FormatMultiplier(mu) << "\n";
      }
    }
  }
  if (!c.message.empty()) std::cout << "message: " << c.message << "\n";
}

}  // namespace

int Run(const Options& o, const RunControl& control) {
  ResolvedFindCycleJob job = ResolveFindCycleJob(o, Models());
  if (control.check_only) return kExitSuccess;
  const FindCycleJobResult r = RunFindCycleJob(std::move(job));
  ShowResult(control, o.json, [&r] { return FindCycleJobToJson(r); },
             [&r] { PrintTable(*r.job.in.model, r.cycle); });
  return FindCycleJobSucceeded(r) ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  AddJobCommand<FindCycleJob>(parent, commands, "find-cycle",
                              "Find a limit cycle from the default or given guess, with its "
                              "Floquet multipliers", Run);
}

}  // namespace hybridgait::cli::cmd_find_cycle
