// The event logic of the hybrid simulator, above the Integrator interface.
//
// Event functions are handed to the integrator masked: an inactive event, or one that sits on its
// guard since the last restart, shows a constant on its pre-crossing side (-1 for rising, +1 for
// falling), so it can never produce a crossing. A root that the integrator reports is then
// classified by looking back a little inside the last step (dense output):
// - active before and on the pre-crossing side: a genuine crossing, an event;
// - inactive before and already past zero when it became active: kGuardArmedPast (for a walker,
//   the swing foot was below ground when the guard was armed: scuffing or a fall, not a heelstrike;
//   models/passive_biped/README.md, "Events and jump map");
// - anything else (an artefact of the masking): ignored, with a restart (CVODE, continuing
//   after a rejected root near the restart point, fails with "root found at and very near t").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"
#include "hybridgait/sim/integrator.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {
namespace {

bool AllFinite(const double* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

}  // namespace

struct Simulator::Workspace {
  const HybridModel* model = nullptr;
  int ny = 0, nz = 0, ne = 0;
  std::vector<double> y, y_back, y_plus, z, z_plus, p, g_now, g_back, flow, dgdy;
  std::vector<int> dirs;          // declared direction per event (+1, -1, 0)
  // Events on their guard at the last restart and moving off it in their firing direction: the
  // side (+1 or -1) they are shown on until release_time; 0 if not held.
  std::vector<double> held;
  std::vector<double> release_time;
  // Events armed past their guard (ArmedPastPolicy::kWait): shown negated until their function
  // is back on its pre-crossing side. The negated function crosses zero in the event's own
  // direction exactly when the function returns, so the integrator locates the return like any
  // event, however long its steps.
  std::vector<char> waiting;
  std::vector<char> active_now, active_back;
  std::vector<int> fired;         // events applied at the current root, in order
  // Per event: the direction (+1, -1) it crossed its guard in at the current root, if it fired
  // there and every jump applied at the root left the state as it was (an actuator-power kink);
  // 0 otherwise. Such an event's rate at the restart has the sign of its crossing, so Restart
  // needs no gradient to hold it.
  std::vector<int> crossed_dir;
  std::vector<double> recent;     // ring buffer of the latest event times (chatter)
  int recent_next = 0, recent_count = 0;
  std::unique_ptr<Integrator> integrator;
  // The model's flow with z and p bound, for an integrator that calls the model's BoundFlow
  // directly (z and p are sized once, so their data stay put).
  HybridModel::FlowBinding flow_binding;
  bool nonfinite_rhs = false;
  double guard_tol = 0;
  char message[640];

  double PreSide(int i) const { return dirs[static_cast<size_t>(i)] < 0 ? 1.0 : -1.0; }

  // kN > 0: compiled for exactly kN states (the finiteness test unrolls), as the Dormand-Prince
  // integrator is; kN = 0: any number.
  template <int kN>
  static int Rhs(double t, const double* y_in, double* dydt, void* user) {
    auto* ws = static_cast<Workspace*>(user);
    ws->model->FlowMap(t, y_in, ws->z.data(), ws->p.data(), dydt);
    // x - x is 0 for every finite x and NaN for an infinity or a NaN: one test for all states
    // instead of one branch per state (this runs for every stage of every step).
    const int n = kN > 0 ? kN : ws->ny;
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += dydt[i] - dydt[i];
    if (sum != 0) {  // NaN
      ws->nonfinite_rhs = true;
      return 1;  // recoverable: CVODE retries with a smaller step, and fails if it persists
    }
    return 0;
  }

