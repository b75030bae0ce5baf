#include "hybridgait/continuation/bifurcation_curve.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include <Eigen/Dense>

#include "continuation_engine.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/poincare/stride_jacobian.h"

namespace hybridgait {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Columns of the stride Jacobian after the free states: p1, then p2.
constexpr int kP1 = 0, kP2 = 1;

// The test functions enter the system scaled by this factor. Their values come from the
// sensitivities, integrated at the map's tolerances, and carry about ten times the map's
// integration noise (measured on the compass gait: Newton stalled at |g| ~ 1e-9 with rtol 1e-10,
// 16 iterations per point, and converged in 3 with the tolerance on g ten times looser), so the
// corrector's one residual tolerance asks of g what its accuracy allows. Integrating the
// sensitivities two orders tighter instead cost 12x per point.
constexpr double kTestScale = 0.1;

int Borders(BifurcationType t) { return t == BifurcationType::kNeimarkSacker ? 2 : 1; }

}  // namespace

bool BifurcationCurveOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (parameter.empty()) return fail("the continued parameter is empty; name it (e.g. mh)");
  if (second.empty()) {
    return fail("the second parameter is empty; name the parameter that is free along the curve");
  }
  if (parameter == second) {
    return fail("the second parameter '" + second + "' is the continued one; name another");
  }
  if (type == BifurcationType::kBranchPoint) {
    return fail("a branch point is not followed in two parameters; give fold, period_doubling or "
                "neimark_sacker");
  }
  if (!stride_map.free_parameters.empty()) {
    return fail("stride_map.free_parameters must be empty: the curve's parameters are its own");
  }
  if (!(direction_step > 0 && direction_step <= 1e-2)) {
    return fail("direction_step = " + std::to_string(direction_step) +
                " is out of range; valid: (0, 1e-2]");
  }
  if (!(normal_form_step > 0 && normal_form_step <= 1e-1)) {
    return fail("normal_form_step = " + std::to_string(normal_form_step) +
                " is out of range; valid: (0, 1e-1]");
  }
  if (!(codim2_tolerance > 0 && codim2_tolerance <= 1e-2)) {
    return fail("codim2_tolerance = " + std::to_string(codim2_tolerance) +
                " is out of range; valid: (0, 1e-2]");
  }
  std::string sub;
  if (!stride_map.IsValid(&sub)) return fail("stride_map: " + sub);
  return true;
}

// What one evaluation of the augmented system at (u, p1) computed; kept for the Jacobian,
// multipliers and description of the same point.
struct BifurcationCurveProblem::Point {
  bool valid = false;
  bool ok = false;
  bool has_second = false;
  VectorXd u;
  double p1 = kNaN;
  VectorXd f;   // F = P(x) - x on the periodic states (n)
  MatrixXd J;   // [F_x, F_p1, F_p2] (n x (n + 2)), unscaled
  MatrixXd A;   // F_x + I
  MatrixXd V, W, G;  // bordered solutions: n x k, n x k, k x k
  // d(test functions)/d[x, p1, p2, kappa] (rows: the test functions; n + 3 columns).
  MatrixXd dg;
  // Where dg was last taken (the borders unchanged since): SecondDerivatives reuses it nearby.
  bool dg_valid = false;
  VectorXd dg_u;
  double dg_p1 = kNaN;
  StrideResult stride;  // the last stride simulated (MapAt, StrideJacobianAt)
  StrideResult center;  // the stride of the point u itself
};

BifurcationCurveProblem::BifurcationCurveProblem(const HybridModel& model,
                                                 const BifurcationCurveOptions& options,
                                                 const VectorXd& parameters,
                                                 const VectorXd& base_state,
                                                 const VectorXd& discrete_state)
    : model_(model), options_(options), p_(parameters), y_base_(base_state),
      z_(discrete_state), point_(std::make_unique<Point>()) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidArgument(why);
  p1_ = model.parameters().IndexOf(options_.parameter, "model " + model.name());
  p2_ = model.parameters().IndexOf(options_.second, "model " + model.name());
  Require(p_.size() == model.np() && y_base_.size() == model.ny() && z_.size() == model.nz(),
          "BifurcationCurveProblem: parameter or state sizes do not match model " + model.name());
  Require(p_.allFinite() && y_base_.allFinite() && z_.allFinite(),
          "BifurcationCurveProblem: non-finite parameters or states given for model " +
              model.name());
  map_ = std::make_unique<StrideMap>(model, options_.stride_map);
  Require(!map_->free_states().empty() && map_->free_states() == map_->periodic_states(),
          "a bifurcation curve of model " + model.name() +
              " needs the same free and periodic states (the stride map's multipliers are "
              "those of its Jacobian); give --free and --periodic the same names");
  n_ = static_cast<int>(map_->free_states().size());
  s1_ = ParameterScale(model.parameters()[p1_], p_(p1_));
  s2_ = ParameterScale(model.parameters()[p2_], p_(p2_));
  jacobian_ = std::make_unique<StrideJacobian>(*map_, /*exact=*/true);
  const int k = Borders(options_.type);
  b_ = MatrixXd::Zero(n_, k);
  c_ = MatrixXd::Zero(n_, k);
}

BifurcationCurveProblem::~BifurcationCurveProblem() = default;

int BifurcationCurveProblem::dimension() const {
  return n_ + (options_.type == BifurcationType::kNeimarkSacker ? 2 : 1);
}

std::vector<std::string> BifurcationCurveProblem::UnknownNames() const {
  std::vector<std::string> names = map_->UnknownNames();
  names.push_back(options_.second);
  if (options_.type == BifurcationType::kNeimarkSacker) names.emplace_back("kappa");
  return names;
}

std::vector<std::string> BifurcationCurveProblem::StateNames() const {
  return model_.continuous_states().Names();
}

std::vector<std::string> BifurcationCurveProblem::OutputNames() const {
  std::vector<std::string> names;
  for (const OutputSpec& o : model_.outputs()) names.push_back(o.name);
  return names;
}

