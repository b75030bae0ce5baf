#include "hybridgait/cycles/floquet.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

#include "hybridgait/core/errors.h"
#include "hybridgait/poincare/stride_derivatives.h"

namespace hybridgait {
bool FloquetOptions::IsValid(std::string* why) const {
  std::string reason;
  if (!(relative_step > 0 && relative_step <= 1e-2)) {
    reason = "relative_step = " + NumberForMessage(relative_step, 3) +
             " is out of range (0, 1e-2]; 1e-6 is best at rtol 1e-10";
  } else if (!(sensitivity_rtol >= 0 && sensitivity_rtol < 1)) {
    reason = "sensitivity_rtol = " + NumberForMessage(sensitivity_rtol, 3) +
             " is out of range [0, 1); 0 uses the simulator's rtol";
  } else if (!(sensitivity_atol >= 0 && std::isfinite(sensitivity_atol))) {
    reason = "sensitivity_atol = " + NumberForMessage(sensitivity_atol, 3) +
             " must be finite and >= 0; 0 uses the simulator's atol";
  } else {
    return true;
  }
  if (why) *why = reason;
  return false;
}

std::vector<std::complex<double>> FloquetResult::NonTrivial() const {
  std::vector<std::complex<double>> v;
  for (const FloquetMultiplier& m : multipliers) {
    if (!m.trivial()) v.push_back(m.value);
  }
  return v;
}

SimulatorOptions FloquetSensitivityOptions(const SimulatorOptions& simulator,
                                           const FloquetOptions& options) {
  SimulatorOptions so = simulator;
  if (options.sensitivity_rtol > 0) so.rtol = options.sensitivity_rtol;
  if (options.sensitivity_atol > 0) so.atol = options.sensitivity_atol;
  return so;
}

FloquetCalculator::FloquetCalculator(StrideMap& map) : map_(map) {}

FloquetCalculator::~FloquetCalculator() = default;

FloquetResult ComputeFloquet(StrideMap& map, const Eigen::Ref<const Eigen::VectorXd>& y,
                             const Eigen::Ref<const Eigen::VectorXd>& z,
                             const Eigen::Ref<const Eigen::VectorXd>& p,
                             const FloquetOptions& options) {
  FloquetCalculator calculator(map);
  return calculator.Compute(y, z, p, options);
}

FloquetResult FloquetCalculator::Compute(const Eigen::Ref<const Eigen::VectorXd>& y,
                                         const Eigen::Ref<const Eigen::VectorXd>& z,
                                         const Eigen::Ref<const Eigen::VectorXd>& p,
                                         const FloquetOptions& options,
                                         const StrideResult* given_base,
                                         const StrideDerivatives* base_derivatives) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgument("FloquetOptions: " + why);
  StrideMap& map = map_;
  const HybridModel& model = map.model();
  const long strides_before = map.strides_simulated();
  FloquetResult r;
  r.method = options.method;
  r.flow_multiplier = options.flow_multiplier;
  const std::vector<int>& sec = map.section_states();
  const int n = static_cast<int>(sec.size());
  const int ny = model.ny();
  for (int i : sec) r.coordinates.push_back(model.continuous_states()[i].name);

  const Eigen::VectorXd y0 = map.Complete(y, z, p);  // checks sizes
  // map.Apply(y0) would start from map.Complete(y0): the given stride is this one if it started
  // there (with the same z and p).
  const bool reuse = given_base != nullptr && given_base->ok() &&
                     given_base->y_start.size() == y0.size() &&
                     given_base->y_start == map.Complete(y0, z, p) &&
                     given_base->z_start.size() == z.size() && given_base->z_start == z &&
                     given_base->p.size() == p.size() && given_base->p == p;
  if (!reuse) map.Apply(y0, z, p, &base_);
  const StrideResult& base = reuse ? *given_base : base_;
  auto finish = [&](FloquetStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    r.strides_simulated = map.strides_simulated() - strides_before;
    return r;
  };
  if (!base.ok()) {
    return finish(FloquetStatus::kStrideFailed,
                  "the stride from the cycle state failed: " + base.message);
  }

  Eigen::MatrixXd m(n, n);
  Eigen::RowVectorXd dt(n);
  // Jacobian of the section completion at y0; its section columns chart the section.
  Eigen::MatrixXd c(ny, ny);
  Eigen::VectorXd yc(ny);
  model.CompleteSectionJacobian(y0.data(), z.data(), p.data(), yc.data(), c.data());
  Eigen::MatrixXd cs(ny, n);
  for (int j = 0; j < n; ++j) cs.col(j) = c.col(sec[static_cast<size_t>(j)]);

