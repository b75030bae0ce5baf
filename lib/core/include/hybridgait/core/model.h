// The hybrid-model interface: flow map, jump set and jump map of a legged system.
//
// A model is immutable: parameters are passed in at every call as a plain array p in the order of
// parameters(), so one model object serves any number of simulators and threads. Continuous states
// y, discrete states z and parameters p are plain arrays in the order of their layouts.
//
// Conventions (docs/model_authors_guide.md):
// - flow map:  dy/dt = f(t, y, z, p);
// - jump set:  one event function g_i(t, y, z, p) per event, with a crossing direction; event i
//   fires when g_i crosses zero in its direction while the event is active. An inactive event can
//   never fire (Remy's framework returns -1 for disarmed guards; here activity is explicit).
// - jump map:  (y_minus, z_minus) -> (y_plus, z_plus), plus whether the stride ends with this event.
// - Poincare section of a walker: the state just after the stride-ending jump map.
//
// Models are written once, as templates on the scalar type, by deriving from ModelImpl<> below;
// the double versions serve the simulator, the ceres::Jet versions give exact Jacobians of flow map,
// event functions and jump map from the same code.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/layout.h"
#include "hybridgait/core/name_table.h"

namespace hybridgait {

// Direction of a zero crossing that fires an event.
enum class Direction : int {
  kFalling = -1,  // g goes from positive to negative
  kEither = 0,    // any sign change
  kRising = 1,    // g goes from negative to positive (Remy's framework convention)
};
// As a model file writes them (an event's `direction`), in the order its messages list them.
inline constexpr NamedValue<Direction> kDirectionNames[] = {
    {Direction::kRising, "rising"},
    {Direction::kFalling, "falling"},
    {Direction::kEither, "either"},
};
inline constexpr NameTable<Direction> kDirections{"direction", kDirectionNames};
const char* ToString(Direction d);  // kDirections' name

struct EventSpec {
  std::string name;  // e.g. "heelstrike", "touchdown_front"
  Direction direction = Direction::kRising;
  // Events that fire at the same time (within SimulatorOptions::simultaneous_time_tol) are applied
  // in order of decreasing priority, then increasing index.
  int priority = 0;
  std::string description;
};

// Default choice of free and periodic coordinates on the Poincare section (Remy's OPTIM and PERIOD
// flags, by name), and the coordinates that the section fixes as functions of the others.
struct SectionSpec {
  // Continuous states that the limit-cycle search varies by default.
  std::vector<std::string> free;
  // Continuous states that must return to their value after one stride by default.
  std::vector<std::string> periodic;
  // Continuous states that are functions of the other states on the section (for the simplest
  // walker: phi = 2 theta and dphi = (1 - cos 2 theta) dtheta). HybridModel::CompleteSection
  // computes them; each contributes one trivial (zero) Floquet multiplier.
  std::vector<std::string> dependent;
  std::string description;  // e.g. "just after heelstrike"
  // Continuous states that are not coordinates of the section at all: the section's own clock
  // (an excitation phase reset by the stride-ending jump), positions along level ground that do
  // not feed back into the dynamics, and accumulators such as positive actuator work. They are
  // never free nor periodic, keep the value they are given at the start of a stride, and are left
  // out of the monodromy matrix (no Floquet multiplier). Stride outputs use their increments.
  std::vector<std::string> fixed = {};
};

// A named quantity of one application of the stride map: printed by find-cycle, written as a
// column by continuation, prescribed by extra equations of a cycle search, minimized by optimize.
// `stride_time` is declared by every model (HybridModel adds it first); a model declares the rest.
struct OutputSpec {
  enum class Combine {
    kSum,    // an extensive quantity (distance, work): the sum over the strides of the map;
             // HybridModel::StrideOutputs computes it per stride
    kRatio,  // numerator / denominator of two kSum outputs (speed, cost of transport), each
             // summed over the strides first; the model does not compute it
  };
  std::string name;  // e.g. "step_length", "COT"
  std::string unit;
  std::string description;
  Combine combine = Combine::kSum;
  std::string numerator, denominator;  // kRatio only: names of kSum outputs
  // kRatio only: defined only where the denominator is positive (NaN elsewhere), as a cost of
  // transport is for a gait that moves forward.
  bool positive_denominator = false;
};

// One stride, from the state just after the previous stride-ending event (or the start) to the
// state just after its own stride-ending event, for HybridModel::StrideOutputs.
struct StrideEnds {
  const double* y_start;  // start of the stride
  const double* z_start;
  const double* y_minus;  // just before the stride-ending event
  const double* z_minus;
  const double* y_end;    // just after it (on the section)
  const double* z_end;
  const double* p;
  double duration;  // [model time]
};

// The outputs of a walker that declares its stride length: step_length (summed over the strides)
// and speed = step_length / stride_time. Its StrideOutputs sets values[1], the step length.
std::vector<OutputSpec> WalkerOutputs(const std::string& length_unit,
                                      const std::string& speed_unit);

class HybridModel {
 public:
  virtual ~HybridModel() = default;
  HybridModel(const HybridModel&) = delete;
  HybridModel& operator=(const HybridModel&) = delete;

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  const Layout& continuous_states() const { return y_layout_; }
  const Layout& discrete_states() const { return z_layout_; }
  const Layout& parameters() const { return p_layout_; }
  const std::vector<EventSpec>& events() const { return events_; }
  const SectionSpec& section() const { return section_; }
  // Stride outputs: stride_time first, then the model's own (see OutputSpec).
  const std::vector<OutputSpec>& outputs() const { return outputs_; }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  // Index of the output named `name`; throws UnknownName listing the known outputs.
  int OutputIndex(const std::string& name) const;
  bool HasOutput(const std::string& name) const;
  int ny() const { return y_layout_.size(); }
  int nz() const { return z_layout_.size(); }
  int np() const { return p_layout_.size(); }
  int ne() const { return static_cast<int>(events_.size()); }
  // Index of the event named `name`; throws UnknownName listing the known events.
  int EventIndex(const std::string& name) const;

