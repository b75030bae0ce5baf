#include "multiple_shooting.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "hybridgait/core/errors.h"
#include "stride_cost.h"

namespace hybridgait::cycles_internal {

// Segment k's stride from its unknowns x_k, and its Jacobian there, each computed once per x_k.
class MultipleShooting::Segments {
 public:
  Segments(StrideMap& map, StrideJacobian& jacobian, const Eigen::VectorXd& y_base,
           const Eigen::VectorXd& p, std::vector<Eigen::VectorXd> z)
      : map_(map), jac_(jacobian), y_base_(y_base), p_(p), z_(std::move(z)), cache_(z_.size()) {}

  int count() const { return static_cast<int>(z_.size()); }

  // The stride of segment k from x (n values), with its Jacobian if `jacobian`; false (and the
  // reason in last_failure) if the stride or its Jacobian failed.
  bool At(int k, const double* x, bool jacobian) {
    Cache& c = cache_[static_cast<size_t>(k)];
    const Eigen::Map<const Eigen::VectorXd> xv(x, map_.num_unknowns());
    if (!(c.valid && c.x == xv)) {
      c.x = xv;
      c.valid = true;
      c.have_jacobian = false;
      Eigen::VectorXd y0, p;
      map_.Unpack(c.x, y_base_, z_[static_cast<size_t>(k)], p_, &y0, &p);
      c.ok = y0.allFinite();
      if (!c.ok) {
        c.message = "completing the section gave a non-finite state";
      } else {
        map_.Apply(y0, z_[static_cast<size_t>(k)], p_, &c.stride);
        c.ok = c.stride.ok() && c.stride.y_end.allFinite();
        if (!c.ok) c.message = c.stride.message.empty() ? "a non-finite end state" : c.stride.message;
      }
    }
    if (c.ok && jacobian && !c.have_jacobian) {
      Eigen::VectorXd y_in = y_base_;
      int i = 0;
      for (int s : map_.free_states()) y_in[s] = c.x[i++];
      jac_.Compute(y_in, z_[static_cast<size_t>(k)], p_, c.stride, map_.free_states(), {}, &c.d);
      if (!c.d.ok) {
        Fail(c.d.message);
        return false;
      }
      c.have_jacobian = true;
    }
    if (!c.ok) Fail(c.message);
    return c.ok;
  }
  const StrideResult& stride(int k) const { return cache_[static_cast<size_t>(k)].stride; }
  const StrideJacobianResult& derivatives(int k) const { return cache_[static_cast<size_t>(k)].d; }
  const Eigen::VectorXd& z(int k) const { return z_[static_cast<size_t>(k)]; }
  bool any_failure() const { return failures_ > 0; }
  const std::string& last_failure() const { return last_failure_; }

 private:
  struct Cache {
    bool valid = false, ok = false, have_jacobian = false;
    Eigen::VectorXd x;
    StrideResult stride;
    StrideJacobianResult d;
    std::string message;
  };
  void Fail(const std::string& why) {
    ++failures_;
    last_failure_ = why;
  }
  StrideMap& map_;
  StrideJacobian& jac_;
  Eigen::VectorXd y_base_, p_;
  std::vector<Eigen::VectorXd> z_;
  std::vector<Cache> cache_;
  long failures_ = 0;
  std::string last_failure_;
};

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Continuity at junction k: end_k(free states) - x_{k+1}, on the blocks [x_k, x_{k+1}].
class JunctionCost final : public ceres::CostFunction {
 public:
  JunctionCost(MultipleShooting::Segments& segments, const StrideMap& map, int k)
      : segments_(segments), map_(map), k_(k) {
    n_ = map_.num_unknowns();
    set_num_residuals(n_);
    mutable_parameter_block_sizes()->push_back(n_);
    mutable_parameter_block_sizes()->push_back(n_);
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const bool want = jacobians != nullptr && jacobians[0] != nullptr;
    if (!segments_.At(k_, x[0], want)) return false;
    const StrideResult& s = segments_.stride(k_);
    int i = 0;
    for (int st : map_.free_states()) {
      residuals[i] = s.y_end[st] - x[1][i];
      ++i;
    }
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      Eigen::Map<RowMajor> j(jacobians[0], n_, n_);
      const StrideJacobianResult& d = segments_.derivatives(k_);
      i = 0;
      for (int st : map_.free_states()) j.row(i++) = d.dyend.row(st);
    }
    if (jacobians[1] != nullptr) Eigen::Map<RowMajor>(jacobians[1], n_, n_) = -RowMajor::Identity(n_, n_);
    return true;
  }

