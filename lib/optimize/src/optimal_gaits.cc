#include "hybridgait/optimize/optimal_gaits.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

int OptimalGaitsResult::succeeded() const {
  return static_cast<int>(std::count_if(points.begin(), points.end(),
                                        [](const OptimalGaitPoint& q) { return q.succeeded; }));
}

bool OptimalGaitSucceeded(const OptimizeResult& r) {
  return (r.status == OptimizeStatus::kOptimized || r.status == OptimizeStatus::kNotImproved) &&
         r.cycle.converged() && std::isfinite(r.final_objective) &&
         r.final_values.size() == static_cast<Eigen::Index>(r.varied.size());
}

OptimalGaitsResult OptimalGaits(const HybridModel& model,
                                const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                                const Eigen::Ref<const Eigen::VectorXd>& z,
                                const Eigen::Ref<const Eigen::VectorXd>& p,
                                const OptimizeOptions& options, const OptimalGaitsAlong& along,
                                const OptimalGaitsCallback& progress) {
  Require(along.values.size() >= 2, [&] {
    return "optimal gaits along '" + along.param + "' need at least two values, got " +
           std::to_string(along.values.size()) + "; give n >= 2 (or a longer list)";
  });
  const bool bound = along.param == kAlongMaxMultiplier;
  const Layout& parameters = model.parameters();
  int swept = -1;
  if (!bound) {
    swept = parameters.IndexOf(along.param, "model " + model.name());  // UnknownName lists them
    Require(std::find(options.vary.begin(), options.vary.end(), along.param) == options.vary.end(),
            [&] {
              return "'" + along.param + "' is both varied and swept; sweep a parameter that is "
                     "not in vary, or remove it from vary";
            });
  }
  for (const double v : along.values) {
    std::string why;
    if (bound) {
      Require(option::kMaxMultiplier.Accepts(v), [&] {
        return "the bound " + NumberForMessage(v) + " along max_multiplier is outside " +
               option::kMaxMultiplier.RangeText() + "; give positive bounds";
      });
    } else {
      Require(parameters[swept].InBounds(v, &why), [&] {
        return "the value " + NumberForMessage(v) + " of '" + along.param + "' is out of its " +
               "range: " + why + "; give values within it";
      });
    }
  }

  OptimalGaitsResult out;
  out.param = along.param;
  Eigen::VectorXd p_start = p, y_start = y_guess, z_start = z;
  OptimizeOptions o = options;
  int last = -1;  // the last point that succeeded
  const int n = static_cast<int>(along.values.size());
  for (int k = 0; k < n; ++k) {
    OptimalGaitPoint point;
    point.value = along.values[static_cast<size_t>(k)];
    point.warm_start = last;
    Eigen::VectorXd pk = p_start;
    if (bound) {
      o.max_multiplier = point.value;
    } else {
      pk[swept] = point.value;
    }
    point.result = Optimize(model, y_start, z_start, pk, o, {});
    point.succeeded = OptimalGaitSucceeded(point.result);
    const OptimizeResult& r = point.result;
    // The first value's box, whatever the warm starts (the defaults are around the start values).
    if (k == 0 && r.bounds.size() == o.vary.size()) o.bounds = r.bounds;
    if (point.succeeded) {
      last = k;
      p_start = r.cycle.parameters.size() == p.size() ? r.cycle.parameters : pk;
      const std::vector<int> varied = parameters.IndicesOf(o.vary);
      for (size_t i = 0; i < varied.size(); ++i) {
        p_start[varied[i]] = r.final_values[static_cast<Eigen::Index>(i)];
      }
      y_start = r.cycle.state;
      z_start = r.cycle.discrete_state;
    }
    out.points.push_back(std::move(point));
    if (progress) progress(k, n, out.points.back());
  }
  return out;
}

}  // namespace hybridgait