  if (options.method == FloquetMethod::kFiniteDifference) {
    StrideResult& plus = plus_;
    StrideResult& minus = minus_;
    for (int j = 0; j < n; ++j) {
      const int i = sec[static_cast<size_t>(j)];
      const double h = options.relative_step * std::max(1.0, std::abs(y0[i]));
      Eigen::VectorXd yp = y0, ym = y0;
      yp[i] += h;
      ym[i] -= h;
      map.Apply(yp, z, p, &plus);
      map.Apply(ym, z, p, &minus);
      if (!plus.ok() || !minus.ok()) {
        return finish(FloquetStatus::kStrideFailed,
                      "a stride of the finite-difference stencil (state '" +
                          model.continuous_states()[i].name + "' +- " + NumberForMessage(h, 3) +
                          ") failed: " + (plus.ok() ? minus.message : plus.message));
      }
      for (int k = 0; k < n; ++k) {
        const int ik = sec[static_cast<size_t>(k)];
        m(k, j) = (plus.y_end[ik] - minus.y_end[ik]) / (2 * h);
      }
      dt[j] = (plus.stride_time - minus.stride_time) / (2 * h);
    }
  } else {
    StrideDerivatives computed;
    const StrideDerivatives* given = reuse && base_derivatives != nullptr &&
                                             base_derivatives->ok &&
                                             base_derivatives->dyend_dystart.rows() == ny &&
                                             base_derivatives->dyend_dystart.cols() == ny
                                         ? base_derivatives
                                         : nullptr;
    if (given == nullptr) {
      const SimulatorOptions so = FloquetSensitivityOptions(map.options().simulator, options);
      if (!sensitivity_ || sensitivity_rtol_ != so.rtol || sensitivity_atol_ != so.atol) {
        sensitivity_ = std::make_unique<StrideSensitivity>(model, so);
        sensitivity_rtol_ = so.rtol;
        sensitivity_atol_ = so.atol;
      }
      sensitivity_->Compute(base, &computed);
      if (!computed.ok) return finish(FloquetStatus::kSensitivityFailed, computed.message);
      r.sensitivity_steps = computed.sensitivity_steps;
    }
    const StrideDerivatives& d = given != nullptr ? *given : computed;
    const Eigen::MatrixXd full = d.dyend_dystart * cs;  // ny x n
    for (int k = 0; k < n; ++k) m.row(k) = full.row(sec[static_cast<size_t>(k)]);
    dt = d.dtime_dystart * cs;
  }

  // Does the chart of the section contain the flow direction at y0? Then the stride map has a
  // multiplier 0 along it (a start further along the flow reaches the same event state). On
  // request, convert to the fixed-period monodromy matrix M - f_end dT/dy, whose multiplier along
  // the flow is the classical 1 (Floquet theory). Either way it is marked.
  Eigen::VectorXd f0(ny), fend(ny);
  model.FlowMap(0.0, y0.data(), z.data(), p.data(), f0.data());
  model.FlowMap(base.stride_time, base.y_end.data(), base.z_end.data(), p.data(), fend.data());
  Eigen::VectorXd v;
  bool flow_in_chart = false;
  if (n > 0 && f0.norm() > 0) {
    v = cs.colPivHouseholderQr().solve(f0);
    flow_in_chart = (cs * v - f0).norm() <= 1e-6 * f0.norm();
  }
  if (flow_in_chart && options.flow_multiplier == FlowMultiplier::kFixedPeriod) {
    Eigen::VectorXd fs(n);
    for (int k = 0; k < n; ++k) fs[k] = fend[sec[static_cast<size_t>(k)]];
    m -= fs * dt;
  }
  r.monodromy = m;
  r.stride_time_gradient = dt;
  if (!m.allFinite()) {
    return finish(FloquetStatus::kNonFinite, "the monodromy matrix is not finite");
  }

  std::vector<FloquetMultiplier> nontrivial, trivial;
  if (n > 0) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(m, /*computeEigenvectors=*/flow_in_chart);
    if (es.info() != Eigen::Success) {
      return finish(FloquetStatus::kNonFinite, "the eigenvalue solver failed");
    }
    int flow_index = -1;
    if (flow_in_chart) {
      // The eigenvector most parallel to the flow direction in section coordinates.
      double best = -1;
      const Eigen::VectorXcd vc = v.cast<std::complex<double>>();
      for (int k = 0; k < n; ++k) {
        const Eigen::VectorXcd u = es.eigenvectors().col(k);
        const double a = std::abs(u.dot(vc)) / (u.norm() * vc.norm());
        if (a > best) {
          best = a;
          flow_index = k;
        }
      }
    }
    for (int k = 0; k < n; ++k) {
      FloquetMultiplier fm;
      fm.value = es.eigenvalues()[k];
      if (k == flow_index) {
        fm.kind = MultiplierKind::kFlowDirection;
        trivial.push_back(fm);
      } else {
        nontrivial.push_back(fm);
      }
    }
  }
  std::stable_sort(nontrivial.begin(), nontrivial.end(),
                   [](const FloquetMultiplier& a, const FloquetMultiplier& b) {
                     return a.abs() > b.abs();
                   });
  for (size_t k = 0; k < map.dependent_states().size(); ++k) {
    FloquetMultiplier fm;
    fm.value = 0;
    fm.kind = MultiplierKind::kSectionDependent;
    trivial.push_back(fm);
  }
  r.multipliers = nontrivial;
  r.multipliers.insert(r.multipliers.end(), trivial.begin(), trivial.end());
  r.max_abs = nontrivial.empty() ? 0.0 : nontrivial.front().abs();
  r.stable = r.max_abs < 1.0;
  return finish(FloquetStatus::kOk, std::to_string(nontrivial.size()) +
                                         " non-trivial multipliers, largest modulus " +
                                         NumberForMessage(r.max_abs, 3) +
                                         (r.stable ? ": stable" : ": unstable"));
}

}  // namespace hybridgait
