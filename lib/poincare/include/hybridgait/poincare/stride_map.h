// The stride map (Poincare return map) of a hybrid model.
//
// The Poincare section of a walker is the state just after the stride-ending jump map (docs/architecture.md).
// The stride map P takes a state y0 on that section, simulates one stride (or `strides` strides)
// with hybridgait::Simulator, and returns the state y1 on the section where the stride ends:
//
//   y1 = P(y0, z0, p).
//
// Coordinates on the section (Remy's OPTIM / PERIOD flags, chosen by name):
// - free states: the continuous states a limit-cycle search varies (its unknowns);
// - periodic states: the continuous states that must return to their value after a stride;
// - free parameters: parameters the search varies as well (each needs one extra equation, e.g. a
//   prescribed stride time; see hybridgait/cycles/cycle.h);
// - dependent states (HybridModel::section().dependent): functions of the other states on the
//   section, filled in by HybridModel::CompleteSection before every stride, so a search over the
//   free states is well posed. They may not be free. Each gives one trivial Floquet multiplier.
// - fixed states (HybridModel::section().fixed): not coordinates of the section (an excitation
//   clock, a position along level ground, an accumulated work); kept at their start value, never
//   free or periodic, and outside the monodromy matrix.
// - section coordinates: all states that are neither dependent nor fixed. Floquet multipliers are
//   computed on them (hybridgait/cycles/floquet.h), whatever the choice of free states.
// Stride outputs (HybridModel::outputs(): stride_time, step_length, speed, COT, ...) are computed
// for every application of the map, over all its strides.
// Defaults for free and periodic states come from the model's SectionSpec.
//
// A failed stride (the walker fell, no event before t_max, chatter, ...) is reported in
// StrideResult::status, never thrown.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/model.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: strides per stride map (find-cycle --strides) (OptionSpec:
// hybridgait/core/option_schema.h; the command line, the study reader and IsValid check them).
inline constexpr OptionSpec kCycleStrides{"strides", OptionType::kInteger, 1, 1000, false, "1",
                                          "a number of strides",
                                          "Strides per stride map (2: period two)"};
}  // namespace option

struct StrideMapOptions {
  // Integrator tolerances, t_max (per stride), max_events, ... of the simulator behind the map.
  SimulatorOptions simulator;
  // Strides per application of the map: 1 for period-one gaits, 2 to study a period-two gait as a
  // fixed point, and so on. Range 1..1000.
  int strides = 1;
  // Continuous states the search varies, by name. nullopt: the model's section().free.
  std::optional<std::vector<std::string>> free_states;
  // Continuous states that must be periodic, by name. nullopt: the model's section().periodic.
  std::optional<std::vector<std::string>> periodic_states;
  // Parameters the search varies, by name (default none).
  std::vector<std::string> free_parameters;

  // True if every option is in range (names are checked against the model by StrideMap's
  // constructor); otherwise false and *why names the option, its value, the valid range and the fix.
  bool IsValid(std::string* why) const;
};

// One application of the stride map.
struct StrideResult {
  SimulationStatus status = SimulationStatus::kCompleted;
  std::string message;     // the simulator's reason when the stride failed
  Eigen::VectorXd y_start;  // the start state, completed on the section (CompleteSection)
  Eigen::VectorXd z_start;
  Eigen::VectorXd p;        // parameters of the stride
  Eigen::VectorXd y_end;    // state just after the stride-ending jump map (on the section)
  Eigen::VectorXd z_end;
  double stride_time = 0;   // [model time] from y_start to y_end (all `strides` strides)
  // HybridModel::outputs() over all the strides of the application (outputs[0] = stride_time);
  // set when the stride completed.
  Eigen::VectorXd outputs;
  SimulationResult simulation;  // event log (time, y_minus, y_plus, z per event) and counters

  bool ok() const { return status == SimulationStatus::kCompleted; }
};

class StrideMap {
 public:
  // Resolves the names in `options` against the model. Throws UnknownName for an unknown state or
  // parameter name, InvalidArgument if !options.IsValid() or a dependent state is made free. The
  // model must outlive the map.
  explicit StrideMap(const HybridModel& model, StrideMapOptions options = {});
  ~StrideMap();
  StrideMap(const StrideMap&) = delete;
  StrideMap& operator=(const StrideMap&) = delete;

  const HybridModel& model() const { return model_; }
  const StrideMapOptions& options() const { return options_; }

