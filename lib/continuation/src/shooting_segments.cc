#include "shooting_segments.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

ShootingSegments::ShootingSegments(const HybridModel& model, const StrideMapOptions& segment_map,
                                   int segments, bool exact, double parameter_step, int param)
    : map_(model, segment_map),
      jacobian_(map_, exact, parameter_step),
      segments_(segments),
      n_(map_.num_unknowns()),
      lambda_column_{param},
      strides_(static_cast<size_t>(segments)),
      derivatives_(static_cast<size_t>(segments)) {
  Require(map_.free_states() == map_.periodic_states(),
          "multiple shooting in continuation needs the same free and periodic states (the "
          "junctions match the free states); give the same names to both, or use single shooting");
  std::vector<std::string> missing;
  for (int s : map_.section_states()) {
    if (std::find(map_.free_states().begin(), map_.free_states().end(), s) ==
        map_.free_states().end()) {
      missing.push_back(model.continuous_states()[s].name);
    }
  }
  Require(missing.empty(), [&] {
    return "multiple shooting varies every section coordinate at each junction; not free: " +
           JoinNames(missing) + "; make every section coordinate free or use single shooting";
  });
}

std::vector<std::string> ShootingSegments::UnknownNames() const {
  std::vector<std::string> names = map_.UnknownNames();
  for (int k = 1; k < segments_; ++k) {
    for (int i = 0; i < n_; ++i) names.push_back(names[static_cast<size_t>(i)] + "@" + std::to_string(k));
  }
  return names;
}

long ShootingSegments::WorkCount() const {
  return map_.strides_simulated() + jacobian_.one_pass_strides();
}

bool ShootingSegments::Chain(const Eigen::VectorXd& x, const Eigen::VectorXd& y_base,
                             const Eigen::VectorXd& z, const Eigen::VectorXd& p, bool derivatives) {
  if (x.size() != dimension() || !x.allFinite()) return false;
  zk_ = z;
  for (int k = 0; k < segments_; ++k) {
    const auto xk = x.segment(static_cast<Eigen::Index>(k) * n_, n_);
    StrideResult& s = strides_[static_cast<size_t>(k)];
    if (derivatives) {
      // As LimitCycleProblem's exact Jacobian: the free states written into the base state, the
      // section completed inside (so the columns include the completion's derivatives).
      y_ = y_base;
      const std::vector<int>& free = map_.free_states();
      for (int j = 0; j < n_; ++j) y_[free[static_cast<size_t>(j)]] = xk[j];
      jacobian_.ApplyAndCompute(y_, zk_, p, free, lambda_column_, &s,
                                &derivatives_[static_cast<size_t>(k)]);
      if (!derivatives_[static_cast<size_t>(k)].ok) return false;
    } else {
      map_.Unpack(xk, y_base, zk_, p, &y_, &p_unused_);
      if (!y_.allFinite()) return false;
      map_.Apply(y_, zk_, p, &s);
    }
    if (!s.ok() || !s.y_end.allFinite()) return false;
    zk_ = s.z_end;
  }
  return true;
}

EvalStatus ShootingSegments::Residual(const Eigen::VectorXd& x, const Eigen::VectorXd& y_base,
                                      const Eigen::VectorXd& z, const Eigen::VectorXd& p,
                                      Eigen::VectorXd* residual) {
  if (!Chain(x, y_base, z, p, false)) return EvalStatus::kFailed;
  residual->resize(dimension());
  const std::vector<int>& free = map_.free_states();
  for (int k = 0; k < segments_; ++k) {
    const StrideResult& s = strides_[static_cast<size_t>(k)];
    for (int i = 0; i < n_; ++i) {
      const int st = free[static_cast<size_t>(i)];
      // Junction: the next start; closing: the completed start of segment 0.
      const double target = k + 1 < segments_ ? x[(k + 1) * n_ + i] : strides_[0].y_start[st];
      (*residual)[k * n_ + i] = s.y_end[st] - target;
    }
  }
  return residual->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

EvalStatus ShootingSegments::Jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& y_base,
                                      const Eigen::VectorXd& z, const Eigen::VectorXd& p,
                                      Eigen::MatrixXd* jacobian) {
  if (!Chain(x, y_base, z, p, true)) return EvalStatus::kFailed;
  const int m = dimension();
  jacobian->setZero(m, m + 1);
  const std::vector<int>& free = map_.free_states();
  for (int k = 0; k < segments_; ++k) {
    const StrideJacobianResult& d = derivatives_[static_cast<size_t>(k)];
    for (int i = 0; i < n_; ++i) {
      const int st = free[static_cast<size_t>(i)];
      const int row = k * n_ + i;
      jacobian->block(row, k * n_, 1, n_) += d.dyend.row(st).head(n_);
      (*jacobian)(row, m) += d.dyend(st, n_);
      if (k + 1 < segments_) {
        (*jacobian)(row, (k + 1) * n_ + i) -= 1;
      } else {
        const StrideJacobianResult& d0 = derivatives_[0];
        jacobian->block(row, 0, 1, n_) -= d0.dystart.row(st).head(n_);
        (*jacobian)(row, m) -= d0.dystart(st, n_);
      }
    }
  }
  return jacobian->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

Eigen::VectorXcd ShootingSegments::Multipliers(const Eigen::MatrixXd& jacobian) const {
  Eigen::MatrixXd residual_jacobian = Eigen::MatrixXd::Zero(n_, n_ + 1);
  if (segments_ == 1) {
    residual_jacobian = jacobian;
  } else {
    // Junction blocks are A_k; the closing block at column block N-1 is A_{N-1} alone (segment
    // 0's start enters at column block 0, as the identity on the free states).
    Eigen::MatrixXd monodromy = Eigen::MatrixXd::Identity(n_, n_);
    for (int k = 0; k < segments_; ++k) {
      monodromy = jacobian.block(k * n_, k * n_, n_, n_) * monodromy;
    }
    residual_jacobian.leftCols(n_) = monodromy - Eigen::MatrixXd::Identity(n_, n_);
  }
  return MapMultipliersFromResidualJacobian(residual_jacobian);
}

}  // namespace hybridgait