  static int Roots(double t, const double* y_in, double* g, void* user) {
    auto* ws = static_cast<Workspace*>(user);
    const HybridModel& m = *ws->model;
    // The raw event functions are evaluated only once an event needs them (one that is active, or
    // held on its guard, whose raw value decides its release): while every event is inactive,
    // every value shown is a constant (a walker's touchdown guard is disarmed for the first part
    // of each stride).
    bool have_raw = false;
    for (int i = 0; i < ws->ne; ++i) {
      const auto k = static_cast<size_t>(i);
      const bool active = m.EventActive(i, t, y_in, ws->z.data(), ws->p.data());
      const bool holding = ws->held[k] != 0 && t < ws->release_time[k];
      if (!active && !holding) {
        g[i] = ws->PreSide(i);
        continue;
      }
      if (!have_raw) {
        m.EventFunctions(t, y_in, ws->z.data(), ws->p.data(), g);
        for (int j = 0; j < i; ++j) g[j] = ws->PreSide(j);  // inactive and not held, as above
        have_raw = true;
      }
      if (holding) {
        // Held on its guard since the restart: shown on the side it is moving to, until the first
        // evaluation that finds it off the guard band; from that time on it counts. Keyed on time,
        // not on the order of evaluations, so the integrator's root location stays consistent.
        if (std::abs(g[i]) > ws->guard_tol) {
          ws->release_time[k] = t;
        } else {
          g[i] = ws->held[k];
          continue;
        }
      }
      if (!active) {
        g[i] = ws->PreSide(i);
      } else if (ws->waiting[k] != 0) {
        g[i] = -g[i];
      }
    }
    return 0;
  }

  static int Jacobian(double t, const double* y_in, double* jac, void* user) {
    auto* ws = static_cast<Workspace*>(user);
    ws->model->FlowJacobian(t, y_in, ws->z.data(), ws->p.data(), ws->y_back.data(), jac);
    return 0;
  }

  // Raw event functions and activity at state y_in.
  void Evaluate(double t, const double* y_in, std::vector<double>& g,
                std::vector<char>& active) const {
    model->EventFunctions(t, y_in, z.data(), p.data(), g.data());
    for (int i = 0; i < ne; ++i) {
      active[static_cast<size_t>(i)] = model->EventActive(i, t, y_in, z.data(), p.data()) ? 1 : 0;
    }
  }

  void Restart(double t, const SimulatorOptions& options, double stride_start) {
    // An active event that sits on its guard and moves off it in its firing direction (round-off
    // may even put it a hair behind zero) would be "found" right here: hold it on the side it moves
    // to until it has left the guard band. One that moves off to its pre-crossing side needs
    // nothing: the integrator treats an exact zero at t0 itself and the direction filter rejects
    // the rest; holding it would miss a flight too short to leave the band (a ball coming to rest).
    model->EventFunctions(t, y.data(), z.data(), p.data(), g_now.data());
    bool have_flow = false;
    for (int i = 0; i < ne; ++i) {
      const auto k = static_cast<size_t>(i);
      waiting[k] = 0;
      held[k] = 0;
      release_time[k] = std::numeric_limits<double>::infinity();
      if (std::abs(g_now[k]) > guard_tol) continue;
      if (!model->EventActive(i, t, y.data(), z.data(), p.data())) continue;
      if (crossed_dir[k] != 0) {
        // Crossed at this very state: moving off the guard in its crossing direction.
        if (dirs[k] == 0 || crossed_dir[k] * dirs[k] > 0) held[k] = crossed_dir[k];
        continue;
      }
      if (!have_flow) {
        model->FlowMap(t, y.data(), z.data(), p.data(), flow.data());
        have_flow = true;
      }
      double g = 0, rate = 0;
      model->EventGradient(i, t, y.data(), z.data(), p.data(), &g, dgdy.data());
      for (int j = 0; j < ny; ++j) {
        rate += dgdy[static_cast<size_t>(j)] * flow[static_cast<size_t>(j)];
      }
      if (rate != 0 && (dirs[k] == 0 || rate * dirs[k] > 0)) held[k] = rate > 0 ? 1.0 : -1.0;
    }
    std::fill(crossed_dir.begin(), crossed_dir.end(), 0);
    // After the holds are set: an integrator may evaluate the event functions at t0 right away.
    integrator->Reset(t, y.data());
    integrator->SetStopTime(stride_start + options.t_max);
  }

