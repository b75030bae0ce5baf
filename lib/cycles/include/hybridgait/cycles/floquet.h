// Floquet multipliers of a limit cycle: eigenvalues of the monodromy matrix of the stride map.
//
// The monodromy matrix is taken on the section coordinates (StrideMap::section_states(): every
// continuous state that is not a dependent coordinate of the section), at a start state y that is
// completed on the section first:
//   M = d y_end / d y_start restricted to section coordinates, y_start = CompleteSection(y).
// Two methods:
// - kFiniteDifference ("fd"): central differences of the stride map, one pair of strides per
//   section coordinate, step h_i = relative_step * max(1, |y_i|). Accuracy about 1e-8..1e-9 at
//   rtol 1e-10 (sundials notes: a step near 1e-6 is best).
// - kExact ("exact"): CVODES forward sensitivities plus saltation matrices
//   (hybridgait/poincare/stride_derivatives.h), reduced to the section coordinates with
//   HybridModel::CompleteSectionJacobian. Accurate to about sensitivity_rtol.
//
// All ny multipliers are reported: the eigenvalues of M, plus one trivial multiplier 0 per
// dependent coordinate of the section (kSectionDependent). Where the section coordinates contain the
// direction of the flow f at y (the section does not remove it: e.g. every state is free), the
// stride map is constant along the flow (a start further along the orbit reaches the same event
// state: M f = 0), and for a walker whose stride starts just after the impact its image lies on the
// post-impact (guard) surface; M then has one trivial multiplier 0, with eigenvector f, marked
// kFlowDirection. That is the multiplier Remy's framework reports as 0 with all states free. With
// FlowMultiplier::kFixedPeriod, M is instead converted to the classical fixed-period monodromy
// matrix M - f_end dT/dy, whose multiplier along the flow is 1 (Floquet theory); the non-trivial
// multipliers are the same in both. max_abs and stable consider non-trivial multipliers only:
// stable = every non-trivial multiplier lies strictly inside the unit circle.
#pragma once

#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {

enum class FloquetMethod {
  kFiniteDifference,  // "fd"
  kExact,             // "exact"
};
inline constexpr NamedValue<FloquetMethod> kFloquetMethodNames[] = {
    {FloquetMethod::kFiniteDifference, "fd"},
    {FloquetMethod::kExact, "exact"},
};
HYBRIDGAIT_NAME_TABLE(FloquetMethod, kFloquetMethods, "Floquet method", kFloquetMethodNames);
// Throws UnknownName "unknown Floquet method 'x'; known: fd, exact".
inline FloquetMethod ParseFloquetMethod(std::string_view name) {
  return kFloquetMethods.Parse(name);
}

// How the multiplier along the flow is reported where the section coordinates contain the flow.
enum class FlowMultiplier {
  kStrideMap,    // "stride_map": the stride map's own multiplier, 0 (the default)
  kFixedPeriod,  // "fixed_period": the fixed-period monodromy's classical 1
};
inline constexpr NamedValue<FlowMultiplier> kFlowMultiplierNames[] = {
    {FlowMultiplier::kStrideMap, "stride_map"},
    {FlowMultiplier::kFixedPeriod, "fixed_period"},
};
HYBRIDGAIT_NAME_TABLE(FlowMultiplier, kFlowMultipliers, "flow multiplier convention",
                      kFlowMultiplierNames);

struct FloquetOptions {
  FloquetMethod method = FloquetMethod::kFiniteDifference;
  // fd: relative central-difference step (h_i = relative_step * max(1, |y_i|)). Range (0, 1e-2].
  double relative_step = 1e-6;
  // exact: relative and absolute tolerances of the CVODES sensitivity integration; 0 means those of
  // the stride map's simulator. The event is located again on this integration's trajectory, so
  // the multipliers' error follows these (about 4e-11 at 1e-12 on the rimless wheel) and not the
  // simulator's rtol.
  double sensitivity_rtol = 1e-12;
  double sensitivity_atol = 1e-14;
  FlowMultiplier flow_multiplier = FlowMultiplier::kStrideMap;

  bool IsValid(std::string* why) const;
};

enum class MultiplierKind {
  kNonTrivial,        // a multiplier of the gait
  kSectionDependent,  // 0: a dependent coordinate of the section
  kFlowDirection,     // 0 (or 1, fixed period): along the flow, where the section keeps it
};
inline constexpr NamedValue<MultiplierKind> kMultiplierKindNames[] = {
    {MultiplierKind::kNonTrivial, "non_trivial"},
    {MultiplierKind::kSectionDependent, "section_dependent"},
    {MultiplierKind::kFlowDirection, "flow_direction"},
};
HYBRIDGAIT_NAME_TABLE(MultiplierKind, kMultiplierKinds, "multiplier kind", kMultiplierKindNames);

struct FloquetMultiplier {
  std::complex<double> value;
  MultiplierKind kind = MultiplierKind::kNonTrivial;
  double abs() const { return std::abs(value); }
  bool trivial() const { return kind != MultiplierKind::kNonTrivial; }
};

