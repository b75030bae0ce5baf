// How transversally a stride crosses its events: at an event k at time t_k with state y_minus,
// the normalized rate of its event function along the flow,
//
//   rho_k = |(dg/dy) f + dg/dt| / (|dg/dy| |f| + |dg/dt|)   (in [0, 1]),
//
// the cosine between the guard's gradient and the flow in (y, t). rho_k = 0 is grazing: the
// crossing is tangential, the saltation matrix's 1 / ((dg/dy) f) term (and with it the stride
// Jacobian and the largest Floquet multiplier) grows without bound, and beyond it the event is
// missed and the gait ceases to exist. Only events that change the state or the discrete state
// count (a sign change of an integrand's kink, whose jump is the identity, may graze harmlessly).
//
// The smallest rho over a stride is a constraint rho_min >= epsilon that keeps an optimizer away
// from that edge. Its derivatives with respect to the start state and the parameters need first
// derivatives only: here by central differences of single strides (the same crossing, identified
// by its event and occurrence, on each side), chained by the caller with the family's tangent.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {

struct EventCrossing {
  int index = -1;       // into the stride's event log
  int event = -1;       // HybridModel::events() index
  int occurrence = 0;   // the how-manieth crossing of this event in the stride (0-based)
  double time = 0;
  double rate = 0;      // rho in [0, 1]
};

// rho of every state-changing event of the event log `log` of a stride at parameters p (a
// StrideResult's simulation.events, or a CycleResult's events).
std::vector<EventCrossing> EventCrossings(const HybridModel& model, const EventLog& log,
                                          const Eigen::VectorXd& p);

// The crossing of smallest rho (index -1 and rate +inf when the log has none).
EventCrossing SmallestCrossing(const HybridModel& model, const EventLog& log,
                               const Eigen::VectorXd& p);

// rho of the crossing (event, occurrence) of the stride from (y, z, p); false when the stride
// fails or has no such crossing.
bool CrossingRate(StrideMap* map, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                  const Eigen::VectorXd& p, int event, int occurrence, StrideResult* work,
                  double* rate);

// The derivatives of the rate of the crossing `c` of the stride from (y, z, p) with respect to
// y(states[i]) into d_states[i] and to p(parameters[j]) into d_parameters[j], by central
// differences of relative step `step`. False (with *why) when a perturbed stride fails or loses
// the crossing (the crossing is about to vanish, or another event overtakes it).
bool CrossingRateGradient(StrideMap* map, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                          const Eigen::VectorXd& p, const EventCrossing& c,
                          const std::vector<int>& states, const std::vector<int>& parameters,
                          double step, Eigen::VectorXd* d_states, Eigen::VectorXd* d_parameters,
                          std::string* why);

}  // namespace hybridgait
