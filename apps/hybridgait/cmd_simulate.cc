// hybridgait simulate MODEL [--set NAME=VALUE]... [--init NAME=VALUE]... [--strides N] [--rtol X]
//   [--atol X] [--t-max X] [--max-events N] [--out FILE.csv] [--output-interval DT] [--json]
//
// Simulates N strides (the library's simulate job, hybridgait/jobs/jobs.h) from the model's default
// (or given) state and prints the event log, the final state, the status and the counters (the
// simulate JSON in the README).
#include <iostream>

#include "builtin_models.h"
#include "cli_fields.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::cli::cmd_simulate {
namespace {

constexpr int kMaxTableEvents = 50;  // events listed in the human table

void PrintTable(const HybridModel& m, const ModelInputs& in, int strides_requested,
                const SimulationResult& r, const std::string& out, const SamplesReport& written) {
  std::cout << m.name() << ": status " << ToString(r.status) << ", " << r.strides << " of "
            << strides_requested << " stride" << (strides_requested == 1 ? "" : "s")
            << " completed, t_final " << FormatNumber(r.t_final) << "\n";
  std::cout << "parameters: " << FormatNamedValues(m.parameters(), in.p) << "\n";
  std::cout << "initial state: " << FormatNamedValues(m.continuous_states(), in.y0) << "\n";
  if (m.nz() > 0) {
    std::cout << "initial discrete state: " << FormatNamedValues(m.discrete_states(), in.z0)
              << "\n";
  }
  std::cout << "events: " << r.events.size() << "\n";
  if (!r.events.empty()) {
    std::vector<std::vector<std::string>> rows{
        {"#", "stride", "time", "event", "simultaneous", "ends stride"}};
    for (int k = 0; k < r.events.size() && k < kMaxTableEvents; ++k) {
      const EventRecord& e = r.events[k];
      rows.push_back({std::to_string(k), std::to_string(e.stride), FormatNumber(e.time),
                      m.events()[static_cast<size_t>(e.event)].name, e.simultaneous ? "yes" : "no",
                      e.ends_stride ? "yes" : "no"});
    }
    std::cout << FormatTable(rows, 2);
    if (r.events.size() > kMaxTableEvents) {
      std::cout << "  ... " << (r.events.size() - kMaxTableEvents)
                << " more (use --json for all)\n";
    }
  }
  std::cout << "final state: " << FormatNamedValues(m.continuous_states(), r.y_final) << "\n";
  if (m.nz() > 0) {
    std::cout << "final discrete state: " << FormatNamedValues(m.discrete_states(), r.z_final)
              << "\n";
  }
  const SimulationCounters& c = r.counters;
  std::cout << "counters: steps " << c.steps << ", rhs_evals " << c.rhs_evals << ", root_evals "
            << c.root_evals << ", events " << c.events << ", restarts " << c.restarts << "\n";
  if (!r.message.empty()) std::cout << "message: " << r.message << "\n";
  if (!out.empty()) {
    std::cout << "samples: "
              << (written.written ? std::to_string(written.rows) + " rows written to " + out
                                  : written.note)
              << "\n";
  }
}

}  // namespace

SimulatorOptions ResolveOptions(const Options& o, bool check_paths, int* strides) {
  return ResolveSimulateOptions(o, check_paths, strides);
}

int Run(const Options& o, const RunControl& control) {
  // Everything the user gave is checked before the simulation starts.
  ResolvedSimulateJob job = ResolveSimulateJob(o, Models(), control.check_paths);
  if (control.check_only) return kExitSuccess;
  const SimulateJobResult r = RunSimulateJob(std::move(job));
  const SamplesReport written = WriteSimulateJobFiles(r);
  ShowResult(control, o.json, [&] { return SimulateJobToJson(r, written); }, [&] {
    PrintTable(*r.job.in.model, r.job.in, r.job.strides, r.simulation, o.out, written);
  });
  return SimulateJobSucceeded(r) ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  AddJobCommand<SimulateJob>(parent, commands, "simulate",
                             "Simulate strides from the default (or given) initial state", Run);
}

}  // namespace hybridgait::cli::cmd_simulate
