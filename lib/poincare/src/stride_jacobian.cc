#include "hybridgait/poincare/stride_jacobian.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

double ParameterScale(const Variable& v, double value) {
  const double size = std::max(std::abs(value), std::abs(v.default_value));
  if (size > 0 && std::isfinite(size)) return size;
  const double width = v.upper - v.lower;
  return std::isfinite(width) && width > 0 ? std::min(1.0, width) : 1.0;
}

StrideJacobian::StrideJacobian(StrideMap& map, bool exact, double relative_step)
    : StrideJacobian(map, exact, relative_step, map.options().simulator) {}

StrideJacobian::StrideJacobian(StrideMap& map, bool exact, double relative_step,
                               const SimulatorOptions& sensitivity_options)
    : map_(map),
      exact_(exact),
      relative_step_(relative_step),
      sensitivity_options_(sensitivity_options) {
  Require(relative_step_ > 0 && relative_step_ <= 1e-2,
          "StrideJacobian: relative_step = " + NumberForMessage(relative_step_) +
              " is out of range (0, 1e-2]");
}

StrideJacobian::~StrideJacobian() = default;

bool StrideJacobian::one_pass() const {
  return exact_ && sensitivity_options_.method == IntegratorMethod::kDopri5;
}

void StrideJacobian::EnsureSensitivity(const std::vector<int>& params) {
  if (!sensitivity_ || sensitivity_params_ != params) {
    sensitivity_ = std::make_unique<StrideSensitivity>(map_.model(), sensitivity_options_, params);
    sensitivity_params_ = params;
  }
}

const StrideDerivatives* StrideJacobian::DerivativesOf(const StrideResult& stride) const {
  const bool same = have_one_pass_ && stride.ok() && stride.y_start.size() == one_pass_y_.size() &&
                    stride.y_start == one_pass_y_ && stride.z_start.size() == one_pass_z_.size() &&
                    stride.z_start == one_pass_z_ && stride.p.size() == one_pass_p_.size() &&
                    stride.p == one_pass_p_;
  return same ? &one_pass_ : nullptr;
}

void StrideJacobian::Compute(const Eigen::Ref<const Eigen::VectorXd>& y_in,
                             const Eigen::Ref<const Eigen::VectorXd>& z,
                             const Eigen::Ref<const Eigen::VectorXd>& p,
                             const StrideResult& center, const std::vector<int>& states,
                             const std::vector<int>& params, StrideJacobianResult* out) {
  Columns(y_in, z, p, center, states, params, nullptr, out);
}

void StrideJacobian::ApplyAndCompute(const Eigen::Ref<const Eigen::VectorXd>& y_in,
                                     const Eigen::Ref<const Eigen::VectorXd>& z,
                                     const Eigen::Ref<const Eigen::VectorXd>& p,
                                     const std::vector<int>& states,
                                     const std::vector<int>& params, StrideResult* stride,
                                     StrideJacobianResult* out) {
  auto failed = [&] {
    out->ok = false;
    out->message = "the stride failed (" + std::string(ToString(stride->status)) +
                   "): " + stride->message;
  };
  if (!one_pass()) {
    map_.Apply(y_in, z, p, stride);
    if (!stride->ok()) return failed();
    Compute(y_in, z, p, *stride, states, params, out);
    return;
  }
  // As StrideMap::Apply, with the simulation of the stride and its sensitivities in between.
  have_one_pass_ = false;
  if (!map_.BeginStride(y_in, z, p, stride)) return failed();
  EnsureSensitivity(params);
  const int strides = map_.options().strides;
  sensitivity_->SimulateWithDerivatives(stride->y_start, z, p, strides, &stride->simulation,
                                        &one_pass_);
  one_pass_strides_ += strides;
  map_.EndStride(stride);
  if (!stride->ok()) return failed();
  one_pass_y_ = stride->y_start;
  one_pass_z_ = stride->z_start;
  one_pass_p_ = stride->p;
  have_one_pass_ = one_pass_.ok;
  Columns(y_in, z, p, *stride, states, params, &one_pass_, out);
}

