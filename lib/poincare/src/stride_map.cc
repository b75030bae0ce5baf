#include "hybridgait/poincare/stride_map.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

bool StrideMapOptions::IsValid(std::string* why) const {
  std::string reason;
  if (!simulator.IsValid(&reason)) {
    reason = "simulator: " + reason;
  } else if (strides < 1 || strides > 1000) {
    reason = "strides = " + std::to_string(strides) +
             " is out of range; give 1..1000 strides per application of the map";
  } else {
    return true;
  }
  if (why) *why = reason;
  return false;
}

namespace {

void CheckSize(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* what,
               const HybridModel& model) {
  Require(v.size() == n, std::string(what) + " has " + std::to_string(v.size()) +
                             " entries but model " + model.name() + " has " + std::to_string(n) +
                             "; give one value per entry of its layout");
  Require(v.allFinite(), std::string(what) + " for model " + model.name() +
                             " is not finite; give finite values");
}

}  // namespace

StrideMap::StrideMap(const HybridModel& model, StrideMapOptions options)
    : model_(model),
      options_(std::move(options)),
      simulator_(model, [&] {
        std::string why;
        Require(options_.IsValid(&why), "StrideMapOptions: " + why);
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
  for (int i : free_states_) {
    Require(std::find(dependent_states_.begin(), dependent_states_.end(), i) ==
                dependent_states_.end(),
            "state '" + model_.continuous_states()[i].name + "' of " + owner +
                " cannot be free: it is a dependent coordinate of the section (" +
                JoinNames(s.dependent) + "), computed from the others by CompleteSection; " +
                "remove it from the free states");
  }
  for (int i = 0; i < model_.ny(); ++i) {
    if (std::find(dependent_states_.begin(), dependent_states_.end(), i) ==
        dependent_states_.end()) {
      section_states_.push_back(i);
    }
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

void StrideMap::Apply(const Eigen::Ref<const Eigen::VectorXd>& y0,
                      const Eigen::Ref<const Eigen::VectorXd>& z0,
                      const Eigen::Ref<const Eigen::VectorXd>& p, StrideResult* out) {
  CheckSize(y0, model_.ny(), "continuous state", model_);
  CheckSize(z0, model_.nz(), "discrete state", model_);
  CheckSize(p, model_.np(), "parameter vector", model_);
  out->y_start.resize(model_.ny());
  model_.CompleteSection(y0.data(), z0.data(), p.data(), out->y_start.data());
  out->z_start = z0;
  out->p = p;
  out->stride_length.reset();
  if (!out->y_start.allFinite()) {
    // CompleteSection of a wild guess can leave the domain (e.g. a square root of a negative).
    out->status = SimulationStatus::kNonFiniteState;
    out->message = "completing the section of model " + model_.name() +
                   " gave a non-finite state; the start state is outside the model's domain";
    out->y_end = out->y_start;
    out->z_end = z0;
    out->stride_time = 0;
    return;
  }
  simulator_.Simulate(out->y_start, z0, p, options_.strides, &out->simulation);
  strides_simulated_ += options_.strides;
  const SimulationResult& sim = out->simulation;
  out->status = sim.status;
  out->message = sim.message;
  out->y_end = sim.y_final;
  out->z_end = sim.z_final;
  out->stride_time = sim.t_final;
  if (!sim.ok()) return;
  // Stride length: sum over the stride-ending events of the model's StrideLength(y_minus).
  double length = 0;
  bool defined = true;
  for (int k = 0; k < sim.events.size() && defined; ++k) {
    if (!sim.events[k].ends_stride) continue;
    const std::optional<double> l =
        model_.StrideLength(sim.events.y_minus(k).data(), sim.events.z_minus(k).data(), p.data());
    if (l) {
      length += *l;
    } else {
      defined = false;
    }
  }
  if (defined) out->stride_length = length;
}

StrideResult StrideMap::Apply(const Eigen::Ref<const Eigen::VectorXd>& y0,
                              const Eigen::Ref<const Eigen::VectorXd>& z0,
                              const Eigen::Ref<const Eigen::VectorXd>& p) {
  StrideResult r;
  Apply(y0, z0, p, &r);
  return r;
}

}  // namespace hybridgait
