// The documents of a two-parameter bifurcation curve (ContinueBifurcationCurve): the `curve` JSON
// (README, `hybridgait curve`) and a CSV with one row per point.
#pragma once

#include <string>

#include <Eigen/Core>

#include "hybridgait/continuation/bifurcation_curve.h"
#include "hybridgait/core/model.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// `parameters`: all of the model's parameters at the start (p1 and p2 at their start values).
// Fields: model, type, parameter, second, parameters, start {values, state, multipliers}, points
// [{values {p1, p2}, kappa (Neimark-Sacker only), state, outputs, multipliers, normal_form,
// residual, arclength}], codim2 [{type, values, index, bracket}], counters, status, message.
Json CurveToJson(const HybridModel& model, const Eigen::VectorXd& parameters,
                 const BifurcationCurveResult& curve);

// Columns: index, p1, p2, [kappa,] every state, every stride output, abs_mu_1 ... abs_mu_n,
// normal_form.
std::string CurveToCsv(const BifurcationCurveResult& curve);

}  // namespace hybridgait
