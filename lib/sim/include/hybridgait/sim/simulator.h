// The hybrid simulator: flow map integrated by SUNDIALS CVODE, jump set located by CVODE's
// rootfinding, jump map applied at every event, restart with CVodeReInit.
//
// One Simulator is made per (model, options) and reused for any number of simulations; CVODE memory
// and every work buffer are made once, in the constructor. After the first call that reaches a
// given size of event log and sample buffer, Simulate() performs no heap allocation.
//
// Event semantics (see README "Events"):
// - event i fires when its function g_i crosses zero in its declared direction while the event is
//   active (HybridModel::EventActive); an inactive event never fires;
// - an event that becomes active with g_i already past zero (a walker's swing foot below ground at
//   the moment the guard is armed: foot scuffing or a fall) is not an event: the simulation stops
//   with SimulationStatus::kGuardArmedPast;
// - a crossing located right at a restart point by an event whose function was zero there (the
//   post-impact state of a walker lies on its guard) is not an event;
// - events within simultaneous_time_tol of each other are applied together, in order of decreasing
//   EventSpec::priority, then increasing index, each jump map on the result of the previous one, and
//   are logged with simultaneous = true;
// - a stride ends with an event whose jump map says so; the simulation stops after the requested
//   number of strides, or when no stride-ending event comes within t_max of the stride's start, or at
//   max_events, or on Zeno-like chatter (chatter_events events within chatter_window).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"

namespace hybridgait {

enum class IntegratorMethod {
  kAdams,  // CVODE Adams-Moulton with the fixed-point nonlinear solver (non-stiff; default)
  kBdf,    // CVODE BDF with Newton and a dense linear solver (stiff models)
  kDopri5,  // explicit Dormand-Prince 5(4) with dense output (non-stiff, cheap right-hand sides)
};
const char* ToString(IntegratorMethod m);

struct SimulatorOptions {
  double rtol = 1e-10;  // relative tolerance of the integrator
  double atol = 1e-12;  // absolute tolerance, in the units of each state
  double max_step = 0;  // largest step [model time]; 0: no limit
  double t_max = 10;    // longest stride [model time], from the start of the stride
  int max_events = 10000;  // most events over one simulation
  long max_steps = 1000000;  // most integrator steps between two events
  IntegratorMethod method = IntegratorMethod::kAdams;
  // > 0: record samples every output_interval [model time] from CVODE's dense output, plus the
  // states just before and just after each event. 0: no samples.
  double output_interval = 0;
  // Events closer in time than this [model time] count as simultaneous.
  double simultaneous_time_tol = 1e-9;
  // |g| at most this counts as "on the guard": an event function this close to zero at a restart is
  // not an event until it moves away; one that is active and past zero by more than this at the
  // moment it becomes active is "armed past" (kGuardArmedPast). In the units of the event function.
  double guard_tol = 1e-9;
  // Chatter (Zeno) detection: chatter_events consecutive events within chatter_window [model time].
  // It must trigger before the flights between events fall below what the tolerances resolve (a
  // bouncing ball's apex below atol): at the defaults, a ball with restitution 0.5 is stopped about
  // 19 bounces in, 3 before CVODE would lose the next impact.
  int chatter_events = 5;
  double chatter_window = 1e-4;

  // True if every option is in range; otherwise false and *why names the option, its value, the
  // valid range and the fix.
  bool IsValid(std::string* why) const;
};

enum class SimulationStatus {
  kCompleted,           // the requested number of strides were completed
  kNoEventBeforeTMax,   // no stride-ending event within t_max of the stride's start (walker fell back)
  kMaxEvents,           // max_events events occurred
  kChatter,             // Zeno-like chatter: many events in a vanishing time window
  kGuardArmedPast,      // an event became active with its function already past zero (scuffing, fall)
  kNonFiniteState,      // the flow or jump map produced a NaN or an infinity
  kIntegratorFailure,   // CVODE failed (too much work, error test failures, ...)
};
const char* ToString(SimulationStatus s);  // "completed", "no_event_before_t_max", ...

struct EventRecord {
  int event = -1;            // index into HybridModel::events()
  double time = 0;           // from the start of the simulation
  int stride = 0;            // 0-based stride in which it occurred
  bool simultaneous = false;  // applied together with another event at the same time
  bool ends_stride = false;   // the jump map ended the stride
};

// Event log with flat storage for the pre- and post-event states, so that a reused log does not
// allocate.
class EventLog {
 public:
  int size() const { return static_cast<int>(records_.size()); }
  bool empty() const { return records_.empty(); }
  const EventRecord& operator[](int k) const { return records_[static_cast<size_t>(k)]; }
  Eigen::Map<const Eigen::VectorXd> y_minus(int k) const { return View(y_minus_, ny_, k); }
  Eigen::Map<const Eigen::VectorXd> y_plus(int k) const { return View(y_plus_, ny_, k); }
  Eigen::Map<const Eigen::VectorXd> z_minus(int k) const { return View(z_minus_, nz_, k); }
  Eigen::Map<const Eigen::VectorXd> z_plus(int k) const { return View(z_plus_, nz_, k); }
  int ny() const { return ny_; }
  int nz() const { return nz_; }

