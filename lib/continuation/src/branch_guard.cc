// The guard of a new branch against its corrector converging back onto the branch it was born on
// (branch_switching.h: AwayFromOldBranch).
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "hybridgait/continuation/branch_switching.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

// The old branch as a polyline in the scaled space (x, w lambda), the bifurcation among its
// vertices in the order of arclength.
class OldBranch {
 public:
  OldBranch(const Branch& old, const Bifurcation& at, double w) : w_(w) {
    bool inserted = false;
    for (const BranchPoint& p : old.points) {
      if (!inserted && p.arclength > at.arclength) {
        vertices_.push_back(Scaled(at.x, at.parameter));
        inserted = true;
      }
      vertices_.push_back(Scaled(p.x, p.parameter));
    }
    if (!inserted) vertices_.push_back(Scaled(at.x, at.parameter));
  }

  // Distance of (x, lambda) from the polyline.
  double Distance(const Eigen::VectorXd& x, double lambda) const {
    const Eigen::VectorXd u = Scaled(x, lambda);
    double best = (u - vertices_.front()).norm();
    for (size_t k = 0; k + 1 < vertices_.size(); ++k) {
      const Eigen::VectorXd& a = vertices_[k];
      const Eigen::VectorXd ab = vertices_[k + 1] - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((u - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, (u - a - t * ab).norm());
    }
    return best;
  }

 private:
  Eigen::VectorXd Scaled(const Eigen::VectorXd& x, double lambda) const {
    Eigen::VectorXd u(x.size() + 1);
    u.head(x.size()) = x;
    u(x.size()) = w_ * lambda;
    return u;
  }
  double w_;
  std::vector<Eigen::VectorXd> vertices_;
};

}  // namespace

ContinuationGuard AwayFromOldBranch(const Branch& old, const Bifurcation& at,
                                    double parameter_weight) {
  Require(at.x.size() > 0 && std::isfinite(at.parameter),
          "AwayFromOldBranch: the bifurcation has no point");
  for (const BranchPoint& p : old.points) {
    Require(p.x.size() == at.x.size(), "AwayFromOldBranch: the old branch's points have " +
                                           std::to_string(p.x.size()) +
                                           " unknowns, the bifurcation " +
                                           std::to_string(at.x.size()));
  }
  auto line = std::make_shared<const OldBranch>(old, at, parameter_weight);
  return [line](const Branch& branch, const BranchPoint& candidate, std::string* why) {
    if (branch.points.empty() || candidate.x.size() != branch.points.back().x.size()) return true;
    const BranchPoint& last = branch.points.back();
    const double before = line->Distance(last.x, last.parameter);
    const double now = line->Distance(candidate.x, candidate.parameter);
    if (now >= 0.5 * before) return true;
    if (why != nullptr) {
      *why = "the step to " + branch.parameter + " = " + NumberForMessage(candidate.parameter) +
             " came " + NumberForMessage(now) + " from the branch it was born on (the last point " +
             NumberForMessage(before) + "): converged back onto it";
    }
    return false;
  };
}

}  // namespace hybridgait
