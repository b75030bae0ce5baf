#include "variational_model.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "hybridgait/core/errors.h"

namespace hybridgait::cycles_internal {

void VariationalData::Init(const HybridModel& m, std::vector<int> parameters) {
  for (int k : parameters) {
    Require(k >= 0 && k < m.np(), "StrideSensitivity: parameter index " + std::to_string(k) +
                                      " is out of range for model " + m.name());
  }
  model = &m;
  ny = m.ny();
  params = std::move(parameters);
  ns = ny + static_cast<int>(params.size());
  pbuf.resize(m.np());
  fp.resize(ny);
  fm.resize(ny);
  jac.resize(ny, ny);
}

void AddParameterRate(VariationalData* d, int k, double t, const double* y,
                      Eigen::Map<Eigen::VectorXd>* sd) {
  const double h = 1e-6 * std::max(1.0, std::abs(d->p[k]));
  for (int i = 0; i < d->pbuf.size(); ++i) d->pbuf[i] = d->p[i];
  d->pbuf[k] = d->p[k] + h;
  d->model->FlowMap(t, y, d->z, d->pbuf.data(), d->fp.data());
  d->pbuf[k] = d->p[k] - h;
  d->model->FlowMap(t, y, d->z, d->pbuf.data(), d->fm.data());
  *sd += (d->fp - d->fm) / (2 * h);
}

namespace {

// u' = [f(y); (df/dy) s_1 + df/dp; ...]. f comes with the Jacobian (FlowJacobian), so one call of
// the model's Jet code per stage.
int VariationalRhs(double t, const double* u, double* du, void* user) {
  auto* d = static_cast<VariationalData*>(user);
  const int ny = d->ny;
  d->model->FlowJacobian(t, u, d->z, d->p, du, d->jac.data());
  for (int i = 0; i < ny; ++i) {
    if (!std::isfinite(du[i])) return 1;  // recoverable: a smaller step
  }
  Eigen::Map<const Eigen::MatrixXd> s(u + ny, ny, d->ns);
  Eigen::Map<Eigen::MatrixXd> sd(du + ny, ny, d->ns);
  sd.noalias() = d->jac * s;
  for (int j = ny; j < d->ns; ++j) {
    Eigen::Map<Eigen::VectorXd> col(du + ny + static_cast<std::ptrdiff_t>(j) * ny, ny);
    AddParameterRate(d, d->params[static_cast<size_t>(j - ny)], t, u, &col);
  }
  return 0;
}

// VariationalRhs for exactly N states and N sensitivities (no parameter columns), with fixed-size
// matrices: the state counts of the built-in models, for which the Dormand-Prince integrator has
// fixed-size variants too (the product J S and the finiteness test unroll).
template <int N>
int VariationalRhsFixed(double t, const double* u, double* du, void* user) {
  auto* d = static_cast<VariationalData*>(user);
  double jac[N * N];
  d->model->FlowJacobian(t, u, d->z, d->p, du, jac);
  double sum = 0;  // x - x is 0 for finite x, NaN otherwise
  for (int i = 0; i < N; ++i) sum += du[i] - du[i];
  if (sum != 0) return 1;  // recoverable: a smaller step
  const Eigen::Map<const Eigen::Matrix<double, N, N>> J(jac), S(u + N);
  Eigen::Map<Eigen::Matrix<double, N, N>> sd(du + N);
  sd.noalias() = J * S;
  return 0;
}

// u = [y; vec(S)]: the inner model's states, then "d<state>/d<column>" for the entries of S
// (columns: the start states, then the parameters), so the simulator's messages name them.
Layout VariationalLayout(const HybridModel& inner, const std::vector<int>& params) {
  std::vector<Variable> v = inner.continuous_states().variables();
  const int ny = inner.ny();
  const int ns = ny + static_cast<int>(params.size());
  for (int j = 0; j < ns; ++j) {
    const std::string col = j < ny ? inner.continuous_states()[j].name + "_0"
                                   : inner.parameters()[params[static_cast<size_t>(j - ny)]].name;
    for (int i = 0; i < ny; ++i) {
      Variable s;
      s.name = "d" + inner.continuous_states()[i].name + "/d" + col;
      s.unit = "1";
      s.description = "sensitivity of the state to the start of its flow segment";
      v.push_back(std::move(s));
    }
  }
  return Layout("continuous state", std::move(v));
}

}  // namespace

RhsFunction VariationalRhsFor(int ny, int ns) {
  if (ns == ny) {
    switch (ny) {
      case 2: return VariationalRhsFixed<2>;
      case 4: return VariationalRhsFixed<4>;
      case 6: return VariationalRhsFixed<6>;
      case 16: return VariationalRhsFixed<16>;
      default: break;
    }
  }
  return VariationalRhs;
}

VariationalModel::VariationalModel(const HybridModel& inner, std::vector<int> parameters)
    : HybridModel(inner.name(), "the variational equations of " + inner.name(),
                  VariationalLayout(inner, parameters), inner.discrete_states(),
                  inner.parameters(), inner.events(), SectionSpec{}),
      inner_(inner) {
  data_.Init(inner, std::move(parameters));
  rhs_ = VariationalRhsFor(data_.ny, data_.ns);
}

void VariationalModel::CheckParameters(const double* p) const { inner_.CheckParameters(p); }

void VariationalModel::FlowMap(double t, const double* u, const double* z, const double* p,
                               double* dudt) const {
  data_.z = z;
  data_.p = p;
  // A non-finite f returns early with S' unset; the simulator finds the non-finite f itself.
  rhs_(t, u, dudt, &data_);
}

void VariationalModel::EventFunctions(double t, const double* u, const double* z, const double* p,
                                      double* g) const {
  inner_.EventFunctions(t, u, z, p, g);
}

bool VariationalModel::EventActive(int event, double t, const double* u, const double* z,
                                   const double* p) const {
  return inner_.EventActive(event, t, u, z, p);
}

bool VariationalModel::JumpMap(int event, double t, const double* u_minus, const double* z_minus,
                               const double* p, double* u_plus, double* z_plus) const {
  const bool ends = inner_.JumpMap(event, t, u_minus, z_minus, p, u_plus, z_plus);
  const int ny = data_.ny;
  double* s = u_plus + ny;
  std::fill(s, s + static_cast<std::ptrdiff_t>(ny) * data_.ns, 0.0);
  for (int j = 0; j < ny; ++j) s[static_cast<std::ptrdiff_t>(j) * ny + j] = 1.0;
  return ends;
}

void VariationalModel::EventGradient(int event, double t, const double* u, const double* z,
                                     const double* p, double* g, double* dgdu) const {
  inner_.EventGradient(event, t, u, z, p, g, dgdu);
  const int ny = data_.ny;
  std::fill(dgdu + ny, dgdu + ny + static_cast<std::ptrdiff_t>(ny) * data_.ns, 0.0);
}

void VariationalModel::NotAvailable(const char* what) const {
  throw Error(std::string("VariationalModel::") + what + " is not available on the variational " +
              "equations of model " + inner_.name() +
              "; they are run by the Dormand-Prince simulator only, which does not call it");
}

void VariationalModel::CompleteSection(const double*, const double*, const double*,
                                       double*) const {
  NotAvailable("CompleteSection");
}

void VariationalModel::FlowJacobian(double, const double*, const double*, const double*, double*,
                                    double*) const {
  NotAvailable("FlowJacobian");
}

bool VariationalModel::JumpJacobian(int, double, const double*, const double*, const double*,
                                    double*, double*, double*) const {
  NotAvailable("JumpJacobian");
}

void VariationalModel::CompleteSectionJacobian(const double*, const double*, const double*,
                                               double*, double*) const {
  NotAvailable("CompleteSectionJacobian");
}

}  // namespace hybridgait::cycles_internal