  // Default initial state (on the Poincare section for walkers) and parameters.
  virtual Eigen::VectorXd DefaultContinuousState() const { return y_layout_.Defaults(); }
  virtual Eigen::VectorXd DefaultDiscreteState() const { return z_layout_.Defaults(); }
  Eigen::VectorXd DefaultParameters() const { return p_layout_.Defaults(); }

  // Throws InvalidArgument naming the parameter, its value and its range if p lies outside the
  // model's domain: every parameter must be finite and within the bounds of its layout entry
  // (Variable::lower / upper); a model may override this to add conditions that involve several
  // parameters (calling HybridModel::CheckParameters first).
  virtual void CheckParameters(const double* p) const;

  // ---- Hot path (double). No allocation, no logging, no exceptions. ----
  virtual void FlowMap(double t, const double* y, const double* z, const double* p,
                       double* dydt) const = 0;
  // Raw values of all ne() event functions (whether active or not).
  virtual void EventFunctions(double t, const double* y, const double* z, const double* p,
                              double* g) const = 0;
  // Whether event `event` may fire in this state. Must not depend on y through a quantity that
  // changes during a jump only (activity is re-evaluated continuously).
  virtual bool EventActive(int event, double t, const double* y, const double* z,
                           const double* p) const = 0;
  // Jump map of event `event`. Returns true if the stride ends with this event.
  virtual bool JumpMap(int event, double t, const double* y_minus, const double* z_minus,
                       const double* p, double* y_plus, double* z_plus) const = 0;
  // Puts the section's dependent coordinates of y (SectionSpec::dependent) in agreement with the
  // others. y_out may alias y_in. The default copies.
  virtual void CompleteSection(const double* y_in, const double* z, const double* p,
                               double* y_out) const = 0;

  // The flow map as a plain function of (t, y) with z and p bound, for an explicit integrator's
  // right-hand side: one call per evaluation instead of a call through FlowMap's virtual table
  // behind the integrator's own callback. `binding` is a FlowBinding whose model is this one; the
  // function computes exactly what FlowMap does and returns 0. nullptr (the default) if the
  // model has none; ModelImpl provides it.
  struct FlowBinding {
    const HybridModel* model = nullptr;
    const double* z = nullptr;
    const double* p = nullptr;
  };
  using BoundFlowFunction = int (*)(double t, const double* y, double* dydt, void* binding);
  virtual BoundFlowFunction BoundFlow() const { return nullptr; }

  // ---- Exact derivatives w.r.t. y (from the templated model code through ceres::Jet). ----
  // Matrices are column-major ny x ny. Also write the value.
  virtual void FlowJacobian(double t, const double* y, const double* z, const double* p,
                            double* dydt, double* dfdy) const = 0;
  virtual void EventGradient(int event, double t, const double* y, const double* z,
                             const double* p, double* g, double* dgdy) const = 0;
  virtual bool JumpJacobian(int event, double t, const double* y_minus, const double* z_minus,
                            const double* p, double* y_plus, double* z_plus,
                            double* dyplus_dyminus) const = 0;
  virtual void CompleteSectionJacobian(const double* y_in, const double* z, const double* p,
                                       double* y_out, double* dyout_dyin) const = 0;

  // ---- Optional outputs (nullopt where the model does not define them). ----
  // Total mechanical energy (for invariant checks of passive models).
  virtual std::optional<double> MechanicalEnergy(const double* /*y*/, const double* /*z*/,
                                                 const double* /*p*/) const {
    return std::nullopt;
  }
  // The kSum outputs of one stride, values[k] for outputs()[k] (k >= 1; values[0], the stride
  // time, and the kRatio entries are filled in by the caller). Not on the hot path: called once
  // per stride by the stride map. The default (no outputs of its own) does nothing.
  virtual void StrideOutputs(const StrideEnds& /*stride*/, double* /*values*/) const {}

 protected:
  // `outputs`: the model's own stride outputs (stride_time is added in front).
  HybridModel(std::string name, std::string description, Layout y, Layout z, Layout p,
              std::vector<EventSpec> events, SectionSpec section,
              std::vector<OutputSpec> outputs = {});

 private:
  std::string name_;
  std::string description_;
  Layout y_layout_;
  Layout z_layout_;
  Layout p_layout_;
  std::vector<EventSpec> events_;
  SectionSpec section_;
  std::vector<OutputSpec> outputs_;
};

}  // namespace hybridgait