long BifurcationCurveProblem::WorkCount() const {
  return map_->strides_simulated() + jacobian_->one_pass_strides();
}

double BifurcationCurveProblem::SecondParameter(const VectorXd& u) const { return u(n_) * s2_; }

double BifurcationCurveProblem::Kappa(const VectorXd& u) const {
  return options_.type == BifurcationType::kNeimarkSacker ? u(n_ + 1) : kNaN;
}

VectorXd BifurcationCurveProblem::FreeStates(const VectorXd& u) const { return u.head(n_); }

VectorXd BifurcationCurveProblem::Parameters(double p1, double p2) const {
  VectorXd p = p_;
  p(p1_) = p1;
  p(p2_) = p2;
  return p;
}

bool BifurcationCurveProblem::MapAt(const VectorXd& x, double p1, double p2, VectorXd* f) {
  if (!x.allFinite() || !std::isfinite(p1) || !std::isfinite(p2)) return false;
  const VectorXd p = Parameters(p1, p2);
  try {
    model_.CheckParameters(p.data());
    VectorXd y, unused;
    map_->Unpack(x, y_base_, z_, p, &y, &unused);
    if (!y.allFinite()) return false;
    map_->Apply(y, z_, p, &point_->stride);
  } catch (const InvalidArgument&) {
    return false;
  }
  const StrideResult& s = point_->stride;
  if (!s.ok() || !s.y_end.allFinite()) return false;
  const std::vector<int>& per = map_->periodic_states();
  f->resize(n_);
  for (int i = 0; i < n_; ++i) {
    (*f)(i) = s.y_end(per[static_cast<size_t>(i)]) - s.y_start(per[static_cast<size_t>(i)]);
  }
  return true;
}

bool BifurcationCurveProblem::StrideJacobianAt(const VectorXd& x, double p1, double p2,
                                               VectorXd* f, MatrixXd* jac) {
  if (!x.allFinite() || !std::isfinite(p1) || !std::isfinite(p2)) return false;
  const VectorXd p = Parameters(p1, p2);
  const std::vector<int>& free = map_->free_states();
  StrideJacobianResult d;
  try {
    model_.CheckParameters(p.data());
    VectorXd y = y_base_;
    for (int j = 0; j < n_; ++j) y(free[static_cast<size_t>(j)]) = x(j);
    jacobian_->ApplyAndCompute(y, z_, p, free, {p1_, p2_}, &point_->stride, &d);
  } catch (const InvalidArgument&) {
    return false;
  }
  const StrideResult& s = point_->stride;
  if (!s.ok() || !s.y_end.allFinite() || !d.ok) return false;
  f->resize(n_);
  jac->resize(n_, n_ + 2);
  for (int i = 0; i < n_; ++i) {
    const int r = free[static_cast<size_t>(i)];
    (*f)(i) = s.y_end(r) - s.y_start(r);
    jac->row(i) = d.dyend.row(r) - d.dystart.row(r);
  }
  return f->allFinite() && jac->allFinite();
}

bool BifurcationCurveProblem::Evaluate(const VectorXd& u, double p1, bool with_second) {
  Point& pt = *point_;
  const bool same = pt.valid && pt.p1 == p1 && pt.u.size() == u.size() && pt.u == u;
  if (same && (pt.has_second || !with_second || !pt.ok)) return pt.ok;
  if (!same) {
    pt.valid = true;
    pt.ok = false;
    pt.has_second = false;
    pt.u = u;
    pt.p1 = p1;
    if (!u.allFinite()) return false;
    if (!StrideJacobianAt(u.head(n_), p1, SecondParameter(u), &pt.f, &pt.J)) return false;
    pt.center = pt.stride;
    pt.A = pt.J.leftCols(n_);
    pt.A.diagonal().array() += 1.0;
    if (!SolveBordered()) return false;
    pt.ok = true;
  }
  if (with_second && !SecondDerivatives()) {
    pt.ok = false;
    return false;
  }
  return true;
}

void BifurcationCurveProblem::Invalidate() {
  point_->valid = false;
  point_->dg_valid = false;
}

MatrixXd BifurcationCurveProblem::TestMatrix(const MatrixXd& A, double kappa) const {
  const MatrixXd I = MatrixXd::Identity(n_, n_);
  switch (options_.type) {
    case BifurcationType::kFold:
    case BifurcationType::kBranchPoint:  // refused by IsValid; a multiplier +1 as a fold's
      return A - I;
    case BifurcationType::kPeriodDoubling: return A + I;
    case BifurcationType::kNeimarkSacker: return A * A - 2 * kappa * A + I;
  }
  return A - I;
}

bool BifurcationCurveProblem::SolveBordered() {
  Point& pt = *point_;
  const int k = Borders(options_.type);
  const MatrixXd M = TestMatrix(pt.A, Kappa(pt.u));
  MatrixXd K = MatrixXd::Zero(n_ + k, n_ + k);
  K.topLeftCorner(n_, n_) = M;
  K.topRightCorner(n_, k) = b_;
  K.bottomLeftCorner(k, n_) = c_.transpose();
  MatrixXd rhs = MatrixXd::Zero(n_ + k, k);
  rhs.bottomRows(k) = MatrixXd::Identity(k, k);
  const Eigen::FullPivLU<MatrixXd> lu(K);
  if (!lu.isInvertible()) return false;
  const MatrixXd VG = lu.solve(rhs);
  const MatrixXd WH = lu.transpose().solve(rhs);  // K^T [W; H] = [0; I]
  pt.V = VG.topRows(n_);
  pt.G = VG.bottomRows(k);
  pt.W = WH.topRows(n_);
  return VG.allFinite() && WH.allFinite();
}

