#include "hybridgait/scan/orbit_diagram.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "hybridgait/core/errors.h"
#include "hybridgait/scan/parallel.h"

namespace hybridgait {

bool OrbitDiagramOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = "orbit diagram: " + w;
    return false;
  };
  if (values.empty()) return fail("no parameter values; give at least one");
  const std::string too_many = GridSizeProblem(static_cast<double>(values.size()), max_points);
  if (!too_many.empty()) return fail(too_many);
  for (double v : values) {
    if (!std::isfinite(v)) return fail("a parameter value is not finite; give finite values");
  }
  if (transient_strides < 0 || transient_strides > 1000000) {
    return fail("transient_strides = " + std::to_string(transient_strides) +
                " is out of range; use 0 to 1000000");
  }
  if (recorded_strides < 1 || recorded_strides > 100000) {
    return fail("recorded_strides = " + std::to_string(recorded_strides) +
                " is out of range; use 1 to 100000");
  }
  if (!(tolerance > 0 && tolerance <= 1e-2)) {
    return fail("tolerance = " + NumberForMessage(tolerance) + " is out of range; use (0, 1e-2]");
  }
  const std::string too_long = GridWorkProblem(static_cast<double>(values.size()),
                                               static_cast<double>(transient_strides) + recorded_strides);
  if (!too_long.empty()) return fail(too_long);
  if (max_period < 1 || 2 * max_period > recorded_strides) {
    return fail("max_period = " + std::to_string(max_period) +
                " is out of range; use 1 to recorded_strides / 2 (" +
                std::to_string(recorded_strides / 2) + ")");
  }
  if (threads < 0 || threads > 1024) {
    return fail("threads = " + std::to_string(threads) + " is out of range; use 0 (all) to 1024");
  }
  return map.IsValid(why);
}

int DetectPeriod(const Eigen::MatrixXd& states, int max_period, double tolerance) {
  const Eigen::Index n = states.cols();
  for (int k = 1; k <= max_period && 2 * k <= n; ++k) {
    bool same = true;
    for (Eigen::Index c = 0; c + k < n && same; ++c) {
      for (Eigen::Index r = 0; r < states.rows() && same; ++r) {
        const double a = states(r, c), b = states(r, c + k);
        same = std::abs(a - b) <= tolerance * std::max(1.0, std::abs(a));
      }
    }
    if (same) return k;
  }
  return 0;
}

OrbitDiagramResult OrbitDiagram(const HybridModel& model, const Eigen::VectorXd& y0,
                                const Eigen::VectorXd& z0, const Eigen::VectorXd& p,
                                const OrbitDiagramOptions& options, const GridControl<OrbitDiagramPoint>& control,
                                const std::vector<OrbitDiagramPoint>* given) {
  std::string why;
  Require(options.IsValid(&why), why);
  const int k = model.parameters().IndexOf(options.parameter);
  StrideMapOptions map_options = options.map;
  map_options.strides = 1;
  const StrideMap probe(model, map_options);  // resolves names, checks the options once
  OrbitDiagramResult result;
  result.parameter = options.parameter;
  const std::vector<int>& coords = probe.section_states();
  for (int i : coords) result.coordinates.push_back(model.continuous_states()[i].name);
  for (int i = 0; i < model.ny(); ++i) result.state_names.push_back(model.continuous_states()[i].name);
  for (int i = 0; i < model.nz(); ++i) result.discrete_state_names.push_back(model.discrete_states()[i].name);
  const long n = static_cast<long>(options.values.size());
  for (double v : options.values) {  // every value in the model's domain, before any work
    Eigen::VectorXd pv = p;
    pv[k] = v;
    model.CheckParameters(pv.data());
  }
  result.points.resize(static_cast<size_t>(n));
  const bool resuming = !control.done.empty();
  Require(!resuming || (static_cast<long>(control.done.size()) == n && given != nullptr &&
                        static_cast<long>(given->size()) == n),
          "orbit diagram: the points to resume from do not match the " + std::to_string(n) + " values");
  std::mutex report_mutex;
  const int workers = options.follow ? 1 : WorkerCount(options.threads, n);
  std::vector<std::unique_ptr<StrideMap>> maps(static_cast<size_t>(workers));
  std::vector<long> strides(static_cast<size_t>(workers), 0);
  Eigen::VectorXd follow_y = y0, follow_z = z0;  // follow: the previous value's last state
  ParallelFor(n, workers, [&](int w, long i) {
    const bool done = resuming && control.done[static_cast<size_t>(i)];
    if (done) result.points[static_cast<size_t>(i)] = (*given)[static_cast<size_t>(i)];
    if (done || (!options.follow && control.mine && !control.mine(i))) {
      if (options.follow) {  // the next value starts where this one ended
        const OrbitDiagramPoint& pt = result.points[static_cast<size_t>(i)];
        const bool fell = pt.status == OrbitStatus::kFell;
        follow_y = fell ? y0 : pt.end_state;
        follow_z = fell ? z0 : pt.end_discrete_state;
      }
      return;
    }
    auto& map = maps[static_cast<size_t>(w)];
    if (!map) map = std::make_unique<StrideMap>(model, map_options);
    OrbitDiagramPoint& point = result.points[static_cast<size_t>(i)];
    point.value = options.values[static_cast<size_t>(i)];
    Eigen::VectorXd pv = p, y = options.follow ? follow_y : y0, z = options.follow ? follow_z : z0;
    pv[k] = point.value;
    const int total = options.transient_strides + options.recorded_strides;
    Eigen::MatrixXd recorded(static_cast<Eigen::Index>(coords.size()), options.recorded_strides);
    StrideResult r;
    for (int s = 0; s < total; ++s) {
      map->Apply(y, z, pv, &r);
      if (!r.ok()) {
        point.status = OrbitStatus::kFell;
        point.message = r.message;
        break;
      }
      ++point.strides;
      y = r.y_end;
      z = r.z_end;
      const int col = s - options.transient_strides;
      if (col >= 0) {
        for (size_t c = 0; c < coords.size(); ++c) recorded(static_cast<Eigen::Index>(c), col) = y[coords[c]];
      }
    }
    strides[static_cast<size_t>(w)] += point.strides;
    point.end_state = y;
    point.end_discrete_state = z;
    if (options.follow) {
      const bool fell = point.strides < total;
      follow_y = fell ? y0 : y;
      follow_z = fell ? z0 : z;
    }
    const int got = std::max(0, point.strides - options.transient_strides);
    point.states = recorded.leftCols(got);
    if (point.strides == total) {
      point.period = DetectPeriod(point.states, options.max_period, options.tolerance);
      point.status = point.period > 0 ? OrbitStatus::kPeriodic : OrbitStatus::kAperiodic;
    }
    if (control.on_point && (!control.mine || control.mine(i))) {
      std::lock_guard<std::mutex> lock(report_mutex);
      control.on_point(i, point);
    }
  });
  for (long s : strides) result.strides_simulated += s;
  return result;
}

}  // namespace hybridgait