 private:
  MultipleShooting::Segments& segments_;
  const StrideMap& map_;
  int k_, n_ = 0;
};

// Periodicity: end_{N-1}(periodic) - start_0(periodic), on [x_{N-1}, x_0] (on [x_0] if N = 1).
class ClosingCost final : public ceres::CostFunction {
 public:
  ClosingCost(MultipleShooting::Segments& segments, const StrideMap& map)
      : segments_(segments), map_(map), last_(segments.count() - 1) {
    n_ = map_.num_unknowns();
    m_ = static_cast<int>(map_.periodic_states().size());
    set_num_residuals(m_);
    mutable_parameter_block_sizes()->push_back(n_);
    if (last_ > 0) mutable_parameter_block_sizes()->push_back(n_);
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const double* x_first = last_ > 0 ? x[1] : x[0];
    const bool want_last = jacobians != nullptr && jacobians[0] != nullptr;
    const bool want_first = jacobians != nullptr && (last_ > 0 ? jacobians[1] : jacobians[0]) != nullptr;
    if (!segments_.At(0, x_first, want_first)) return false;
    const Eigen::VectorXd start = segments_.stride(0).y_start;
    if (!segments_.At(last_, x[0], want_last)) return false;
    const StrideResult& s = segments_.stride(last_);
    int i = 0;
    for (int st : map_.periodic_states()) residuals[i++] = s.y_end[st] - start[st];
    if (jacobians == nullptr) return true;
    if (last_ == 0) {
      if (jacobians[0] == nullptr) return true;
      Eigen::Map<RowMajor> j(jacobians[0], m_, n_);
      const StrideJacobianResult& d = segments_.derivatives(0);
      i = 0;
      for (int st : map_.periodic_states()) j.row(i++) = d.dyend.row(st) - d.dystart.row(st);
      return true;
    }
    if (jacobians[0] != nullptr) {
      Eigen::Map<RowMajor> j(jacobians[0], m_, n_);
      const StrideJacobianResult& d = segments_.derivatives(last_);
      i = 0;
      for (int st : map_.periodic_states()) j.row(i++) = d.dyend.row(st);
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<RowMajor> j(jacobians[1], m_, n_);
      const StrideJacobianResult& d = segments_.derivatives(0);
      i = 0;
      for (int st : map_.periodic_states()) j.row(i++) = -d.dystart.row(st);
    }
    return true;
  }

 private:
  MultipleShooting::Segments& segments_;
  const StrideMap& map_;
  int last_, n_ = 0, m_ = 0;
};