// The test functions' gradients at the cached point. g_z = -w^T M_z v needs the second
// derivatives of the stride map contracted with v: the directional derivative along v of the
// exact stride Jacobian, by one forward difference from the point's own Jacobian (one more
// exact stride). A point within the difference step of the one where the gradients were last
// taken (with the same borders) reuses them: their change is then of the order of the forward
// difference's own truncation error. This is the corrector's converged point after its last
// iterate, whose Jacobian (the tangent's, and the next point's first Newton matrix) then costs
// no stride.
bool BifurcationCurveProblem::SecondDerivatives() {
  Point& pt = *point_;
  const VectorXd x = pt.u.head(n_);
  const double p1 = pt.p1, p2 = SecondParameter(pt.u);
  const double eps = options_.direction_step * std::max(1.0, x.lpNorm<Eigen::Infinity>());
  if (pt.dg_valid && pt.dg_u.size() == pt.u.size() &&
      (pt.u - pt.dg_u).lpNorm<Eigen::Infinity>() <= eps &&
      std::abs(p1 - pt.dg_p1) <= eps * s1_) {
    pt.has_second = true;
    return true;
  }
  const int k = Borders(options_.type);
  const double kappa = Kappa(pt.u);
  VectorXd fp;
  MatrixXd jp;
  // (J(x + e d^) - J(x)) / e * |d|, so that a^T Jd[:, j] = a^T (dA/dz_j) d.
  auto along = [&](const VectorXd& d, MatrixXd* Jd) {
    const double norm = d.norm();
    if (!(norm > 0)) {
      *Jd = MatrixXd::Zero(n_, n_ + 2);
      return true;
    }
    if (!StrideJacobianAt(x + eps * (d / norm), p1, p2, &fp, &jp)) return false;
    *Jd = (jp - pt.J) * (norm / eps);
    return true;
  };
  const bool ok = [&] {
    const int rows = k == 1 ? 1 : 2;
    pt.dg = MatrixXd::Zero(rows, n_ + 3);
    if (k == 1) {
      MatrixXd Jv;
      if (!along(pt.V.col(0), &Jv)) return false;
      pt.dg.row(0).head(n_ + 2) = -(pt.W.col(0).transpose() * Jv);
      return true;
    }
    // M_z = A_z A + A A_z - 2 kappa A_z: for entry (i, j),
    // dG_ij/dz = -(W_i^T A_z (A V_j) + (A^T W_i)^T A_z V_j - 2 kappa W_i^T A_z V_j),
    // dG_ij/dkappa = 2 W_i^T A V_j.
    MatrixXd JV[2], JAV[2];
    for (int j = 0; j < 2; ++j) {
      if (!along(pt.V.col(j), &JV[j]) || !along(pt.A * pt.V.col(j), &JAV[j])) return false;
    }
    for (int e = 0; e < 2; ++e) {
      const int i = g_rows_[e], j = g_cols_[e];
      const VectorXd wi = pt.W.col(i);
      const VectorXd atwi = pt.A.transpose() * wi;
      pt.dg.row(e).head(n_ + 2) = -(wi.transpose() * JAV[j] + atwi.transpose() * JV[j] -
                                    2 * kappa * wi.transpose() * JV[j]);
      pt.dg(e, n_ + 2) = 2 * wi.dot(pt.A * pt.V.col(j));
    }
    return true;
  }();
  pt.stride = pt.center;  // the differences reused the stride result
  pt.dg_valid = ok;
  if (!ok) return false;
  pt.dg_u = pt.u;
  pt.dg_p1 = p1;
  pt.has_second = true;
  return true;
}