void StrideJacobian::Columns(const Eigen::Ref<const Eigen::VectorXd>& y_in,
                             const Eigen::Ref<const Eigen::VectorXd>& z,
                             const Eigen::Ref<const Eigen::VectorXd>& p,
                             const StrideResult& center, const std::vector<int>& states,
                             const std::vector<int>& params, const StrideDerivatives* given,
                             StrideJacobianResult* out) {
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

  // d y_start / d [y_in(states); p(params)]: the section's completion.
  Eigen::MatrixXd cj(ny, ny);
  Eigen::VectorXd yc(ny), ya(ny), yb(ny);
  model.CompleteSectionJacobian(yin.data(), zz.data(), pp.data(), yc.data(), cj.data());
  for (int c = 0; c < ns; ++c) out->dystart.col(c) = cj.col(states[static_cast<size_t>(c)]);
  for (int c = ns; c < n; ++c) {
    const int k = params[static_cast<size_t>(c - ns)];
    const double h = 1e-6 * std::max(1.0, std::abs(pp[k]));
    Eigen::VectorXd pa = pp, pb = pp;
    pa[k] += h;
    pb[k] -= h;
    model.CompleteSection(yin.data(), zz.data(), pa.data(), ya.data());
    model.CompleteSection(yin.data(), zz.data(), pb.data(), yb.data());
    out->dystart.col(c) = (ya - yb) / (2 * h);
  }

  if (exact_) {
    const StrideDerivatives* d = given;
    if (d == nullptr) {
      EnsureSensitivity(params);
      sensitivity_->Compute(center, &two_pass_);
      d = &two_pass_;
    }
    if (!d->ok) {
      out->message = d->message;
      return;
    }
    ExactColumns(pp, center, *d, params, out);
    if (map_.options().strides == 1) {
      out->ok = out->dyend.allFinite() && out->doutputs.allFinite();
      if (!out->ok) out->message = "the stride-map derivatives are not finite";
      return;
    }
  }
  // Central differences of the stride map: every column, or (exact, several strides per map)
  // the outputs only.
  for (int c = 0; c < n; ++c) {
    const bool is_state = c < ns;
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
      // The optimal central-difference step for a map computed to about rtol: h ~ rtol^(1/3)
      // (truncation h^2 against noise rtol / h) on the parameter's own scale, e.g. 4.6e-4 for a
      // parameter of size 1 at rtol 1e-10 and 5.6e-6 for the actuated biped's hip_offset, 0.012
      // (a step of max(1, |p|) rtol^(1/3) there is 4% of the parameter).
      const int i = params[static_cast<size_t>(c - ns)];
      h = std::cbrt(map_.options().simulator.rtol) * ParameterScale(model.parameters()[i], pp[i]);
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
    if (!exact_) out->dyend.col(c) = (plus_.y_end - minus_.y_end) / (2 * h);
  }
  if (!out->dyend.allFinite() || !out->doutputs.allFinite()) {
    out->message = "the stride-map derivatives are not finite";
    return;
  }
  out->ok = true;
}

void StrideJacobian::ExactColumns(const Eigen::VectorXd& p, const StrideResult& center,
                                  const StrideDerivatives& d, const std::vector<int>& params,
                                  StrideJacobianResult* out) {
  const HybridModel& model = map_.model();
  const int no = model.num_outputs();
  const int n = static_cast<int>(out->dystart.cols());
  const int np = static_cast<int>(params.size()), ns = n - np;
  // With respect to the inputs: through y_start (every column) and, for the parameter columns,
  // the parameters' own effect on the stride.
  const Eigen::MatrixXd& e = out->dystart;  // d y_start / d inputs
  out->dyend = d.dyend_dystart * e;
  Eigen::MatrixXd dyminus = d.dyminus_dystart * e;
  Eigen::RowVectorXd dtime = d.dtime_dystart * e;
  out->dyend.rightCols(np) += d.dyend_dp;
  dyminus.rightCols(np) += d.dyminus_dp;
  dtime.tail(np) += d.dtime_dp;
  if (map_.options().strides != 1) return;  // outputs by differences of the map

  // Outputs of the one stride as a function of its end points and of p, differentiated by
  // central differences of the model's StrideOutputs (no simulation), then the chain rule.
  const EventLog& log = center.simulation.events;
  const int last = log.size() - 1;
  Eigen::VectorXd ys = center.y_start, ym = log.y_minus(last), ye = log.y_plus(last), pv = p;
  const Eigen::VectorXd zs = center.z_start, zm = log.z_minus(last), ze = log.z_plus(last);
  double T = center.stride_time;
  Eigen::VectorXd op(no), om(no);
  auto eval = [&](Eigen::VectorXd* o) {
    StrideMap::OneStrideOutputs(
        model, {ys.data(), zs.data(), ym.data(), zm.data(), ye.data(), ze.data(), pv.data(), T},
        o);
  };
  auto diff = [&](double* v) {
    const double keep = *v, h = 1e-6 * std::max(1.0, std::abs(keep));
    *v = keep + h;
    eval(&op);
    *v = keep - h;
    eval(&om);
    *v = keep;
    return Eigen::VectorXd((op - om) / (2 * h));
  };
  auto partials = [&](Eigen::VectorXd* v) {
    Eigen::MatrixXd g(no, v->size());
    for (int i = 0; i < v->size(); ++i) g.col(i) = diff(&(*v)[i]);
    return g;
  };
  const Eigen::MatrixXd gs = partials(&ys), gm = partials(&ym), ge = partials(&ye);
  const Eigen::VectorXd gt = diff(&T);
  out->doutputs = gs * e + gm * dyminus + ge * out->dyend + gt * dtime;
  for (int c = 0; c < np; ++c) out->doutputs.col(ns + c) += diff(&pv[params[static_cast<size_t>(c)]]);
}

}  // namespace hybridgait