  // Used by the simulator.
  void Reset(int ny, int nz);  // clears, keeps capacity
  void Append(const EventRecord& record, const double* y_minus, const double* y_plus,
              const double* z_minus, const double* z_plus);
  void Reserve(int events);
  void set_simultaneous(int k) { records_[static_cast<size_t>(k)].simultaneous = true; }

 private:
  static Eigen::Map<const Eigen::VectorXd> View(const std::vector<double>& v, int n, int k) {
    return Eigen::Map<const Eigen::VectorXd>(v.data() + static_cast<size_t>(n) * k, n);
  }
  int ny_ = 0;
  int nz_ = 0;
  std::vector<EventRecord> records_;
  std::vector<double> y_minus_, y_plus_, z_minus_, z_plus_;
};

// Time samples: dense output at a fixed interval, plus both sides of every event.
class Samples {
 public:
  int size() const { return static_cast<int>(t_.size()); }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  double t(int k) const { return t_[static_cast<size_t>(k)]; }
  Eigen::Map<const Eigen::VectorXd> y(int k) const {
    return Eigen::Map<const Eigen::VectorXd>(y_.data() + static_cast<size_t>(ny_) * k, ny_);
  }
  Eigen::Map<const Eigen::VectorXd> z(int k) const {
    return Eigen::Map<const Eigen::VectorXd>(z_.data() + static_cast<size_t>(nz_) * k, nz_);
  }

  void Reset(int ny, int nz);  // clears, keeps capacity
  void Append(double t, const double* y, const double* z);

 private:
  int ny_ = 0;
  int nz_ = 0;
  std::vector<double> t_, y_, z_;
};

struct SimulationCounters {
  long steps = 0;        // integrator steps
  long rhs_evals = 0;    // flow-map evaluations by the integrator
  long root_evals = 0;   // event-function evaluations by the integrator
  long events = 0;       // events applied
  long restarts = 0;     // integrator restarts (CVodeReInit)
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kCompleted;
  std::string message;  // human-readable reason; names the event and time where relevant
  int strides = 0;      // strides completed
  double t_final = 0;   // time at which the simulation stopped
  Eigen::VectorXd y_final;  // state at t_final (after the last jump, if it stopped at an event)
  Eigen::VectorXd z_final;
  EventLog events;
  Samples samples;  // empty unless options.output_interval > 0
  SimulationCounters counters;
  SimulatorOptions options;  // the options it ran with

  bool ok() const { return status == SimulationStatus::kCompleted; }
  // Time at which stride k (0-based) ended; requires k < strides.
  double StrideEndTime(int k) const;
};

class Integrator;  // hybridgait/sim/integrator.h

class Simulator {
 public:
  // Throws InvalidArgument if !options.IsValid(). The model must outlive the simulator.
  explicit Simulator(const HybridModel& model, SimulatorOptions options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Simulates `strides` strides from time 0, state (y0, z0), parameters p. Writes into *result,
  // reusing its storage. Throws InvalidArgument on wrong sizes, non-finite inputs or strides < 1;
  // every numerical outcome is a status in *result.
  void Simulate(const Eigen::Ref<const Eigen::VectorXd>& y0,
                const Eigen::Ref<const Eigen::VectorXd>& z0,
                const Eigen::Ref<const Eigen::VectorXd>& p, int strides, SimulationResult* result);
  SimulationResult Simulate(const Eigen::Ref<const Eigen::VectorXd>& y0,
                            const Eigen::Ref<const Eigen::VectorXd>& z0,
                            const Eigen::Ref<const Eigen::VectorXd>& p, int strides = 1);

  const HybridModel& model() const { return model_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  struct Workspace;
  const HybridModel& model_;
  SimulatorOptions options_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace hybridgait