  // The events behind a root the integrator found at t, into `fired`, by looking back a little
  // inside the last step (not before `lower`, the last restart); returns the event armed past its
  // guard, or -1.
  int ClassifyRoot(double t, double lower, const SimulatorOptions& o) {
    const double delta = std::min(0.5 * (t - lower), 1e-7);
    Evaluate(t, y.data(), g_now, active_now);
    const bool can_look_back = delta > 0 && integrator->Interpolate(t - delta, y_back.data());
    if (can_look_back) Evaluate(t - delta, y_back.data(), g_back, active_back);
    const int* found = integrator->roots_found();
    fired.clear();
    std::fill(crossed_dir.begin(), crossed_dir.end(), 0);
    int armed_past = -1;
    for (int i = 0; i < ne; ++i) {
      const auto k = static_cast<size_t>(i);
      const int dir = dirs[k] != 0 ? dirs[k] : found[i];
      if (found[i] != 0 && waiting[k] != 0) {
        waiting[k] = 0;  // back on its pre-crossing side: armed again from here
        continue;
      }
      if (found[i] != 0) {
        if (!can_look_back) {
          if (active_now[k]) fired.push_back(i);
          continue;
        }
        if (active_back[k] && g_back[k] * dir < 0) {
          fired.push_back(i);
          crossed_dir[k] = dir;
        } else if (!active_back[k] && active_now[k] &&
                   (g_back[k] * dir >= 0 || g_now[k] * dir > guard_tol)) {
          armed_past = i;
        }
        continue;
      }
      // Not reported by the integrator: simultaneous if active and crossing within the tolerance.
      if (!can_look_back || !active_now[k] || !active_back[k]) continue;
      if (dirs[k] == 0 || (held[k] != 0 && t < release_time[k])) continue;
      if (g_back[k] * dir >= 0) continue;
      const double rate = (g_now[k] - g_back[k]) / delta;
      const bool crossed = g_now[k] * dir >= 0;
      const bool about_to = rate * dir > 0 && -g_now[k] / rate <= o.simultaneous_time_tol;
      if (crossed || about_to) fired.push_back(i);
    }
    return armed_past;
  }

  // Applies the `fired` events at t in order of decreasing priority, then increasing index, logs
  // them (and samples both sides of each jump when `sampling`), and checks the state, chatter and
  // max_events. Sets *stride_ended if one of them ended the stride; returns false (r's status and
  // message set) if the simulation stops here.
  bool ApplyFired(double t, int strides, bool sampling, const SimulatorOptions& o,
                  SimulationResult& r, bool* stride_ended) {
    const HybridModel& m = *model;
    std::sort(fired.begin(), fired.end(), [&m](int a, int b) {
      const int pa = m.events()[static_cast<size_t>(a)].priority;
      const int pb = m.events()[static_cast<size_t>(b)].priority;
      return pa != pb ? pa > pb : a < b;
    });
    const bool simultaneous = fired.size() > 1;
    *stride_ended = false;
    for (size_t n = 0; n < fired.size(); ++n) {
      const int i = fired[n];
      if (n > 0 && !m.EventActive(i, t, y.data(), z.data(), p.data())) continue;
      const bool ends = m.JumpMap(i, t, y.data(), z.data(), p.data(), y_plus.data(), z_plus.data());
      EventRecord record;
      record.event = i;
      record.time = t;
      record.stride = r.strides;
      record.simultaneous = simultaneous;
      record.ends_stride = ends;
      r.events.Append(record, y.data(), y_plus.data(), z.data(), z_plus.data());
      if (sampling) r.samples.Append(t, y.data(), z.data());
      if (y_plus != y || z_plus != z) {
        std::fill(crossed_dir.begin(), crossed_dir.end(), 0);  // a real jump: rates change
      }
      std::copy(y_plus.begin(), y_plus.end(), y.begin());
      std::copy(z_plus.begin(), z_plus.end(), z.begin());
      if (sampling) r.samples.Append(t, y.data(), z.data());
      ++r.counters.events;
      *stride_ended = *stride_ended || ends;
      if (!AllFinite(y.data(), ny) || !AllFinite(z.data(), nz)) {
        r.status = SimulationStatus::kNonFiniteState;
        std::snprintf(message, sizeof(message),
                      "the jump map of event '%s' of %s produced a non-finite state at t = %.9g",
                      m.events()[static_cast<size_t>(i)].name.c_str(), m.name().c_str(), t);
        return false;
      }
      // Chatter: the latest chatter_events events within chatter_window.
      recent[static_cast<size_t>(recent_next)] = t;
      recent_next = (recent_next + 1) % o.chatter_events;
      recent_count = std::min(recent_count + 1, o.chatter_events);
      if (recent_count == o.chatter_events &&
          t - recent[static_cast<size_t>(recent_next)] <= o.chatter_window) {
        r.status = SimulationStatus::kChatter;
        std::snprintf(message, sizeof(message),
                      "chatter: %d events of %s within %g time units up to t = %.9g (Zeno-like); "
                      "there is no well-defined next stride",
                      o.chatter_events, m.name().c_str(), o.chatter_window, t);
        return false;
      }
      if (r.counters.events >= o.max_events &&
          !(*stride_ended && r.strides + 1 >= strides)) {  // the last event ends the last stride
        r.strides += *stride_ended ? 1 : 0;  // every logged stride-ending event is counted
        r.status = SimulationStatus::kMaxEvents;
        std::snprintf(message, sizeof(message), "reached max_events = %d at t = %.9g",
                      o.max_events, t);
        return false;
      }
    }
    return true;
  }