EvalStatus BifurcationCurveProblem::Residual(const VectorXd& u, double p1, VectorXd* residual) {
  if (!Evaluate(u, p1, /*with_second=*/false)) return EvalStatus::kFailed;
  const Point& pt = *point_;
  residual->resize(dimension());
  residual->head(n_) = pt.f;
  if (options_.type == BifurcationType::kNeimarkSacker) {
    (*residual)(n_) = kTestScale * pt.G(g_rows_[0], g_cols_[0]);
    (*residual)(n_ + 1) = kTestScale * pt.G(g_rows_[1], g_cols_[1]);
  } else {
    (*residual)(n_) = kTestScale * pt.G(0, 0);
  }
  return residual->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

EvalStatus BifurcationCurveProblem::Jacobian(const VectorXd& u, double p1, MatrixXd* jacobian) {
  if (!Evaluate(u, p1, /*with_second=*/true)) return EvalStatus::kFailed;
  const Point& pt = *point_;
  const int d = dimension();
  const bool ns = options_.type == BifurcationType::kNeimarkSacker;
  // Columns: x (n), p2 / s2, [kappa], p1.
  jacobian->setZero(d, d + 1);
  jacobian->topLeftCorner(n_, n_) = pt.J.leftCols(n_);
  jacobian->block(0, n_, n_, 1) = pt.J.col(n_ + kP2) * s2_;
  jacobian->block(0, d, n_, 1) = pt.J.col(n_ + kP1);
  for (int e = 0; e < d - n_; ++e) {
    jacobian->block(n_ + e, 0, 1, n_) = kTestScale * pt.dg.block(e, 0, 1, n_);
    (*jacobian)(n_ + e, n_) = kTestScale * pt.dg(e, n_ + kP2) * s2_;
    if (ns) (*jacobian)(n_ + e, n_ + 1) = kTestScale * pt.dg(e, n_ + 2);
    (*jacobian)(n_ + e, d) = kTestScale * pt.dg(e, n_ + kP1);
  }
  return jacobian->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

EvalStatus BifurcationCurveProblem::Multipliers(const VectorXd& u, double p1,
                                                const MatrixXd& /*jacobian*/,
                                                Eigen::VectorXcd* multipliers) {
  if (!Evaluate(u, p1, /*with_second=*/false)) return EvalStatus::kFailed;
  *multipliers = MapMultipliersFromResidualJacobian(point_->J.leftCols(n_));
  return multipliers->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

EvalStatus BifurcationCurveProblem::Describe(const VectorXd& u, double p1, PointData* data) {
  if (!Evaluate(u, p1, /*with_second=*/false)) {
    data->state = VectorXd::Constant(model_.ny(), kNaN);
    data->outputs = VectorXd::Constant(model_.num_outputs(), kNaN);
    return EvalStatus::kFailed;
  }
  const Point& pt = *point_;
  data->state = pt.center.y_start;
  data->outputs = pt.center.outputs;
  // The point's null vectors are the borders from here on (they keep the bordered matrix
  // regular as the curve moves); the cached point's test functions change with them.
  const Eigen::HouseholderQR<MatrixXd> qw(pt.W), qv(pt.V);
  const int k = static_cast<int>(b_.cols());
  b_ = qw.householderQ() * MatrixXd::Identity(n_, k);
  c_ = qv.householderQ() * MatrixXd::Identity(n_, k);
  // The cached stride and its Jacobian stay; the bordered solutions and the gradients change.
  point_->has_second = false;
  point_->dg_valid = false;
  point_->ok = SolveBordered();
  return EvalStatus::kOk;
}

bool BifurcationCurveProblem::Start(const VectorXd& x, double p2, double p1, VectorXd* u,
                                    std::string* why) {
  const bool ns = options_.type == BifurcationType::kNeimarkSacker;
  VectorXd f;
  MatrixXd J;
  if (!StrideJacobianAt(x, p1, p2, &f, &J)) {
    if (why) *why = "the stride at the start point failed: " + point_->stride.message;
    return false;
  }
  MatrixXd A = J.leftCols(n_);
  A.diagonal().array() += 1.0;
  double kappa = kNaN;
  if (ns) {
    // The complex pair nearest the unit circle.
    const Eigen::VectorXcd mu = Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues();
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < mu.size(); ++i) {
      if (std::abs(mu(i).imag()) < 1e-7) continue;
      const double dist = std::abs(std::abs(mu(i)) - 1);
      if (dist < best) {
        best = dist;
        kappa = mu(i).real() / std::abs(mu(i));
      }
    }
    if (!std::isfinite(kappa)) {
      if (why) *why = "no complex pair of multipliers at the start point";
      return false;
    }
  }
  const MatrixXd M = TestMatrix(A, kappa);
  const Eigen::JacobiSVD<MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const VectorXd sv = svd.singularValues();
  const int k = ns ? 2 : 1;
  if (n_ < k || !(sv(n_ - k) <= 1e-3 * std::max(1.0, sv(0)))) {
    if (why) {
      *why = "the stride map's Jacobian is not singular enough there for a " +
             std::string(ToString(options_.type)) + " (smallest singular value " +
             std::to_string(sv(n_ - k)) + ")";
    }
    return false;
  }
  b_ = svd.matrixU().rightCols(k);
  c_ = svd.matrixV().rightCols(k);
  u->resize(dimension());
  u->head(n_) = x;
  (*u)(n_) = p2 / s2_;
  if (ns) {
    (*u)(n_ + 1) = kappa;
    // The two entries of the 2 x 2 block used as equations: the pair whose gradients in
    // (p2, kappa) are farthest from parallel, so that the augmented system is regular.
    const int pairs[6][4] = {{0, 0, 1, 1}, {0, 1, 1, 0}, {0, 0, 0, 1},
                             {0, 0, 1, 0}, {0, 1, 1, 1}, {1, 0, 1, 1}};
    double best = -1;
    MatrixXd grads(4, 2);  // d G_rc / d (p2, kappa), entries in order 00, 01, 10, 11
    for (int e = 0; e < 2; ++e) {
      g_rows_[0] = 0, g_cols_[0] = e;
      g_rows_[1] = 1, g_cols_[1] = e;
      Invalidate();
      if (!Evaluate(*u, p1, /*with_second=*/true)) {
        if (why) *why = "the stride failed near the start point";
        return false;
      }
      grads.row(e) << point_->dg(0, n_ + kP2), point_->dg(0, n_ + 2);
      grads.row(2 + e) << point_->dg(1, n_ + kP2), point_->dg(1, n_ + 2);
    }
    int chosen = 0;
    for (int q = 0; q < 6; ++q) {
      const int a = pairs[q][0] * 2 + pairs[q][1], b = pairs[q][2] * 2 + pairs[q][3];
      const double det = std::abs(grads(a, 0) * grads(b, 1) - grads(a, 1) * grads(b, 0)) /
                         std::max(1e-300, grads.row(a).norm() * grads.row(b).norm());
      if (det > best) best = det, chosen = q;
    }
    g_rows_[0] = pairs[chosen][0], g_cols_[0] = pairs[chosen][1];
    g_rows_[1] = pairs[chosen][2], g_cols_[1] = pairs[chosen][3];
  }
  Invalidate();
  return true;
}

bool BifurcationCurveProblem::SetBordersAt(const VectorXd& u, double p1) {
  VectorXd f;
  MatrixXd J;
  if (!u.allFinite() || !StrideJacobianAt(u.head(n_), p1, SecondParameter(u), &f, &J)) {
    return false;
  }
  MatrixXd A = J.leftCols(n_);
  A.diagonal().array() += 1.0;
  const Eigen::JacobiSVD<MatrixXd> svd(TestMatrix(A, Kappa(u)),
                                       Eigen::ComputeFullU | Eigen::ComputeFullV);
  const int k = Borders(options_.type);
  b_ = svd.matrixU().rightCols(k);
  c_ = svd.matrixV().rightCols(k);
  Invalidate();
  return b_.allFinite() && c_.allFinite();
}

double BifurcationCurveProblem::NormalFormCoefficient(const VectorXd& u, double p1,
                                                      VectorXd* orientation, double* test) {
  if (test != nullptr) *test = kNaN;
  if (options_.type == BifurcationType::kNeimarkSacker) return kNaN;
  if (!Evaluate(u, p1, /*with_second=*/false)) return kNaN;
  const MatrixXd A = point_->A;
  VectorXd q = point_->V.col(0);
  VectorXd p = point_->W.col(0);
  if (!(q.norm() > 0) || !(p.norm() > 0)) return kNaN;
  q.normalize();
  p.normalize();
  if (orientation != nullptr) {
    if (orientation->size() == 2 * n_) {
      if (q.dot(orientation->head(n_)) < 0) q = -q;
      if (p.dot(orientation->tail(n_)) < 0) p = -p;
    }
    orientation->resize(2 * n_);
    *orientation << q, p;
  }
  // The coefficient with the unit adjoint vector p (`test`), and then with w = p / (p . q).
  const double pq = p.dot(q);
  const double scaled = NormalFormWithUnitVectors(u, p1, q, p);
  if (test != nullptr) *test = scaled;
  return pq != 0 ? scaled / pq : kNaN;
}

// <p, B(q, q)> / 2 (fold) or <p, C(q,q,q)> / 6 + <p, B(q, (I - A)^-1 B(q,q))> / 2 (flip) with the
// multilinear forms by central differences of the stride map along q (and r).
double BifurcationCurveProblem::NormalFormWithUnitVectors(const VectorXd& u, double p1,
                                                          const VectorXd& q, const VectorXd& p) {
  const MatrixXd& A = point_->A;
  const VectorXd x = u.head(n_);
  const double p2 = SecondParameter(u);
  const double e = options_.normal_form_step * std::max(1.0, x.lpNorm<Eigen::Infinity>());
  VectorXd f0, fp, fm;
  if (!MapAt(x, p1, p2, &f0) || !MapAt(x + e * q, p1, p2, &fp) || !MapAt(x - e * q, p1, p2, &fm)) {
    return kNaN;
  }
  const VectorXd Bqq = (fp - 2 * f0 + fm) / (e * e);
  if (options_.type == BifurcationType::kFold) return 0.5 * p.dot(Bqq);
  // Flip: c = <p, C(q,q,q)> / 6 + <p, B(q, (I - A)^-1 B(q,q))> / 2.
  VectorXd f2p, f2m;
  if (!MapAt(x + 2 * e * q, p1, p2, &f2p) || !MapAt(x - 2 * e * q, p1, p2, &f2m)) return kNaN;
  const VectorXd Cqqq = (f2p - 2 * fp + 2 * fm - f2m) / (2 * e * e * e);
  const MatrixXd IminusA = MatrixXd::Identity(n_, n_) - A;
  const VectorXd r = IminusA.fullPivLu().solve(Bqq);
  const double rn = r.norm();
  double pBqr = 0;
  if (rn > 0) {
    const VectorXd rh = r / rn;
    VectorXd fpp, fpm, fmp, fmm;
    if (!MapAt(x + e * q + e * rh, p1, p2, &fpp) || !MapAt(x + e * q - e * rh, p1, p2, &fpm) ||
        !MapAt(x - e * q + e * rh, p1, p2, &fmp) || !MapAt(x - e * q - e * rh, p1, p2, &fmm)) {
      return kNaN;
    }
    pBqr = rn * p.dot((fpp - fpm - fmp + fmm) / (4 * e * e));
  }
  return p.dot(Cqqq) / 6 + pBqr / 2;
}

namespace {

// The index of the critical multiplier(s) of a curve point: the real one nearest +1 (fold) or -1
// (period doubling), the pair nearest e^{+-i theta} (Neimark-Sacker, kappa = cos theta).
std::vector<Eigen::Index> Critical(BifurcationType type, const Eigen::VectorXcd& mu, double kappa) {
  std::vector<Eigen::Index> out;
  if (mu.size() == 0) return out;
  if (type == BifurcationType::kNeimarkSacker) {
    const std::complex<double> target(kappa, std::sqrt(std::max(0.0, 1 - kappa * kappa)));
    Eigen::Index best = 0, second = 0;
    double b1 = std::numeric_limits<double>::infinity(), b2 = b1;
    for (Eigen::Index i = 0; i < mu.size(); ++i) {
      const double d = std::min(std::abs(mu(i) - target), std::abs(mu(i) - std::conj(target)));
      if (d < b1) {
        second = best, b2 = b1;
        best = i, b1 = d;
      } else if (d < b2) {
        second = i, b2 = d;
      }
    }
    out = {best, second};
  } else {
    const double at = type == BifurcationType::kFold ? 1.0 : -1.0;
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < mu.size(); ++i) {
      if (std::abs(mu(i) - at) < std::abs(mu(best) - at)) best = i;
    }
    out = {best};
  }
  return out;
}

struct TestFunction {
  const char* name;
  double value;
  // Only a Neimark-Sacker test: a sign change counts only where a complex pair is near the unit
  // circle (else it is a neutral saddle, mu_i mu_j = 1 with real mu).
  bool needs_complex_pair = false;
};

// The sum over j of prod_{i != j} (mu_i - shift): the elementary symmetric polynomial e_(n-1) of
// the shifted multipliers. Where one of them is zero (mu_c = shift: on the curve) it is the
// product of the others, with the conditioning of a symmetric function of the eigenvalues (that
// of the matrix's entries), whereas the others' product from the individual multipliers is
// ill-conditioned where a second multiplier meets mu_c in a Jordan block (a 1:1 or 1:2 resonance:
// errors of order sqrt(machine epsilon) in each).
double ProductOfTheOthers(const Eigen::VectorXcd& mu, double shift) {
  if (mu.size() == 0) return kNaN;
  std::complex<double> sum = 0;
  for (Eigen::Index j = 0; j < mu.size(); ++j) {
    std::complex<double> product = 1;
    for (Eigen::Index i = 0; i < mu.size(); ++i) {
      if (i != j) product *= mu(i) - shift;
    }
    sum += product;
  }
  return sum.real();
}

// The test functions of the codimension-two points of a curve of type `type` at one point.
std::vector<TestFunction> TestFunctions(BifurcationType type, const BifurcationCurvePoint& pt) {
  const std::vector<Eigen::Index> crit = Critical(type, pt.multipliers, pt.kappa);
  std::vector<std::complex<double>> others;
  for (Eigen::Index i = 0; i < pt.multipliers.size(); ++i) {
    if (std::find(crit.begin(), crit.end(), i) == crit.end()) others.push_back(pt.multipliers(i));
  }
  std::complex<double> minus_one(1), plus_one(1), bialternate(1);
  for (size_t i = 0; i < others.size(); ++i) {
    minus_one *= others[i] - 1.0;
    plus_one *= others[i] + 1.0;
    for (size_t j = i + 1; j < others.size(); ++j) bialternate *= others[i] * others[j] - 1.0;
  }
  std::vector<TestFunction> t;
  switch (type) {
    case BifurcationType::kFold:
    case BifurcationType::kBranchPoint:  // refused by IsValid
      t.push_back({"cusp", pt.normal_form_test});
      t.push_back({"resonance_1_1", ProductOfTheOthers(pt.multipliers, 1.0)});
      t.push_back({"fold_flip", plus_one.real()});
      t.push_back({"fold_neimark_sacker", bialternate.real(), true});
      break;
    case BifurcationType::kPeriodDoubling:
      t.push_back({"generalized_flip", pt.normal_form_test});
      t.push_back({"resonance_1_2", ProductOfTheOthers(pt.multipliers, -1.0)});
      t.push_back({"fold_flip", minus_one.real()});
      t.push_back({"flip_neimark_sacker", bialternate.real(), true});
      break;
    case BifurcationType::kNeimarkSacker:
      t.push_back({"resonance_1_1", pt.kappa - 1});
      t.push_back({"resonance_1_2", pt.kappa + 1});
      t.push_back({"resonance_1_3", pt.kappa + 0.5});
      t.push_back({"resonance_1_4", pt.kappa});
      t.push_back({"fold_neimark_sacker", minus_one.real()});
      t.push_back({"flip_neimark_sacker", plus_one.real()});
      break;
  }
  return t;
}

bool HasComplexPairNearCircle(BifurcationType type, const BifurcationCurvePoint& pt) {
  const std::vector<Eigen::Index> crit = Critical(type, pt.multipliers, pt.kappa);
  for (Eigen::Index i = 0; i < pt.multipliers.size(); ++i) {
    if (std::find(crit.begin(), crit.end(), i) != crit.end()) continue;
    const std::complex<double> m = pt.multipliers(i);
    if (std::abs(m.imag()) > 1e-7 && std::abs(std::abs(m) - 1) < 0.1) return true;
  }
  return false;
}

// A point of the curve at arclength s along the chord from U0 = (u0, p1_0 / s1) in the direction
// t (unit, in the scaled space (u, p1 / s1), the engine's with parameter weight 1 / s1): the
// engine's corrector on the augmented system with the hyperplane t . (U - U0) = s, from the guess
// (u, p1). True with (u, p1) corrected.
bool CorrectAcrossChord(continuation_internal::Engine& engine, const VectorXd& U0,
                        const VectorXd& t, double s, VectorXd* u, double* p1, std::string* why) {
  const continuation_internal::Correction c =
      engine.Correct(engine.Scaled(*u, *p1), t, t.dot(U0) + s, nullptr, nullptr);
  if (!c.ok) {
    *why = "no point on the curve across the chord: " + c.why;
    return false;
  }
  *u = c.u.head(engine.n());
  *p1 = engine.Lambda(c.u);
  return true;
}

// The value of test function `index` at the corrected curve point (u, p1), with the point's
// multipliers and (only where the test needs it) normal form.
bool TestAt(BifurcationCurveProblem& curve, BifurcationType type, size_t index,
            const VectorXd& u, double p1, VectorXd* orientation, BifurcationCurvePoint* pt,
            double* value) {
  pt->parameter = p1;
  pt->second = curve.SecondParameter(u);
  pt->kappa = curve.Kappa(u);
  Eigen::VectorXcd mu;
  if (curve.Multipliers(u, p1, MatrixXd(), &mu) != EvalStatus::kOk) return false;
  std::sort(mu.data(), mu.data() + mu.size(),
            [](const std::complex<double>& l, const std::complex<double>& r) {
              if (std::abs(l) != std::abs(r)) return std::abs(l) > std::abs(r);
              return l.imag() > r.imag();
            });
  pt->multipliers = mu;
  pt->normal_form = kNaN;
  pt->normal_form_test = kNaN;
  const std::string name = TestFunctions(type, *pt)[index].name;
  if (name == "cusp" || name == "generalized_flip") {
    VectorXd o = *orientation;
    pt->normal_form = curve.NormalFormCoefficient(u, p1, &o, &pt->normal_form_test);
  }
  *value = TestFunctions(type, *pt)[index].value;
  return std::isfinite(*value);
}

// Locates the zero of test function `index` between curve points a and b (values fa, fb of
// opposite signs) by the Illinois variant of regula falsi in the chord's arclength, each trial
// corrected onto the curve by the continuation engine's corrector (its work counted in
// *counters). Fills cp's located fields, or its message where it fails.
void LocateCodimTwo(BifurcationCurveProblem& curve, const BifurcationCurveOptions& options,
                    const ContinuationOptions& c, size_t index, const BranchPoint& a,
                    const BranchPoint& b, double fa, double fb, const VectorXd& orientation,
                    ContinuationCounters* counters, CodimTwoPoint* cp) {
  const int d = curve.dimension();
  ContinuationOptions scaled = c;
  scaled.parameter_weight = 1 / curve.parameter_scale();
  continuation_internal::Engine engine(curve, scaled, counters);
  const VectorXd Ua = engine.Scaled(a.x, a.parameter), Ub = engine.Scaled(b.x, b.parameter);
  const double length = (Ub - Ua).norm();
  if (!(length > 0) || !curve.SetBordersAt(a.x, a.parameter)) {
    cp->message = "the curve cannot be evaluated between the two points";
    return;
  }
  const VectorXd t = (Ub - Ua) / length;
  // The bracket [lo, hi] in the chord's arclength, with the corrected points at its ends.
  double s_lo = 0, s_hi = length, f_lo = fa, f_hi = fb;
  VectorXd U_lo = Ua, U_hi = Ub;
  int side = 0;  // the end kept by the last two steps (Illinois: halve its value)
  double last_p1 = kNaN, last_p2 = kNaN, last_s = kNaN;
  VectorXd orient = orientation;
  constexpr int kMaxIterations = 60;
  for (int it = 1; it <= kMaxIterations; ++it) {
    double s = s_lo - f_lo * (s_hi - s_lo) / (f_hi - f_lo);
    if (!(s > s_lo && s < s_hi)) s = 0.5 * (s_lo + s_hi);
    const VectorXd guess = U_lo + (s - s_lo) / (s_hi - s_lo) * (U_hi - U_lo);
    VectorXd u = guess.head(d);
    double p1 = engine.Lambda(guess);
    std::string why;
    ++counters->location_corrections;
    if (!CorrectAcrossChord(engine, Ua, t, s, &u, &p1, &why)) {
      cp->message = why;
      return;
    }
    BifurcationCurvePoint pt;
    double f = kNaN;
    if (!TestAt(curve, options.type, index, u, p1, &orient, &pt, &f)) {
      cp->message = "the test function cannot be evaluated near " + curve.ParameterName() +
                    " = " + NumberForMessage(p1);
      return;
    }
    const VectorXd U = engine.Scaled(u, p1);
    const double tol = options.codim2_tolerance;
    const bool converged = f == 0 || (std::abs(p1 - last_p1) <= tol &&
                                      std::abs(pt.second - last_p2) <= tol &&
                                      std::abs(s - last_s) <= tol);
    if (converged) {
      cp->located = true;
      cp->iterations = it;
      cp->parameter = p1;
      cp->second = pt.second;
      cp->kappa = pt.kappa;
      cp->multipliers = pt.multipliers;
      PointData data;
      data.outputs.resize(0);
      if (curve.Describe(u, p1, &data) == EvalStatus::kOk) cp->state = data.state;
      return;
    }
    last_p1 = p1;
    last_p2 = pt.second;
    last_s = s;
    if ((f > 0) == (f_lo > 0)) {
      s_lo = s, f_lo = f, U_lo = U;
      if (side == -1) f_hi /= 2;
      side = -1;
    } else {
      s_hi = s, f_hi = f, U_hi = U;
      if (side == 1) f_lo /= 2;
      side = 1;
    }
  }
  cp->message = "the secant on the test function did not settle within " +
                NumberForMessage(options.codim2_tolerance) + " in " +
                std::to_string(kMaxIterations) + " iterations";
}

}  // namespace

BifurcationCurveResult ContinueBifurcationCurve(const HybridModel& model,
                                                const BifurcationCurveOptions& options,
                                                const VectorXd& parameters,
                                                const VectorXd& state_guess,
                                                const VectorXd& discrete_state,
                                                const ContinuationOptions& continuation,
                                                const BifurcationCurveSearch& search) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgument(why);
  if (!continuation.IsValid(&why)) throw InvalidArgument(why);
  Require(search.span > 0 && search.max_points >= 2,
          "BifurcationCurveSearch: span must be positive and max_points at least 2");
  const int i1 = model.parameters().IndexOf(options.parameter, "model " + model.name());
  const int i2 = model.parameters().IndexOf(options.second, "model " + model.name());
  if (continuation.target == parameters(i1)) {
    throw InvalidArgument("the curve's end " + options.parameter + " = " +
                          std::to_string(continuation.target) +
                          " is its start value; give --to another value");
  }
  BifurcationCurveProblem curve(model, options, parameters, state_guess, discrete_state);
  BifurcationCurveResult r;
  r.type = options.type;
  r.parameter = options.parameter;
  r.second = options.second;
  r.state_names = curve.StateNames();
  r.output_names = curve.OutputNames();

  // 1. The bifurcation on the branch in p2 at p1's start value.
  LimitCycleProblemOptions lo;
  lo.parameter = options.second;
  lo.stride_map = options.stride_map;
  lo.jacobian = LimitCycleJacobian::kExact;
  LimitCycleProblem branch(model, lo, parameters, state_guess, discrete_state);
  const double p2_0 = parameters(i2);
  CycleOptions co;
  co.compute_floquet = false;
  const CycleResult start = branch.FindCycle(state_guess, p2_0, co);
  if (!start.converged()) {
    r.status = ContinuationStatus::kNoStartPoint;
    r.message = "no limit cycle at the start (" + options.second + " = " + std::to_string(p2_0) +
                "): " + start.message;
    return r;
  }
  const Variable& v2 = model.parameters()[i2];
  const double s2 = ParameterScale(v2, p2_0);
  const double lo_end = std::isfinite(v2.lower) ? v2.lower : p2_0 - search.span * s2;
  const double hi_end = std::isfinite(v2.upper) ? v2.upper : p2_0 + search.span * s2;
  std::vector<double> targets;
  const double aim = search.near.value_or(p2_0);
  if (aim < p2_0) {
    targets = {lo_end, hi_end};
  } else {
    targets = {hi_end, lo_end};
  }
  ContinuationOptions so = continuation;
  so.detect_bifurcations = true;
  so.max_points = search.max_points;
  so.parameter_weight = 1 / s2;
  so.initial_direction = 0;
  const Bifurcation* best = nullptr;
  std::vector<ContinuationResult> runs;
  runs.reserve(2);
  const long work0 = branch.WorkCount();
  for (double target : targets) {
    // An end on the bound itself may lie outside an open range: stop just inside it.
    double t = target;
    if ((t == v2.lower && v2.lower_open) || (t == v2.upper && v2.upper_open)) {
      t = p2_0 + (t - p2_0) * (1 - 1e-9);
    }
    if (t == p2_0) continue;
    so.target = t;
    // The run stops once it is farther beyond `aim` than the nearest bifurcation of the type it
    // has located: every later one along it is farther from `aim` (while it does not turn back).
    const double dir = t > p2_0 ? 1.0 : -1.0;
    const ContinuationCallback enough = [&](const Branch& b) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const Bifurcation& f : b.bifurcations) {
        if (f.type == options.type && f.located) nearest = std::min(nearest, std::abs(f.parameter - aim));
      }
      if (best != nullptr) nearest = std::min(nearest, std::abs(best->parameter - aim));
      return !((b.points.back().parameter - aim) * dir > nearest);
    };
    runs.push_back(Continue(branch, branch.FreeCoordinates(start.state), p2_0, so, enough));
    for (const Bifurcation& b : runs.back().branch.bifurcations) {
      if (b.type != options.type || !b.located) continue;
      if (best == nullptr || std::abs(b.parameter - aim) < std::abs(best->parameter - aim)) {
        best = &b;
      }
    }
    if (best != nullptr && search.near.has_value() == false) break;
  }
  r.start_branch_strides = branch.WorkCount() - work0;
  if (best == nullptr) {
    r.status = ContinuationStatus::kNoStartPoint;
    r.message = std::string("no ") + ToString(options.type) + " on the branch in " +
                options.second + " at " + options.parameter + " = " +
                std::to_string(parameters(i1)) + " (searched from " + std::to_string(p2_0) +
                " towards " + std::to_string(lo_end) + " and " + std::to_string(hi_end) + ")";
    return r;
  }
  r.start = *best;

  // 2. The curve.
  VectorXd u0;
  if (!curve.Start(best->x, best->parameter, parameters(i1), &u0, &why)) {
    r.status = ContinuationStatus::kNoStartPoint;
    r.message = "cannot start the curve at " + options.second + " = " +
                std::to_string(best->parameter) + ": " + why;
    return r;
  }
  ContinuationOptions c = continuation;
  c.detect_bifurcations = false;
  // Each point's normal-form coefficient and its test function while the borders are that
  // point's own, with the null vectors oriented continuously along the curve.
  std::vector<double> normal_forms, normal_form_tests;
  std::vector<VectorXd> orientations;
  VectorXd orientation;
  const ContinuationCallback record = [&](const Branch& b) {
    const BranchPoint& bp = b.points.back();
    orientations.push_back(orientation);
    double test = kNaN;
    normal_forms.push_back(curve.NormalFormCoefficient(bp.x, bp.parameter, &orientation, &test));
    normal_form_tests.push_back(test);
    return true;
  };
  const ContinuationResult cr = Continue(curve, u0, parameters(i1), c, record);
  r.status = cr.status;
  r.message = cr.message;
  r.counters = cr.counters;
  for (size_t k = 0; k < cr.branch.points.size(); ++k) {
    const BranchPoint& bp = cr.branch.points[k];
    BifurcationCurvePoint pt;
    pt.parameter = bp.parameter;
    pt.second = curve.SecondParameter(bp.x);
    pt.kappa = curve.Kappa(bp.x);
    pt.state = bp.data.state;
    pt.outputs = bp.data.outputs;
    pt.multipliers = bp.multipliers;
    pt.residual_norm = bp.residual_norm;
    pt.arclength = bp.arclength;
    pt.normal_form = k < normal_forms.size() ? normal_forms[k] : kNaN;
    pt.normal_form_test = k < normal_form_tests.size() ? normal_form_tests[k] : kNaN;
    r.points.push_back(std::move(pt));
  }

  // 3. Codimension-two points: sign changes of the test functions between consecutive points,
  // each located on the curve between them.
  for (size_t k = 0; k + 1 < r.points.size(); ++k) {
    const BifurcationCurvePoint& a = r.points[k];
    const BifurcationCurvePoint& b = r.points[k + 1];
    if (a.multipliers.size() == 0 || b.multipliers.size() == 0) continue;
    const std::vector<TestFunction> ta = TestFunctions(options.type, a);
    const std::vector<TestFunction> tb = TestFunctions(options.type, b);
    for (size_t i = 0; i < ta.size(); ++i) {
      const double fa = ta[i].value, fb = tb[i].value;
      if (!std::isfinite(fa) || !std::isfinite(fb) || fa == 0 || (fa > 0) == (fb > 0)) continue;
      if (ta[i].needs_complex_pair && !HasComplexPairNearCircle(options.type, a) &&
          !HasComplexPairNearCircle(options.type, b)) {
        continue;
      }
      const double s = fa / (fa - fb);
      CodimTwoPoint cp;
      cp.type = ta[i].name;
      cp.index = static_cast<int>(k);
      cp.interpolated_parameter = a.parameter + s * (b.parameter - a.parameter);
      cp.interpolated_second = a.second + s * (b.second - a.second);
      cp.parameter = cp.interpolated_parameter;
      cp.second = cp.interpolated_second;
      cp.kappa = a.kappa;
      cp.parameter_low = a.parameter;
      cp.parameter_high = b.parameter;
      // Point k's orientation: the one its normal form was computed along.
      const VectorXd orient = k + 1 < orientations.size() ? orientations[k + 1] : VectorXd();
      LocateCodimTwo(curve, options, c, i, cr.branch.points[k], cr.branch.points[k + 1], fa, fb,
                     orient, &r.counters, &cp);
      r.codim2.push_back(cp);
    }
  }
  // The curve's strides, those of the codimension-two locations included.
  r.counters.problem_work = curve.WorkCount();
  return r;
}

}  // namespace hybridgait