// The equations at the segments' starts xs: residuals, their references (for the scaled test)
// and, with `jacobian`, the assembled Jacobian. False if a segment failed there.
bool Equations(MultipleShooting::Segments& segments, const StrideMap& map,
               const std::vector<Eigen::VectorXd>& xs, bool jacobian, Eigen::VectorXd* r,
               Eigen::VectorXd* ref, Eigen::MatrixXd* j) {
  const int n_seg = segments.count();
  const int n = map.num_unknowns();
  const int m_p = static_cast<int>(map.periodic_states().size());
  const int m = (n_seg - 1) * n + m_p;
  r->resize(m);
  ref->resize(m);
  if (jacobian) j->setZero(m, n_seg * n);
  for (int k = 0; k < n_seg; ++k) {
    if (!segments.At(k, xs[static_cast<size_t>(k)].data(), jacobian)) return false;
  }
  for (int k = 0; k + 1 < n_seg; ++k) {
    const StrideResult& s = segments.stride(k);
    int i = 0;
    for (int st : map.free_states()) {
      const int row = k * n + i;
      (*r)[row] = s.y_end[st] - xs[static_cast<size_t>(k + 1)][i];
      (*ref)[row] = xs[static_cast<size_t>(k + 1)][i];
      if (jacobian) {
        j->block(row, k * n, 1, n) = segments.derivatives(k).dyend.row(st);
        (*j)(row, (k + 1) * n + i) -= 1;
      }
      ++i;
    }
  }
  const StrideResult& first = segments.stride(0);
  const StrideResult& last = segments.stride(n_seg - 1);
  int i = 0;
  for (int st : map.periodic_states()) {
    const int row = (n_seg - 1) * n + i++;
    (*r)[row] = last.y_end[st] - first.y_start[st];
    (*ref)[row] = first.y_start[st];
    if (jacobian) {
      j->block(row, (n_seg - 1) * n, 1, n) += segments.derivatives(n_seg - 1).dyend.row(st);
      j->block(row, 0, 1, n) -= segments.derivatives(0).dystart.row(st);
    }
  }
  return true;
}

// Stops Ceres once the accepted point satisfies every equation to the tolerance. Ceres writes
// the accepted point into the parameter blocks before the callbacks (update_state_every_iteration),
// and has just evaluated the segments there, so this integrates nothing.
class StopWhenSolved final : public ceres::IterationCallback {
 public:
  StopWhenSolved(MultipleShooting::Segments& segments, const StrideMap& map,
                 const std::vector<Eigen::VectorXd>& xs, double tolerance)
      : segments_(segments), map_(map), xs_(xs), tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration > 0 && !summary.step_is_successful) return ceres::SOLVER_CONTINUE;
    Eigen::VectorXd r, ref;
    Eigen::MatrixXd unused;
    if (!Equations(segments_, map_, xs_, false, &r, &ref, &unused)) return ceres::SOLVER_CONTINUE;
    return ScaledResidual(r, ref) <= tolerance_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                : ceres::SOLVER_CONTINUE;
  }

 private:
  MultipleShooting::Segments& segments_;
  const StrideMap& map_;
  const std::vector<Eigen::VectorXd>& xs_;
  double tolerance_;
};

}  // namespace

MultipleShooting::MultipleShooting(StrideMap& segment_map, StrideJacobian& jacobian,
                                   const CycleOptions& options, int segments)
    : map_(segment_map), jacobian_(jacobian), options_(options), segments_(segments) {
  Require(segments_ >= 1, "multiple shooting needs at least one segment");
  Require(map_.free_parameters().empty() && options_.extra_equations.empty(),
          "multiple shooting takes no free parameters or extra equations; search with single "
          "shooting");
  std::vector<int> missing;
  for (int s : map_.section_states()) {
    if (std::find(map_.free_states().begin(), map_.free_states().end(), s) ==
        map_.free_states().end()) {
      missing.push_back(s);
    }
  }
  if (!missing.empty()) {
    std::vector<std::string> names;
    for (int s : missing) names.push_back(map_.model().continuous_states()[s].name);
    throw InvalidArgument("multiple shooting varies every section coordinate at each junction; "
                          "not free: " + JoinNames(names) +
                          "; make every section coordinate free (omit --free) or use single "
                          "shooting");
  }
}

MultipleShooting::~MultipleShooting() = default;