enum class FloquetStatus {
  kOk,
  kStrideFailed,       // a stride of the difference stencil or at y failed (e.g. the walker fell)
  kSensitivityFailed,  // CVODES failed on a flow segment, or an event was grazing
  kNonFinite,          // the monodromy matrix is not finite
};
inline constexpr NamedValue<FloquetStatus> kFloquetStatusNames[] = {
    {FloquetStatus::kOk, "ok"},
    {FloquetStatus::kStrideFailed, "stride_failed"},
    {FloquetStatus::kSensitivityFailed, "sensitivity_failed"},
    {FloquetStatus::kNonFinite, "non_finite"},
};
HYBRIDGAIT_NAME_TABLE(FloquetStatus, kFloquetStatuses, "Floquet status", kFloquetStatusNames);

struct FloquetResult {
  FloquetStatus status = FloquetStatus::kOk;
  std::string message;
  FloquetMethod method = FloquetMethod::kFiniteDifference;
  FlowMultiplier flow_multiplier = FlowMultiplier::kStrideMap;  // the convention used
  std::vector<std::string> coordinates;  // names of the section coordinates (rows/cols of monodromy)
  Eigen::MatrixXd monodromy;             // on the section coordinates (see above)
  Eigen::RowVectorXd stride_time_gradient;  // dT/dy on the section coordinates
  // All ny multipliers: non-trivial first, by decreasing modulus, then the trivial ones.
  std::vector<FloquetMultiplier> multipliers;
  double max_abs = std::numeric_limits<double>::quiet_NaN();  // largest non-trivial modulus
  bool stable = false;
  long strides_simulated = 0;
  // Exact: integration steps of the sensitivities, 0 when they came with the stride (the one-pass
  // derivatives of an exact-Jacobian search's last point, at the same tolerances).
  long sensitivity_steps = 0;
  bool ok() const { return status == FloquetStatus::kOk; }
  // The non-trivial multipliers only, by decreasing modulus.
  std::vector<std::complex<double>> NonTrivial() const;
};

class StrideSensitivity;
struct StrideDerivatives;

// Reusable Floquet computation on one stride map: the sensitivity integrator of the exact method
// (its CVODES or Dormand-Prince memory) is made on the first exact call and kept for the next ones
// with the same tolerances, as a cycle search or a continuation computes multipliers again and
// again. Not thread-safe; one per thread. `map` must outlive it.
// The simulator options the exact method integrates the sensitivities with: the map's, with
// options.sensitivity_rtol / sensitivity_atol where they are set.
SimulatorOptions FloquetSensitivityOptions(const SimulatorOptions& simulator,
                                           const FloquetOptions& options);

class FloquetCalculator {
 public:
  explicit FloquetCalculator(StrideMap& map);
  ~FloquetCalculator();
  FloquetCalculator(const FloquetCalculator&) = delete;
  FloquetCalculator& operator=(const FloquetCalculator&) = delete;

  // As ComputeFloquet. `base`, if not null, is a stride the caller already simulated; it is used
  // instead of simulating the stride from y again when it is that stride (completed, from exactly
  // map.Complete(y, z, p), z and p: the map is deterministic, so the result is the same bit for
  // bit), and ignored otherwise.
  // `base_derivatives`, if not null, are exact derivatives of `base` with respect to its start
  // state (StrideSensitivity's, e.g. from the one-pass integration of an exact-Jacobian search,
  // StrideJacobian::DerivativesOf) at the tolerances FloquetSensitivityOptions gives: with
  // FloquetMethod::kExact and `base` used, the multipliers come from them without integrating
  // anything.
  FloquetResult Compute(const Eigen::Ref<const Eigen::VectorXd>& y,
                        const Eigen::Ref<const Eigen::VectorXd>& z,
                        const Eigen::Ref<const Eigen::VectorXd>& p,
                        const FloquetOptions& options = {}, const StrideResult* base = nullptr,
                        const StrideDerivatives* base_derivatives = nullptr);

 private:
  StrideMap& map_;
  std::unique_ptr<StrideSensitivity> sensitivity_;
  double sensitivity_rtol_ = 0, sensitivity_atol_ = 0;  // what sensitivity_ was made with
  StrideResult base_, plus_, minus_;
};

// Floquet multipliers of `map` at y (normally a fixed point from FindCycle), discrete state z and
// parameters p. Throws InvalidArgument on wrong sizes or invalid options; numerical failures are a
// status in the result. One-shot: FloquetCalculator(map).Compute(y, z, p, options).
FloquetResult ComputeFloquet(StrideMap& map, const Eigen::Ref<const Eigen::VectorXd>& y,
                             const Eigen::Ref<const Eigen::VectorXd>& z,
                             const Eigen::Ref<const Eigen::VectorXd>& p,
                             const FloquetOptions& options = {});

}  // namespace hybridgait
