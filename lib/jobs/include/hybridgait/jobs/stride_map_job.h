// The stride map as a description (StrideMapJob: the model inputs, the integrator, free and
// periodic states and strides), and the Floquet multipliers at a given state (FloquetJob), as
// the Python module's floquet() and Model stride methods take them: declared with fields
// (hybridgait/jobs/job_fields.h) like the jobs of jobs.h, so their keywords, types and messages
// are find-cycle's. The stride-map fields' declarations here are also find-cycle's (jobs.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hybridgait/cycles/cycle.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/jobs/field_kinds.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {

namespace field {
// The continuous states a stride map's unknowns are (its section's free states).
inline NamesField FreeStates() {
  return NamesField{Info("free",
                         "Continuous states the search varies, comma-separated (default: the "
                         "model's section)",
                         "", "NAMES", "theta"),
                    "state", "theta,theta_dot", "\"theta\", \"dtheta\""};
}
inline NamesField PeriodicStates() {
  return NamesField{Info("periodic",
                         "Continuous states that must be periodic, comma-separated (default: "
                         "the model's section)",
                         "", "NAMES", "theta"),
                    "state", "theta,theta_dot", "\"theta\", \"dtheta\""};
}
inline FlagField FixedPeriod() {
  return FlagField{Info("fixed_period",
                        "Where the section keeps the flow direction (e.g. every state free), "
                        "report the fixed-period monodromy's multiplier 1 along the flow "
                        "instead of the stride map's 0",
                        "false", "", "true")};
}
inline NumberField StridesPerMap() {
  return Num(option::kCycleStrides, std::to_string(StrideMapOptions{}.strides), "N");
}
// The periodicity formulation of a cycle search (find-cycle, continue, optimize), and its segments.
inline ChoiceField<Shooting> ShootingChoice() {
  return ChoiceField<Shooting>{
      Info("shooting",
           "Periodicity as one residual over the whole stride map (single, default) or the "
           "strides cut into segments, each start an unknown, continuity at every junction "
           "(multiple)",
           kShootings.Name(CycleOptions{}.shooting), "SHOOTING", "single"),
      kShootings};
}
inline NumberField Segments() { return Num(option::kSegments, "", "default one per stride", "N"); }
}  // namespace field

struct StrideMapJob {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::vector<std::string> free;      // empty: the model's section().free
  std::vector<std::string> periodic;  // empty: the model's section().periodic
  std::optional<long> strides;
  OptionPlaces places;
};

// Its fields (hybridgait/jobs/job_fields.h), in find-cycle's order.
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, StrideMapJob> {
  v(GroupField{"model"}, job.model);
  v(field::FreeStates(), job.free);
  v(field::PeriodicStates(), job.periodic);
  v(field::StridesPerMap(), job.strides, job.places);
  v(GroupField{"integrator"}, job.integrator);
}

// The stride map's options, each value checked as find-cycle checks it (the names by the map).
inline StrideMapOptions ResolveStrideMapJob(const StrideMapJob& job) {
  StrideMapOptions o;
  o.simulator = ResolveIntegratorFlags(job.integrator, SimulatorOptions{});
  if (!job.free.empty()) o.free_states = job.free;
  if (!job.periodic.empty()) o.periodic_states = job.periodic;
  o.strides = static_cast<int>(OptionValue(option::kCycleStrides, job.strides, o.strides, job.places));
  return o;
}

struct FloquetJob {
  StrideMapJob map;
  std::optional<FloquetMethod> floquet;  // unset: FloquetOptions' default (fd)
  bool fixed_period = false;
};

template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, FloquetJob> {
  v(GroupField{"model"}, job.map.model);
  v(ChoiceField<FloquetMethod>{
        field::Info("floquet",
                    "Floquet multipliers by central differences (fd, default) or exactly from "
                    "sensitivities and saltation matrices (exact)",
                    kFloquetMethods.Name(FloquetOptions{}.method), "METHOD", "fd"),
        kFloquetMethods},
    job.floquet);
  v(field::FixedPeriod(), job.fixed_period);
  v(field::FreeStates(), job.map.free);
  v(field::PeriodicStates(), job.map.periodic);
  v(field::StridesPerMap(), job.map.strides, job.map.places);
  v(GroupField{"integrator"}, job.map.integrator);
}

// FloquetOptions of the job (its stride map: ResolveStrideMapJob(job.map)).
inline FloquetOptions ResolveFloquetOptions(const FloquetJob& job) {
  FloquetOptions o;
  if (job.floquet) o.method = *job.floquet;
  if (job.fixed_period) o.flow_multiplier = FlowMultiplier::kFixedPeriod;
  return o;
}

}  // namespace hybridgait