  // r's status and message after the integrator failed at t, `steps` steps into the stride.
  void Failed(double t, long steps, const SimulatorOptions& o, SimulationResult& r) {
    const char* name = model->name().c_str();
    if (nonfinite_rhs || integrator->saw_nonfinite()) {
      r.status = SimulationStatus::kNonFiniteState;
      std::snprintf(message, sizeof(message),
                    "the flow map of %s produced a non-finite value near t = %.9g (stride %d)",
                    name, t, r.strides);
    } else if (steps >= o.max_steps) {
      r.status = SimulationStatus::kIntegratorFailure;
      std::snprintf(message, sizeof(message),
                    "stride %d of %s took more than max_steps = %ld integrator steps (up to t "
                    "= %.9g): the model is stiff or its parameters extreme there; check the "
                    "parameters, or try the bdf method for a stiff model",
                    r.strides, name, o.max_steps, t);
    } else {
      r.status = SimulationStatus::kIntegratorFailure;
      std::snprintf(message, sizeof(message), "integrator failed near t = %.9g: %s", t,
                    integrator->last_error());
    }
  }
};

namespace {

// "completed N stride(s) in T time units" into buf, as snprintf with %d and %.9g would write it
// (std::to_chars with a precision is specified as printf's conversion), without snprintf's
// formatting machinery: this message closes every successful simulation, one per stride of a
// search. Returns the length written.
int CompletedMessage(int strides, double t, char* buf, size_t size) {
  char* const end = buf + size - 1;
  char* out = buf;
  const auto text = [&](const char* s) {
    const size_t n = std::min(std::strlen(s), static_cast<size_t>(end - out));
    std::memcpy(out, s, n);
    out += n;
  };
  text("completed ");
  out = std::to_chars(out, end, strides).ptr;
  text(strides == 1 ? " stride in " : " strides in ");
  const std::to_chars_result r = std::to_chars(out, end, t, std::chars_format::general, 9);
  if (r.ec == std::errc()) out = r.ptr;
  text(" time units");
  *out = '\0';
  return static_cast<int>(out - buf);
}

}  // namespace

Simulator::Simulator(const HybridModel& model, SimulatorOptions options)
    : model_(model), options_(options), ws_(std::make_unique<Workspace>()) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidArgument("invalid simulator options: " + why);
  Workspace& ws = *ws_;
  ws.model = &model_;
  ws.ny = model_.ny();
  ws.nz = model_.nz();
  ws.ne = model_.ne();
  Require(ws.ny > 0, "Simulator: model " + model_.name() + " has no continuous states");
  const auto ny = static_cast<size_t>(ws.ny), nz = static_cast<size_t>(ws.nz),
             ne = static_cast<size_t>(ws.ne);
  ws.y.assign(ny, 0.0);
  ws.y_back.assign(ny, 0.0);
  ws.y_plus.assign(ny, 0.0);
  ws.flow.assign(ny, 0.0);
  ws.dgdy.assign(ny, 0.0);
  ws.z.assign(nz, 0.0);
  ws.z_plus.assign(nz, 0.0);
  ws.p.assign(static_cast<size_t>(model_.np()), 0.0);
  ws.g_now.assign(ne, 0.0);
  ws.g_back.assign(ne, 0.0);
  ws.held.assign(ne, 0.0);
  ws.crossed_dir.assign(ne, 0);
  ws.release_time.assign(ne, 0.0);
  ws.waiting.assign(ne, 0);
  ws.active_now.assign(ne, 0);
  ws.active_back.assign(ne, 0);
  ws.fired.reserve(ne);
  ws.recent.assign(static_cast<size_t>(options_.chatter_events), 0.0);
  ws.guard_tol = options_.guard_tol;
  ws.dirs.resize(ne);
  for (size_t i = 0; i < ne; ++i) ws.dirs[i] = static_cast<int>(model_.events()[i].direction);

