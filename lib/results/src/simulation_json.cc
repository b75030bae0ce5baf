#include "hybridgait/results/simulation_json.h"

#include "event_json.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/text/csv.h"

namespace hybridgait {

Json SimulationToJson(const HybridModel& model, const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& y0,
                      const Eigen::Ref<const Eigen::VectorXd>& z0, int strides_requested,
                      const SimulationResult& result) {
  const Layout& ys = model.continuous_states();
  const Layout& zs = model.discrete_states();
  Json out;
  out["model"] = model.name();
  out["parameters"] = NamedValues(model.parameters(), p);
  out["initial_state"] = NamedValues(ys, y0);
  out["initial_discrete_state"] = NamedValues(zs, z0);
  out["status"] = ToString(result.status);
  out["strides"] = result.strides;
  out["strides_requested"] = strides_requested;
  out["t_final"] = JsonNumber(result.t_final);
  Json events = Json::array();
  const EventLog& log = result.events;
  for (int k = 0; k < log.size(); ++k) {
    const EventRecord& r = log[k];
    Json e = EventToJson(model, r);
    e["stride"] = r.stride;
    e["simultaneous"] = r.simultaneous;
    e["ends_stride"] = r.ends_stride;
    e["y_minus"] = NamedValues(ys, log.y_minus(k));
    e["y_plus"] = NamedValues(ys, log.y_plus(k));
    e["z_minus"] = NamedValues(zs, log.z_minus(k));
    e["z_plus"] = NamedValues(zs, log.z_plus(k));
    events.push_back(std::move(e));
  }
  out["events"] = std::move(events);
  // y_final is empty only if the simulator never ran; keep the field with nulls then.
  out["final_state"] = result.y_final.size() == ys.size()
                           ? NamedValues(ys, result.y_final)
                           : NamedValues(ys, Eigen::VectorXd::Constant(ys.size(), NAN));
  out["final_discrete_state"] = result.z_final.size() == zs.size()
                                    ? NamedValues(zs, result.z_final)
                                    : NamedValues(zs, Eigen::VectorXd::Constant(zs.size(), NAN));
  const SimulationCounters& c = result.counters;
  out["counters"] = {{"steps", c.steps},
                     {"rhs_evals", c.rhs_evals},
                     {"root_evals", c.root_evals},
                     {"events", c.events},
                     {"restarts", c.restarts},
                     {"armed_past", c.armed_past}};
  const SimulatorOptions& o = result.options;
  out["options"] = {{"rtol", o.rtol},
                    {"atol", o.atol},
                    {"t_max", o.t_max},
                    {"max_events", o.max_events},
                    {"output_interval", o.output_interval},
                    {"method", ToString(o.method)}};
  out["message"] = result.message;
  return out;
}

std::vector<std::string> SampleColumns(const HybridModel& model) {
  std::vector<std::string> columns{"t"};
  for (const Layout* layout : {&model.continuous_states(), &model.discrete_states()}) {
    for (const std::string& name : layout->Names()) {
      Require(name != "t", "SampleColumns: model " + model.name() + " has a " + layout->kind() +
                               " named 't', which clashes with the time column");
      columns.push_back(name);
    }
  }
  return columns;
}

Eigen::MatrixXd SampleMatrix(const Samples& samples) {
  Eigen::MatrixXd m(samples.size(), 1 + samples.ny() + samples.nz());
  for (int k = 0; k < samples.size(); ++k) {
    m(k, 0) = samples.t(k);
    m.row(k).segment(1, samples.ny()) = samples.y(k).transpose();
    m.row(k).segment(1 + samples.ny(), samples.nz()) = samples.z(k).transpose();
  }
  return m;
}

void WriteSamplesCsv(const std::string& path, const HybridModel& model, const Samples& samples) {
  Require(samples.size() > 0, "cannot write '" + path +
                                  "': the simulation recorded no samples; simulate with a "
                                  "positive SimulatorOptions::output_interval");
  Require(samples.ny() == model.ny() && samples.nz() == model.nz(),
          "WriteSamplesCsv: samples do not match model " + model.name());
  WriteCsvFile(path, SampleColumns(model), SampleMatrix(samples));
}

}  // namespace hybridgait
