// hybridgait simulate MODEL [--set NAME=VALUE]... [--init NAME=VALUE]... [--strides N] [--rtol X]
//   [--atol X] [--t-max X] [--max-events N] [--out FILE.csv] [--output-interval DT] [--json]
//
// Simulates N strides with hybridgait::Simulator from the model's default (or given) state and
// prints the event log, the final state, the status and the counters (the simulate JSON in the README).
#include <algorithm>
#include <iostream>
#include <limits>

#include "commands.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/io/assignments.h"
#include "hybridgait/io/atomic_file.h"
#include "hybridgait/io/csv.h"
#include "hybridgait/io/simulation_json.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::cli::cmd_simulate {
namespace {

constexpr double kDefaultOutputInterval = 0.01;  // [model time], when --out is given alone
constexpr int kMaxTableEvents = 50;              // events listed in the human table
// Most CSV rows --out may need (about 150 MB of text), bounded before the simulation starts from
// strides x t_max / output_interval (t_max bounds every stride's duration).
constexpr double kMaxOutputRows = 1e6;
// Without --max-events, the event budget grows with the strides asked for, so that every allowed
// --strides can succeed for a walker with a few events per stride.
constexpr int kEventsPerStride = 10;

// What happened to --out: written, or why not (a stopped simulation still writes its samples).
struct OutReport {
  bool written = false;
  int rows = 0;
  std::string note;
};

OutReport WriteSamples(const std::string& path, const HybridModel& model,
                       const SimulationResult& r) {
  OutReport report;
  if (r.samples.size() == 0) {
    report.note = "no samples were recorded, so " + path + " was not written";
    return report;
  }
  const Eigen::MatrixXd rows = SampleMatrix(r.samples);
  if (!rows.allFinite()) {
    // Never write a NaN as if it were a result; the status says what went wrong.
    report.note = "the samples contain non-finite values, so " + path + " was not written";
    return report;
  }
  WriteCsvFile(path, SampleColumns(model), rows);
  report.written = true;
  report.rows = static_cast<int>(rows.rows());
  return report;
}

void PrintTable(const HybridModel& m, const ModelInputs& in, int strides_requested,
                const SimulationResult& r, const std::string& out, const OutReport& written) {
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

SimulatorOptions ResolveOptions(const Options& o, bool check_paths, int* strides_out) {
  const int strides = static_cast<int>(OptionValue(option::kSimulateStrides, o.strides, 1));
  *strides_out = strides;
  SimulatorOptions options = ResolveIntegratorFlags(o.integrator, SimulatorOptions{});
  if (o.max_events) {
    options.max_events = static_cast<int>(OptionValue(option::kMaxEvents, o.max_events, 0));
  } else {
    options.max_events = std::max(options.max_events, kEventsPerStride * strides);
  }
  if (!o.out.empty()) {
    if (check_paths) CheckWritablePath(o.out);
    options.output_interval = kDefaultOutputInterval;
  }
  if (o.output_interval) {
    options.output_interval = OptionValue(option::kOutputInterval, o.output_interval, 0);
  }
  if (options.output_interval > 0) {
    const double rows = strides * options.t_max / options.output_interval;
    Require(rows <= kMaxOutputRows,
            "--out would need up to " + NumberForMessage(rows) + " rows (--strides " +
                std::to_string(strides) + " x --t-max " + NumberForMessage(options.t_max) +
                " / --output-interval " + NumberForMessage(options.output_interval) +
                "), more than the limit of " + NumberForMessage(kMaxOutputRows) +
                "; give a larger --output-interval, fewer --strides or a smaller --t-max");
  }
  std::string why;
  Require(options.IsValid(&why), "invalid simulator options: " + why);
  return options;
}

int Run(const Options& o, const RunControl& control) {
  // Everything the user gave is checked before the simulation starts.
  const ModelInputs in = ResolveModelInputs(o.model);
  const HybridModel& m = *in.model;
  int strides = 1;
  const SimulatorOptions options = ResolveOptions(o, control.check_paths, &strides);
  if (control.check_only) return kExitSuccess;

  Logger().debug("simulate {}: {} stride(s), rtol {}, atol {}, t_max {}", m.name(), strides,
                 options.rtol, options.atol, options.t_max);
  Simulator simulator(m, options);
  const SimulationResult r = simulator.Simulate(in.y0, in.z0, in.p, strides);
  Logger().debug("simulate {}: {} after {} events ({} steps)", m.name(), ToString(r.status),
                 r.events.size(), r.counters.steps);

  const OutReport written = o.out.empty() ? OutReport{} : WriteSamples(o.out, m, r);
  if (o.json || control.document != nullptr) {
    Json doc = SimulationToJson(m, in.p, in.y0, in.z0, strides, r);
    if (!o.out.empty()) {
      doc["out"] = {{"path", o.out},
                    {"written", written.written},
                    {"rows", written.rows},
                    {"note", written.note}};
    }
    if (control.document != nullptr) {
      *control.document = std::move(doc);
    } else {
      PrintJson(doc);
    }
  } else {
    PrintTable(m, in, strides, r, o.out, written);
  }
  return r.ok() ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  auto o = std::make_shared<Options>();
  CLI::App* app =
      commands.Add(parent, "simulate", "Simulate strides from the default (or given) initial state",
                   [o](const RunControl& c) { return Run(*o, c); });
  AddModelInputOptions(app, &o->model);
  AddNumberOption(app, option::kSimulateStrides, &o->strides, "default 1");
  AddIntegratorFlags(app, &o->integrator);
  AddNumberOption(app, option::kMaxEvents, &o->max_events,
                  "default " + std::to_string(SimulatorOptions{}.max_events) + " or " +
                      std::to_string(kEventsPerStride) + " per stride, whichever is more");
  CLI::Option* out =
      app->add_option("--out", o->out, "Write time samples as CSV (t, states, discrete states)")
          ->type_name("FILE.csv");
  AddNumberOption(app, option::kOutputInterval, &o->output_interval,
                  "default " + FormatNumber(kDefaultOutputInterval) + "; at most " +
                      FormatNumber(kMaxOutputRows) + " rows in all",
                  "DT")
      ->needs(out);
  AddJsonFlag(app, &o->json);
}

}  // namespace hybridgait::cli::cmd_simulate