  Integrator::Problem problem;
  problem.ny = ws.ny;
  problem.ng = ws.ne;
  switch (ws.ny) {  // the state counts of the built-in models
    case 2: problem.rhs = &Workspace::Rhs<2>; break;
    case 4: problem.rhs = &Workspace::Rhs<4>; break;
    case 6: problem.rhs = &Workspace::Rhs<6>; break;
    case 16: problem.rhs = &Workspace::Rhs<16>; break;
    default: problem.rhs = &Workspace::Rhs<0>; break;
  }
  problem.roots = &Workspace::Roots;
  problem.directions = ws.dirs.data();
  problem.user = &ws;
  if (options_.method == IntegratorMethod::kDopri5) {
    // Dormand-Prince calls the model's flow itself and tests the stages once per step: no
    // callback of ours in between, whose test of every value read the derivatives back right
    // after they were stored, and stalled on those loads (BENCHMARKS.md).
    if (const HybridModel::BoundFlowFunction flow = model_.BoundFlow()) {
      ws.flow_binding = {&model_, ws.z.data(), ws.p.data()};
      problem.rhs = flow;
      problem.rhs_user = &ws.flow_binding;
      problem.integrator_checks_finite = true;
    }
    ws.integrator = MakeDopri5Integrator(problem, options_);
  } else {
    ws.integrator = MakeCvodeIntegrator(problem, options_, &Workspace::Jacobian);
  }
}

Simulator::~Simulator() = default;

SimulationResult Simulator::Simulate(const Eigen::Ref<const Eigen::VectorXd>& y0,
                                     const Eigen::Ref<const Eigen::VectorXd>& z0,
                                     const Eigen::Ref<const Eigen::VectorXd>& p, int strides) {
  SimulationResult result;
  Simulate(y0, z0, p, strides, &result);
  return result;
}