ShootingOutcome MultipleShooting::Solve(const Eigen::VectorXd& y_base, const Eigen::VectorXd& z,
                                        const Eigen::VectorXd& p) {
  ShootingOutcome out;
  const int n = map_.num_unknowns();
  const Eigen::VectorXd x_guess = map_.Pack(y_base, p);
  // The segments' starts along the guess's strides.
  std::vector<Eigen::VectorXd> xs(static_cast<size_t>(segments_), x_guess);
  std::vector<Eigen::VectorXd> zs(static_cast<size_t>(segments_), z);
  {
    StrideResult s;
    for (int k = 0; k + 1 < segments_; ++k) {
      Eigen::VectorXd y0, pk;
      map_.Unpack(xs[static_cast<size_t>(k)], y_base, zs[static_cast<size_t>(k)], p, &y0, &pk);
      if (!y0.allFinite()) break;
      map_.Apply(y0, zs[static_cast<size_t>(k)], p, &s);
      if (!s.ok() || !s.y_end.allFinite()) break;
      Eigen::VectorXd next(n);
      int i = 0;
      for (int st : map_.free_states()) next[i++] = s.y_end[st];
      xs[static_cast<size_t>(k + 1)] = next;
      zs[static_cast<size_t>(k + 1)] = s.z_end;
    }
  }
  Segments segments(map_, jacobian_, y_base, p, zs);
  Eigen::VectorXd r, ref;
  Eigen::MatrixXd j;
  if (!segments.At(0, xs[0].data(), false)) {
    out.fell_from_guess = true;
    out.last_failure = segments.last_failure();
    return out;
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (Eigen::VectorXd& x : xs) problem.AddParameterBlock(x.data(), n);
  for (int k = 0; k + 1 < segments_; ++k) {
    problem.AddResidualBlock(new JunctionCost(segments, map_, k), nullptr,
                             xs[static_cast<size_t>(k)].data(),
                             xs[static_cast<size_t>(k + 1)].data());
  }
  if (segments_ == 1) {
    problem.AddResidualBlock(new ClosingCost(segments, map_), nullptr, xs[0].data());
  } else {
    problem.AddResidualBlock(new ClosingCost(segments, map_), nullptr, xs.back().data(),
                             xs[0].data());
  }
  ceres::Solver::Options so = SearchSolverOptions(options_);
  // The Jacobian is block bidiagonal: a sparse factorization once it is large, where Ceres has one.
  if (segments_ * n > 64 &&
      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  }
  so.update_state_every_iteration = true;
  StopWhenSolved stop(segments, map_, xs, options_.residual_tolerance);
  so.callbacks.push_back(&stop);
  ceres::Solve(so, &problem, &out.summary);
  out.iterations = out.summary.num_successful_steps + out.summary.num_unsuccessful_steps;

  out.x0 = xs[0];
  out.starts.resize(segments_, n);
  for (int k = 0; k < segments_; ++k) out.starts.row(k) = xs[static_cast<size_t>(k)].transpose();
  const StrideMap& map = map_;
  for (int k = 0; k + 1 < segments_; ++k) {
    for (int st : map.free_states()) {
      out.residual_names.push_back(map.model().continuous_states()[st].name + "@" +
                                   std::to_string(k + 1));
    }
  }
  for (int st : map.periodic_states()) {
    out.residual_names.push_back(map.model().continuous_states()[st].name);
  }
  const bool at_x = Equations(segments, map_, xs, false, &r, &ref, &j);
  out.any_failure = segments.any_failure();
  out.last_failure = segments.last_failure();
  if (at_x) {
    out.residuals = r;
    out.scaled_residual = ScaledResidual(r, ref);
    if (out.scaled_residual > options_.residual_tolerance &&
        Equations(segments, map_, xs, true, &r, &ref, &j)) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j);
      const auto& sv = svd.singularValues();
      out.rcond = sv.size() && sv[0] > 0 ? sv[sv.size() - 1] / sv[0] : 0.0;
    }
  } else {
    out.residuals = Eigen::VectorXd::Constant(static_cast<int>(out.residual_names.size()),
                                              std::numeric_limits<double>::quiet_NaN());
    out.scaled_residual = std::numeric_limits<double>::infinity();
  }
  return out;
}

}  // namespace hybridgait::cycles_internal
