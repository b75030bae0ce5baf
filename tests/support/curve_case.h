// A two-parameter bifurcation curve from a model's defaults, as the curve tests and benchmarks set
// it up: the bifurcation of `type` located on the branch in `second` (the one nearest `near`),
// then followed as `parameter` goes to `target`.
#pragma once

#include <string>

#include "hybridgait/continuation/bifurcation_curve.h"
#include "hybridgait/core/model.h"

namespace hybridgait {

struct CurveCase {
  BifurcationCurveOptions curve;
  ContinuationOptions continuation;
  BifurcationCurveSearch search;

  CurveCase(BifurcationType type, const std::string& parameter, const std::string& second,
            double target, double near, double residual_tolerance, double max_step) {
    curve.type = type;
    curve.parameter = parameter;
    curve.second = second;
    continuation.target = target;
    continuation.residual_tolerance = residual_tolerance;
    continuation.max_step = max_step;
    search.near = near;
  }

  // The curve from the model's default parameters, continuous and discrete state.
  BifurcationCurveResult Continue(const HybridModel& m) const {
    return ContinueBifurcationCurve(m, curve, m.DefaultParameters(), m.DefaultContinuousState(),
                                    m.DefaultDiscreteState(), continuation, search);
  }
};

}  // namespace hybridgait