namespace {

// Simulate's preconditions: sizes, finite starts, parameters in their ranges.
void CheckSimulateInputs(const HybridModel& m, const Eigen::Ref<const Eigen::VectorXd>& y0,
                         const Eigen::Ref<const Eigen::VectorXd>& z0,
                         const Eigen::Ref<const Eigen::VectorXd>& p, int strides,
                         const SimulationResult* result) {
  const auto size_message = [&](const char* what, Eigen::Index want, Eigen::Index got) {
    return [&m, what, want, got] {
      return "Simulator::Simulate: model " + m.name() + " has " + std::to_string(want) + " " +
             what + ", got " + std::to_string(got);
    };
  };
  Require(result != nullptr, [] { return std::string("Simulator::Simulate: result is null"); });
  Require(y0.size() == m.ny(), size_message("continuous states", m.ny(), y0.size()));
  Require(z0.size() == m.nz(), size_message("discrete states", m.nz(), z0.size()));
  Require(p.size() == m.np(), size_message("parameters", m.np(), p.size()));
  Require(strides >= 1, [strides] {
    return "Simulator::Simulate: strides = " + std::to_string(strides) +
           " is invalid; simulate at least 1 stride";
  });
  for (int i = 0; i < m.ny(); ++i) {
    Require(std::isfinite(y0[i]), [&m, i] {
      return "initial continuous state '" + m.continuous_states()[i].name + "' of model " +
             m.name() + " is not finite; give it a finite value";
    });
  }
  for (int i = 0; i < m.nz(); ++i) {
    Require(std::isfinite(z0[i]), [&m, i] {
      return "initial discrete state '" + m.discrete_states()[i].name + "' of model " + m.name() +
             " is not finite; give it a finite value";
    });
  }
  m.CheckParameters(p.data());
}

}  // namespace