  // Indices into y (continuous states) or p (parameters), in the order given by the options.
  const std::vector<int>& free_states() const { return free_states_; }
  const std::vector<int>& periodic_states() const { return periodic_states_; }
  const std::vector<int>& free_parameters() const { return free_parameters_; }
  const std::vector<int>& dependent_states() const { return dependent_states_; }
  const std::vector<int>& fixed_states() const { return fixed_states_; }
  // Neither dependent nor fixed: the coordinates of the monodromy matrix.
  const std::vector<int>& section_states() const { return section_states_; }

  // The unknowns of a search: x = [y(free_states); p(free_parameters)].
  int num_unknowns() const;
  std::vector<std::string> UnknownNames() const;
  Eigen::VectorXd Pack(const Eigen::Ref<const Eigen::VectorXd>& y,
                       const Eigen::Ref<const Eigen::VectorXd>& p) const;
  // Writes x into copies of y_base / p_base and completes the section: *y = CompleteSection(...).
  void Unpack(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& y_base,
              const Eigen::Ref<const Eigen::VectorXd>& z,
              const Eigen::Ref<const Eigen::VectorXd>& p_base, Eigen::VectorXd* y,
              Eigen::VectorXd* p) const;

  // y with its dependent coordinates put in agreement with the others (HybridModel::CompleteSection).
  Eigen::VectorXd Complete(const Eigen::Ref<const Eigen::VectorXd>& y,
                           const Eigen::Ref<const Eigen::VectorXd>& z,
                           const Eigen::Ref<const Eigen::VectorXd>& p) const;

  // One application of the map from y0 (completed first). Throws InvalidArgument on wrong sizes or
  // non-finite inputs; a failed stride is a status in *out. Reuses *out's storage.
  void Apply(const Eigen::Ref<const Eigen::VectorXd>& y0,
             const Eigen::Ref<const Eigen::VectorXd>& z0,
             const Eigen::Ref<const Eigen::VectorXd>& p, StrideResult* out);
  StrideResult Apply(const Eigen::Ref<const Eigen::VectorXd>& y0,
                     const Eigen::Ref<const Eigen::VectorXd>& z0,
                     const Eigen::Ref<const Eigen::VectorXd>& p);

  // Apply's two ends, for a caller that simulates the stride itself (StrideJacobian's one pass):
  // BeginStride checks the sizes and finiteness (InvalidArgument), completes y0 on the section into
  // out->y_start and sets z_start and p; if the completion is not finite it fills *out as a failed
  // stride (kNonFiniteState) and returns false. EndStride takes out->simulation (of `strides`
  // strides from out->y_start) into the status, message, end state, stride time and outputs.
  bool BeginStride(const Eigen::Ref<const Eigen::VectorXd>& y0,
                   const Eigen::Ref<const Eigen::VectorXd>& z0,
                   const Eigen::Ref<const Eigen::VectorXd>& p, StrideResult* out) const;
  void EndStride(StrideResult* out);

  // Strides simulated by this map so far (counting `strides` per Apply), and a reset.
  long strides_simulated() const { return strides_simulated_; }

  // The outputs of one stride (kSum ones from the model, ratios of them, stride_time =
  // ends.duration), HybridModel::outputs() order.
  static void OneStrideOutputs(const HybridModel& model, const StrideEnds& ends,
                               Eigen::VectorXd* outputs);
  // The stride outputs of a completed simulation of this map's model that started at y_start
  // (HybridModel::outputs() order): kSum outputs summed over its strides, then the kRatio ones.
  // One stride's outputs go through a buffer of the map's, sized on the first call (so neither
  // this nor Apply allocates after it); hence not const, like Apply.
  void ComputeOutputs(const Eigen::Ref<const Eigen::VectorXd>& y_start,
                      const Eigen::Ref<const Eigen::VectorXd>& z_start,
                      const Eigen::Ref<const Eigen::VectorXd>& p, const SimulationResult& sim,
                      Eigen::VectorXd* outputs);
  void reset_strides_simulated() { strides_simulated_ = 0; }

 private:
  const HybridModel& model_;
  StrideMapOptions options_;
  std::vector<int> free_states_, periodic_states_, free_parameters_, dependent_states_,
      fixed_states_, section_states_;
  Simulator simulator_;
  Eigen::VectorXd one_stride_outputs_;  // ComputeOutputs' scratch
  long strides_simulated_ = 0;
};

}  // namespace hybridgait
