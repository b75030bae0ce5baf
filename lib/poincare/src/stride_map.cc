#include "hybridgait/poincare/stride_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"

namespace hybridgait {

bool StrideMapOptions::IsValid(std::string* why) const {
  std::string reason;
  if (!simulator.IsValid(&reason)) {
    reason = "simulator: " + reason;
  } else if (ValidOption(option::kCycleStrides, strides, &reason)) {
    return true;
  }
  if (why) *why = reason;
  return false;
}

namespace {

// The messages are built only on failure: this runs three times for every application of the map.
void CheckSize(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* what,
               const HybridModel& model) {
  Require(v.size() == n, [&] {
    return std::string(what) + " has " + std::to_string(v.size()) + " entries but model " +
           model.name() + " has " + std::to_string(n) + "; give one value per entry of its layout";
  });
  Require(v.allFinite(), [&] {
    return std::string(what) + " for model " + model.name() + " is not finite; give finite values";
  });
}

}  // namespace

StrideMap::StrideMap(const HybridModel& model, StrideMapOptions options)
    : model_(model),
      options_(std::move(options)),
      simulator_(model, [&] {
        std::string why;
        if (!options_.IsValid(&why)) throw InvalidArgument("StrideMapOptions: " + why);
        return options_.simulator;
      }()) {
  const std::string owner = "model " + model_.name();
  const SectionSpec& s = model_.section();
  free_states_ = model_.continuous_states().IndicesOf(
      options_.free_states ? *options_.free_states : s.free, owner);
  periodic_states_ = model_.continuous_states().IndicesOf(
      options_.periodic_states ? *options_.periodic_states : s.periodic, owner);
  free_parameters_ = model_.parameters().IndicesOf(options_.free_parameters, owner);
  dependent_states_ = model_.continuous_states().IndicesOf(s.dependent, owner);
  fixed_states_ = model_.continuous_states().IndicesOf(s.fixed, owner);
  auto contains = [](const std::vector<int>& v, int i) {
    return std::find(v.begin(), v.end(), i) != v.end();
  };
  for (const std::vector<int>* chosen : {&free_states_, &periodic_states_}) {
    for (int i : *chosen) {
      Require(!contains(fixed_states_, i),
              "state '" + model_.continuous_states()[i].name + "' of " + owner +
                  " cannot be " + (chosen == &free_states_ ? "free" : "periodic") +
                  ": it is a fixed state of the section (" + JoinNames(s.fixed) +
                  "), not a coordinate of it; remove it from the " +
                  (chosen == &free_states_ ? "free" : "periodic") + " states");
    }
  }
  for (int i : free_states_) {
    Require(std::find(dependent_states_.begin(), dependent_states_.end(), i) ==
                dependent_states_.end(),
            "state '" + model_.continuous_states()[i].name + "' of " + owner +
                " cannot be free: it is a dependent coordinate of the section (" +
                JoinNames(s.dependent) + "), computed from the others by CompleteSection; " +
                "remove it from the free states");
  }
  for (int i = 0; i < model_.ny(); ++i) {
    if (!contains(dependent_states_, i) && !contains(fixed_states_, i)) section_states_.push_back(i);
  }
}

StrideMap::~StrideMap() = default;

int StrideMap::num_unknowns() const {
  return static_cast<int>(free_states_.size() + free_parameters_.size());
}

std::vector<std::string> StrideMap::UnknownNames() const {
  std::vector<std::string> names;
  for (int i : free_states_) names.push_back(model_.continuous_states()[i].name);
  for (int i : free_parameters_) names.push_back(model_.parameters()[i].name);
  return names;
}

Eigen::VectorXd StrideMap::Pack(const Eigen::Ref<const Eigen::VectorXd>& y,
                                const Eigen::Ref<const Eigen::VectorXd>& p) const {
  Require(y.size() == model_.ny() && p.size() == model_.np(),
          "StrideMap::Pack: y and p must have " + std::to_string(model_.ny()) + " and " +
              std::to_string(model_.np()) + " entries for model " + model_.name());
  Eigen::VectorXd x(num_unknowns());
  int k = 0;
  for (int i : free_states_) x[k++] = y[i];
  for (int i : free_parameters_) x[k++] = p[i];
  return x;
}

void StrideMap::Unpack(const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& y_base,
                       const Eigen::Ref<const Eigen::VectorXd>& z,
                       const Eigen::Ref<const Eigen::VectorXd>& p_base, Eigen::VectorXd* y,
                       Eigen::VectorXd* p) const {
  Require(x.size() == num_unknowns(), "StrideMap::Unpack: x has " + std::to_string(x.size()) +
                                          " entries; the map has " +
                                          std::to_string(num_unknowns()) + " unknowns");
  Eigen::VectorXd yb = y_base;  // y_base may alias *y
  *p = p_base;
  int k = 0;
  for (int i : free_states_) yb[i] = x[k++];
  for (int i : free_parameters_) (*p)[i] = x[k++];
  y->resize(model_.ny());
  model_.CompleteSection(yb.data(), z.data(), p->data(), y->data());
}

Eigen::VectorXd StrideMap::Complete(const Eigen::Ref<const Eigen::VectorXd>& y,
                                    const Eigen::Ref<const Eigen::VectorXd>& z,
                                    const Eigen::Ref<const Eigen::VectorXd>& p) const {
  CheckSize(y, model_.ny(), "continuous state", model_);
  CheckSize(z, model_.nz(), "discrete state", model_);
  CheckSize(p, model_.np(), "parameter vector", model_);
  Eigen::VectorXd out(model_.ny());
  model_.CompleteSection(y.data(), z.data(), p.data(), out.data());
  return out;
}

bool StrideMap::BeginStride(const Eigen::Ref<const Eigen::VectorXd>& y0,
                            const Eigen::Ref<const Eigen::VectorXd>& z0,
                            const Eigen::Ref<const Eigen::VectorXd>& p, StrideResult* out) const {
  CheckSize(y0, model_.ny(), "continuous state", model_);
  CheckSize(z0, model_.nz(), "discrete state", model_);
  CheckSize(p, model_.np(), "parameter vector", model_);
  out->y_start.resize(model_.ny());
  model_.CompleteSection(y0.data(), z0.data(), p.data(), out->y_start.data());
  out->z_start = z0;
  out->p = p;
  if (out->y_start.allFinite()) return true;
  out->outputs.resize(0);
  // CompleteSection of a wild guess can leave the domain (e.g. a square root of a negative).
  out->status = SimulationStatus::kNonFiniteState;
  out->message = "completing the section of model " + model_.name() +
                 " gave a non-finite state; the start state is outside the model's domain";
  out->y_end = out->y_start;
  out->z_end = z0;
  out->stride_time = 0;
  return false;
}

void StrideMap::EndStride(StrideResult* out) {
  const SimulationResult& sim = out->simulation;
  out->status = sim.status;
  out->message = sim.message;
  out->y_end = sim.y_final;
  out->z_end = sim.z_final;
  out->stride_time = sim.t_final;
  if (!sim.ok()) {
    out->outputs.resize(0);
    return;
  }
  // Into the outputs of the last application (same size: no allocation).
  ComputeOutputs(out->y_start, out->z_start, out->p, sim, &out->outputs);
}

void StrideMap::Apply(const Eigen::Ref<const Eigen::VectorXd>& y0,
                      const Eigen::Ref<const Eigen::VectorXd>& z0,
                      const Eigen::Ref<const Eigen::VectorXd>& p, StrideResult* out) {
  if (!BeginStride(y0, z0, p, out)) return;
  simulator_.Simulate(out->y_start, z0, p, options_.strides, &out->simulation);
  strides_simulated_ += options_.strides;
  EndStride(out);
}

namespace {

void FillRatios(const HybridModel& model, Eigen::VectorXd* outputs) {
  const std::vector<OutputSpec>& specs = model.outputs();
  for (int i = 0; i < outputs->size(); ++i) {
    const OutputSpec& o = specs[static_cast<size_t>(i)];
    if (o.combine != OutputSpec::Combine::kRatio) continue;
    const double den = (*outputs)[model.OutputIndex(o.denominator)];
    const bool defined = o.positive_denominator ? den > 0 : den != 0;
    (*outputs)[i] = defined ? (*outputs)[model.OutputIndex(o.numerator)] / den
                            : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

void StrideMap::OneStrideOutputs(const HybridModel& model, const StrideEnds& ends,
                                 Eigen::VectorXd* outputs) {
  outputs->setZero(model.num_outputs());
  model.StrideOutputs(ends, outputs->data());
  (*outputs)[0] = ends.duration;
  FillRatios(model, outputs);
}

void StrideMap::ComputeOutputs(const Eigen::Ref<const Eigen::VectorXd>& y_start,
                               const Eigen::Ref<const Eigen::VectorXd>& z_start,
                               const Eigen::Ref<const Eigen::VectorXd>& p,
                               const SimulationResult& sim, Eigen::VectorXd* outputs) {
  const HybridModel& model = model_;
  const std::vector<OutputSpec>& specs = model.outputs();
  const int n = model.num_outputs();
  outputs->setZero(n);
  // One stride's outputs: the map's buffer, sized once (this runs for every stride of a search).
  Eigen::VectorXd& one = one_stride_outputs_;
  one.resize(n);
  // Each stride runs from the state after the previous stride-ending event (or the start) to the
  // state after its own.
  const double* ys = y_start.data();
  const double* zs = z_start.data();
  double t_start = 0;
  const EventLog& log = sim.events;
  for (int k = 0; k < log.size(); ++k) {
    if (!log[k].ends_stride) continue;
    const StrideEnds ends{ys, zs, log.y_minus(k).data(), log.z_minus(k).data(),
                          log.y_plus(k).data(), log.z_plus(k).data(), p.data(),
                          log[k].time - t_start};
    OneStrideOutputs(model, ends, &one);
    for (int i = 0; i < n; ++i) {
      if (specs[static_cast<size_t>(i)].combine == OutputSpec::Combine::kSum) (*outputs)[i] += one[i];
    }
    ys = ends.y_end;
    zs = ends.z_end;
    t_start = log[k].time;
  }
  FillRatios(model, outputs);
}

StrideResult StrideMap::Apply(const Eigen::Ref<const Eigen::VectorXd>& y0,
                              const Eigen::Ref<const Eigen::VectorXd>& z0,
                              const Eigen::Ref<const Eigen::VectorXd>& p) {
  StrideResult r;
  Apply(y0, z0, p, &r);
  return r;
}

}  // namespace hybridgait