void Simulator::Simulate(const Eigen::Ref<const Eigen::VectorXd>& y0,
                         const Eigen::Ref<const Eigen::VectorXd>& z0,
                         const Eigen::Ref<const Eigen::VectorXd>& p, int strides,
                         SimulationResult* result) {
  Workspace& ws = *ws_;
  const HybridModel& m = model_;
  CheckSimulateInputs(m, y0, z0, p, strides, result);

  const SimulatorOptions& o = options_;
  for (int i = 0; i < ws.ny; ++i) ws.y[static_cast<size_t>(i)] = y0[i];
  for (int i = 0; i < ws.nz; ++i) ws.z[static_cast<size_t>(i)] = z0[i];
  for (int i = 0; i < m.np(); ++i) ws.p[static_cast<size_t>(i)] = p[i];
  ws.nonfinite_rhs = false;
  ws.recent_next = 0;
  ws.recent_count = 0;

  SimulationResult& r = *result;
  r.options = o;
  r.status = SimulationStatus::kCompleted;
  r.strides = 0;
  r.events.Reset(ws.ny, ws.nz);
  r.samples.Reset(ws.ny, ws.nz);
  r.counters = SimulationCounters();
  SimulationCounters before;
  ws.integrator->AddCounters(&before);

  const bool sampling = o.output_interval > 0;
  double t = 0, stride_start = 0, restart_time = 0;
  long sample_index = 1;
  ws.Restart(0.0, o, stride_start);
  if (sampling) r.samples.Append(0.0, ws.y.data(), ws.z.data());
  // Steps are bounded per stride (max_steps), over all its events and samples: a model made stiff
  // by extreme parameters would otherwise take millions of steps between each pair of events.
  long stride_steps0 = before.steps;
  const auto steps_in_stride = [&] {
    SimulationCounters now;
    ws.integrator->AddCounters(&now);
    return now.steps - stride_steps0;
  };

  for (;;) {
    if (InterruptRequested()) {  // SIGINT or SIGTERM (core/interrupt.h): stop here
      r.status = SimulationStatus::kInterrupted;
      std::snprintf(ws.message, sizeof(ws.message), "interrupted at t = %.9g (stride %d)", t,
                    r.strides);
      break;
    }
    const double deadline = stride_start + o.t_max;
    double tout = deadline;
    if (sampling) {
      // Sample times at t or within round-off of it are passed over (an event at t, such as a
      // clock-driven stride end on a sample time, has its samples on both sides already): asked
      // for one at or behind t, CVODE would turn to integrate backwards.
      const double near = 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
      while (static_cast<double>(sample_index) * o.output_interval <= t + near) ++sample_index;
      tout = std::min(tout, static_cast<double>(sample_index) * o.output_interval);
    }
    ws.integrator->SetStepLimit(std::max(1L, o.max_steps - steps_in_stride()));
    const Integrator::Outcome outcome = ws.integrator->Advance(tout, &t, ws.y.data());

    if (outcome == Integrator::Outcome::kFailure) {
      ws.Failed(t, steps_in_stride(), o, r);
      break;
    }

    if (outcome == Integrator::Outcome::kReachedTout) {
      if (t < deadline) {  // a sample time
        r.samples.Append(t, ws.y.data(), ws.z.data());
        ++sample_index;
        continue;
      }
      if (sampling) r.samples.Append(t, ws.y.data(), ws.z.data());
      r.status = SimulationStatus::kNoEventBeforeTMax;
      std::snprintf(ws.message, sizeof(ws.message),
                    "no stride-ending event within t_max = %g of the start of stride %d "
                    "(t = %.9g): the %s fell or stopped; raise t_max if the stride is just long",
                    o.t_max, r.strides, stride_start, m.name().c_str());
      break;
    }

    // A root at t.
    const int armed_past =
        ws.ClassifyRoot(t, std::max(ws.integrator->last_step_start(), restart_time), o);
    if (armed_past >= 0 && ws.fired.empty() && o.armed_past == ArmedPastPolicy::kWait) {
      // Not an event: disarm it until it is back on its pre-crossing side, and go on from here.
      const auto k = static_cast<size_t>(armed_past);
      ws.waiting[k] = 1;
      ++r.counters.armed_past;
      restart_time = t;
      ws.integrator->Reset(t, ws.y.data());
      ++r.counters.restarts;
      continue;
    }
    if (armed_past >= 0 && ws.fired.empty()) {
      r.status = SimulationStatus::kGuardArmedPast;
      std::snprintf(ws.message, sizeof(ws.message),
                    "event '%s' of %s became active at t = %.9g with its function already past "
                    "zero (%.3g): foot scuffing or a fall, not an event (stride %d)",
                    m.events()[static_cast<size_t>(armed_past)].name.c_str(), m.name().c_str(), t,
                    ws.g_now[static_cast<size_t>(armed_past)], r.strides);
      break;
    }
    if (ws.fired.empty()) {
      // Rejected root: restart just here so the integrator does not trip over it again.
      restart_time = t;
      ws.integrator->Reset(t, ws.y.data());
      ++r.counters.restarts;
      continue;
    }

    bool stride_ended = false;
    if (!ws.ApplyFired(t, strides, sampling, o, r, &stride_ended)) break;
    if (stride_ended) {
      ++r.strides;
      stride_start = t;
      stride_steps0 += steps_in_stride();
      if (r.strides >= strides) {
        const int n = CompletedMessage(r.strides, t, ws.message, sizeof(ws.message));
        if (r.counters.armed_past > 0 && n > 0 && static_cast<size_t>(n) < sizeof(ws.message)) {
          std::snprintf(ws.message + n, sizeof(ws.message) - static_cast<size_t>(n),
                        "; %ld event%s armed past the guard and held until it returned (foot "
                        "scuffing ignored)",
                        r.counters.armed_past, r.counters.armed_past == 1 ? " was" : "s were");
        }
        break;
      }
    }
    restart_time = t;
    ws.Restart(t, o, stride_start);
    ++r.counters.restarts;
  }

  r.t_final = t;
  r.y_final.resize(ws.ny);
  for (int i = 0; i < ws.ny; ++i) r.y_final[i] = ws.y[static_cast<size_t>(i)];
  r.z_final.resize(ws.nz);
  for (int i = 0; i < ws.nz; ++i) r.z_final[i] = ws.z[static_cast<size_t>(i)];
  SimulationCounters after;
  ws.integrator->AddCounters(&after);
  r.counters.steps = after.steps - before.steps;
  r.counters.rhs_evals = after.rhs_evals - before.rhs_evals;
  r.counters.root_evals = after.root_evals - before.root_evals;
  r.message.assign(ws.message);
}

}  // namespace hybridgait
