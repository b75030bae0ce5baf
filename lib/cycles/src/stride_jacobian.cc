#include "hybridgait/cycles/stride_jacobian.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

StrideJacobian::StrideJacobian(StrideMap& map, bool exact, double relative_step)
    : StrideJacobian(map, exact, relative_step, map.options().simulator) {}

StrideJacobian::StrideJacobian(StrideMap& map, bool exact, double relative_step,
                               const SimulatorOptions& sensitivity_options)
    : map_(map), exact_(exact), relative_step_(relative_step) {
  Require(relative_step_ > 0 && relative_step_ <= 1e-2,
          "StrideJacobian: relative_step = " + NumberForMessage(relative_step_) +
              " is out of range (0, 1e-2]");
  if (exact_) sensitivity_ = std::make_unique<StrideSensitivity>(map.model(), sensitivity_options);
}

StrideJacobian::~StrideJacobian() = default;

void StrideJacobian::Compute(const Eigen::Ref<const Eigen::VectorXd>& y_in,
                             const Eigen::Ref<const Eigen::VectorXd>& z,
                             const Eigen::Ref<const Eigen::VectorXd>& p,
                             const StrideResult& center, const std::vector<int>& states,
                             const std::vector<int>& params, StrideJacobianResult* out) {
  const HybridModel& model = map_.model();
  const int ny = model.ny(), no = model.num_outputs();
  const int ns = static_cast<int>(states.size());
  const int n = ns + static_cast<int>(params.size());
  out->ok = false;
  out->message.clear();
  out->dyend.setZero(ny, n);
  out->doutputs.setZero(no, n);
  out->dystart.setZero(ny, n);
  Require(center.ok(), "StrideJacobian::Compute: the center stride did not complete");
  const Eigen::VectorXd yin = y_in, zz = z, pp = p;

  Eigen::MatrixXd cj(ny, ny);
  Eigen::VectorXd yc(ny);
  model.CompleteSectionJacobian(yin.data(), zz.data(), pp.data(), yc.data(), cj.data());
  for (int c = 0; c < ns; ++c) out->dystart.col(c) = cj.col(states[static_cast<size_t>(c)]);

  bool outputs_done = false;
  if (exact_ && ns > 0) {
    if (!ExactStateColumns(yin, zz, pp, center, states, out)) return;
    outputs_done = map_.options().strides == 1;
  }
  // Central differences: state columns (unless exact) and every parameter column.
  for (int c = 0; c < n; ++c) {
    const bool is_state = c < ns;
    if (is_state && exact_ && outputs_done) continue;
    Eigen::VectorXd yp = yin, ym = yin, ppl = pp, pmi = pp;
    double h;
    std::string what;
    if (is_state) {
      const int i = states[static_cast<size_t>(c)];
      h = relative_step_ * std::max(1.0, std::abs(yin[i]));
      yp[i] += h;
      ym[i] -= h;
      what = "state '" + model.continuous_states()[i].name + "'";
    } else {
      const int i = params[static_cast<size_t>(c - ns)];
      h = relative_step_ * std::max(1.0, std::abs(pp[i]));
      ppl[i] += h;
      pmi[i] -= h;
      what = "parameter '" + model.parameters()[i].name + "'";
    }
    map_.Apply(yp, zz, ppl, &plus_);
    map_.Apply(ym, zz, pmi, &minus_);
    if (!plus_.ok() || !minus_.ok()) {
      out->message = "a stride of the finite-difference stencil (" + what + " +- " +
                     NumberForMessage(h, 3) + ") failed: " +
                     (plus_.ok() ? minus_.message : plus_.message);
      return;
    }
    out->doutputs.col(c) = (plus_.outputs - minus_.outputs) / (2 * h);
    if (!(is_state && exact_)) {
      out->dyend.col(c) = (plus_.y_end - minus_.y_end) / (2 * h);
      out->dystart.col(c) = (plus_.y_start - minus_.y_start) / (2 * h);
    }
  }
  if (!out->dyend.allFinite() || !out->doutputs.allFinite()) {
    out->message = "the stride-map derivatives are not finite";
    return;
  }
  out->ok = true;
}

bool StrideJacobian::ExactStateColumns(const Eigen::VectorXd& y_in, const Eigen::VectorXd& /*z*/,
                                       const Eigen::VectorXd& p, const StrideResult& center,
                                       const std::vector<int>& states, StrideJacobianResult* out) {
  const HybridModel& model = map_.model();
  const int ny = model.ny(), no = model.num_outputs();
  StrideDerivatives d;
  sensitivity_->Compute(center, &d);
  if (!d.ok) {
    out->message = d.message;
    return false;
  }
  const int ns = static_cast<int>(states.size());
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(ny, ns);  // d y_start / d y_in(states)
  for (int c = 0; c < ns; ++c) e.col(c) = out->dystart.col(c);
  out->dyend.leftCols(ns) = d.dyend_dystart * e;
  if (map_.options().strides != 1) return true;  // outputs by differences of the map

  // Outputs of the one stride as a function of its end points, differentiated by central
  // differences of the model's StrideOutputs (no simulation).
  const EventLog& log = center.simulation.events;
  const int last = log.size() - 1;
  Eigen::VectorXd ys = center.y_start, ym = log.y_minus(last), ye = log.y_plus(last);
  const Eigen::VectorXd zs = center.z_start, zm = log.z_minus(last), ze = log.z_plus(last);
  double T = center.stride_time;
  Eigen::VectorXd op(no), om(no);
  auto eval = [&](Eigen::VectorXd* o) {
    StrideMap::OneStrideOutputs(model,
                                {ys.data(), zs.data(), ym.data(), zm.data(), ye.data(), ze.data(),
                                 p.data(), T},
                                o);
  };
  auto partials = [&](Eigen::VectorXd* v) {
    Eigen::MatrixXd g(no, ny);
    for (int i = 0; i < ny; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs((*v)[i]));
      const double keep = (*v)[i];
      (*v)[i] = keep + h;
      eval(&op);
      (*v)[i] = keep - h;
      eval(&om);
      (*v)[i] = keep;
      g.col(i) = (op - om) / (2 * h);
    }
    return g;
  };
  const Eigen::MatrixXd gs = partials(&ys), gm = partials(&ym), ge = partials(&ye);
  const double ht = 1e-6 * std::max(1.0, std::abs(T));
  const double keep = T;
  T = keep + ht;
  eval(&op);
  T = keep - ht;
  eval(&om);
  T = keep;
  const Eigen::VectorXd gt = (op - om) / (2 * ht);
  out->doutputs.leftCols(ns) = gs * e + gm * (d.dyminus_dystart * e) +
                               ge * (d.dyend_dystart * e) + gt * (d.dtime_dystart * e);
  (void)y_in;
  return true;
}

}  // namespace hybridgait
