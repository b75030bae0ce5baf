#include "hybridgait/optimize/transversality.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

// Whether the event at log index k changed the state (a jump other than the identity).
bool ChangesState(const EventLog& log, int k) {
  return log.y_plus(k) != log.y_minus(k) || log.z_plus(k) != log.z_minus(k);
}

// rho of event `event` at (t, y) with the discrete state before its jump.
double Rate(const HybridModel& m, int event, double t, const Eigen::VectorXd& y,
            const Eigen::VectorXd& z, const Eigen::VectorXd& p, Eigen::VectorXd* f,
            Eigen::VectorXd* dgdy, Eigen::VectorXd* g, Eigen::VectorXd* gm) {
  m.FlowMap(t, y.data(), z.data(), p.data(), f->data());
  double value = 0;
  m.EventGradient(event, t, y.data(), z.data(), p.data(), &value, dgdy->data());
  const double ht = 1e-6 * (1.0 + std::abs(t));
  m.EventFunctions(t + ht, y.data(), z.data(), p.data(), g->data());
  m.EventFunctions(t - ht, y.data(), z.data(), p.data(), gm->data());
  const double dgdt = ((*g)[event] - (*gm)[event]) / (2 * ht);
  const double scale = dgdy->norm() * f->norm() + std::abs(dgdt);
  if (!(scale > 0)) return 0;
  return std::abs(dgdy->dot(*f) + dgdt) / scale;
}

}  // namespace

std::vector<EventCrossing> EventCrossings(const HybridModel& model, const EventLog& log,
                                          const Eigen::VectorXd& p) {
  std::vector<EventCrossing> out;
  Eigen::VectorXd f(model.ny()), dgdy(model.ny()), g(model.ne()), gm(model.ne());
  std::vector<int> seen(static_cast<size_t>(model.ne()), 0);
  for (int k = 0; k < log.size(); ++k) {
    const int e = log[k].event;
    const int occurrence = seen[static_cast<size_t>(e)]++;
    if (!ChangesState(log, k)) continue;
    EventCrossing c;
    c.index = k;
    c.event = e;
    c.occurrence = occurrence;
    c.time = log[k].time;
    c.rate = Rate(model, e, c.time, log.y_minus(k), log.z_minus(k), p, &f, &dgdy, &g, &gm);
    out.push_back(c);
  }
  return out;
}

EventCrossing SmallestCrossing(const HybridModel& model, const EventLog& log,
                               const Eigen::VectorXd& p) {
  EventCrossing best;
  best.rate = std::numeric_limits<double>::infinity();
  for (const EventCrossing& c : EventCrossings(model, log, p)) {
    if (c.rate < best.rate) best = c;
  }
  return best;
}

bool CrossingRate(StrideMap* map, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                  const Eigen::VectorXd& p, int event, int occurrence, StrideResult* work,
                  double* rate) {
  try {
    map->Apply(y, z, p, work);
  } catch (const InvalidArgument&) {
    return false;
  }
  if (!work->ok()) return false;
  for (const EventCrossing& c : EventCrossings(map->model(), work->simulation.events, p)) {
    if (c.event == event && c.occurrence == occurrence) {
      *rate = c.rate;
      return std::isfinite(c.rate);
    }
  }
  return false;
}

bool CrossingRateGradient(StrideMap* map, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                          const Eigen::VectorXd& p, const EventCrossing& c,
                          const std::vector<int>& states, const std::vector<int>& parameters,
                          double step, Eigen::VectorXd* d_states, Eigen::VectorXd* d_parameters,
                          std::string* why) {
  const HybridModel& m = map->model();
  StrideResult work;
  d_states->resize(static_cast<Eigen::Index>(states.size()));
  d_parameters->resize(static_cast<Eigen::Index>(parameters.size()));
  // Central difference in one coordinate v (of y or p) of step h.
  auto difference = [&](bool of_state, int i, double* d) {
    Eigen::VectorXd yy = y, pp = p;
    double& v = of_state ? yy[i] : pp[i];
    const double h = step * std::max(1.0, std::abs(v));
    const double v0 = v;
    double plus = 0, minus = 0;
    v = v0 + h;
    const bool ok_plus = CrossingRate(map, yy, z, pp, c.event, c.occurrence, &work, &plus);
    v = v0 - h;
    const bool ok_minus = CrossingRate(map, yy, z, pp, c.event, c.occurrence, &work, &minus);
    if (!ok_plus || !ok_minus) {
      *why = "the crossing of event '" + m.events()[static_cast<size_t>(c.event)].name +
             "' is lost when " + (of_state ? m.continuous_states() : m.parameters())[i].name +
             " moves by " + std::to_string(h);
      return false;
    }
    *d = (plus - minus) / (2 * h);
    return true;
  };
  for (size_t i = 0; i < states.size(); ++i) {
    if (!difference(true, states[i], &(*d_states)[static_cast<Eigen::Index>(i)])) return false;
  }
  for (size_t j = 0; j < parameters.size(); ++j) {
    if (!difference(false, parameters[j], &(*d_parameters)[static_cast<Eigen::Index>(j)])) {
      return false;
    }
  }
  return true;
}

}  // namespace hybridgait
