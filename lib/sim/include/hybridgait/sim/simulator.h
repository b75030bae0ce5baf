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
// - an event that becomes active with g_i already past zero is not an event ("armed past": for a
//   walker, the swing foot below ground at the moment the guard is armed, i.e. foot scuffing or a
//   fall). By default (ArmedPastPolicy::kWait) the event stays disarmed until g_i has returned to
//   its pre-crossing side, so scuffing is ignored as Garcia et al. and Remy's models intend, and it
//   is counted in SimulationCounters::armed_past; with kStop the simulation stops with
//   SimulationStatus::kGuardArmedPast;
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

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/core/model.h"
#include "hybridgait/sim/simulator_options.h"

namespace hybridgait {

enum class SimulationStatus {
  kCompleted,           // the requested number of strides were completed
  kNoEventBeforeTMax,   // no stride-ending event within t_max of the stride's start (walker fell back)
  kMaxEvents,           // max_events events occurred
  kChatter,             // Zeno-like chatter: many events in a vanishing time window
  kGuardArmedPast,      // an event became active past zero, with ArmedPastPolicy::kStop
  kNonFiniteState,      // the flow or jump map produced a NaN or an infinity
  kIntegratorFailure,   // CVODE failed (too much work, error test failures, ...)
  kInterrupted,         // an interrupt was requested (SIGINT, SIGTERM; core/interrupt.h)
};
inline constexpr NamedValue<SimulationStatus> kSimulationStatusNames[] = {
    {SimulationStatus::kCompleted, "completed"},
    {SimulationStatus::kNoEventBeforeTMax, "no_event_before_t_max"},
    {SimulationStatus::kMaxEvents, "max_events"},
    {SimulationStatus::kChatter, "chatter"},
    {SimulationStatus::kGuardArmedPast, "guard_armed_past"},
    {SimulationStatus::kNonFiniteState, "non_finite_state"},
    {SimulationStatus::kIntegratorFailure, "integrator_failure"},
    {SimulationStatus::kInterrupted, "interrupted"},
};
HYBRIDGAIT_NAME_TABLE(SimulationStatus, kSimulationStatuses, "simulation status",
                      kSimulationStatusNames);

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
