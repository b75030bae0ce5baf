// The tracer: predictor along the tangent, correction, step control, landing on the target.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "continuation_engine.h"
#include "hybridgait/core/errors.h"

namespace hybridgait::continuation_internal {

void Tracer::Run(double ds, MatrixXd last_jacobian, long points_done) {
  const int n = e_.n();
  std::vector<BranchPoint>& pts = r_.branch.points;
  long points = points_done;
  std::string last_failure;
  while (true) {
    if (points >= o_.max_points) {
      Finish(ContinuationStatus::kMaxPoints,
             "stopped after max_points = " + std::to_string(o_.max_points) + " points at " +
                 r_.branch.parameter + " = " + NumberForMessage(pts.back().parameter) +
                 " before the target " + NumberForMessage(o_.target));
      return;
    }
    const BranchPoint& pk = pts.back();
    const VectorXd uk = e_.Scaled(pk.x, pk.parameter);
    const VectorXd& tk = pk.tangent;
    Correction c = e_.Correct(uk + ds * tk, tk, tk.dot(uk) + ds, nullptr, &last_jacobian);
    BranchPoint p;
    MatrixXd jac;
    std::string why = c.why;
    bool ok = c.ok && e_.MakePoint(c, nullptr, tk, &p, &jac, &why);
    if (ok) {
      const double angle = std::acos(std::clamp(p.tangent.dot(tk), -1.0, 1.0));
      if (angle > o_.max_tangent_angle) {
        ok = false;
        why = "the tangent turned by " + NumberForMessage(angle) + " rad > max_tangent_angle " +
              NumberForMessage(o_.max_tangent_angle) + " at " + r_.branch.parameter + " = " +
              NumberForMessage(p.parameter);
      }
    }
    double s = ds;
    bool landed = false;
    if (ok && (pk.parameter - o_.target) * (p.parameter - o_.target) <= 0) {
      // The step crossed the target: land on it exactly, lambda fixed, from the interpolated x.
      const double f = (o_.target - pk.parameter) / (p.parameter - pk.parameter);
      VectorXd guess = uk + f * (e_.Scaled(p.x, p.parameter) - uk);
      const double target = o_.target;
      guess(n) = e_.w() * target;
      VectorXd en = VectorXd::Zero(n + 1);
      en(n) = 1;
      Correction cl = e_.Correct(guess, en, e_.w() * target, &target, &jac);
      BranchPoint pl;
      MatrixXd jl;
      std::string whyl = cl.why;
      if (cl.ok && e_.MakePoint(cl, &target, tk, &pl, &jl, &whyl)) {
        p = pl;
        jac = jl;
        s = tk.dot(e_.Scaled(p.x, p.parameter) - uk);
        landed = true;
      } else {
        ok = false;
        why = "landing on the target failed: " + whyl;
      }
    }
    if (ok && guard_ && !guard_(r_.branch, p, &why)) ok = false;
    if (!ok) {
      ++r_.counters.steps_rejected;
      if (ds <= o_.min_step * (1 + 1e-12)) {
        Finish(ContinuationStatus::kLostBranch,
               "lost the branch after " + r_.branch.parameter + " = " +
                   NumberForMessage(pk.parameter) + ": no step down to min_step = " +
                   NumberForMessage(o_.min_step) + " converged; last: " + why);
        return;
      }
      ds = std::max(ds * o_.step_shrink, o_.min_step);
      continue;
    }
    p.step = s;
    p.arclength = pk.arclength + s;
    if (o_.detect_bifurcations) Detect(static_cast<int>(pts.size()) - 1, p, s, last_jacobian, jac);
    pts.push_back(std::move(p));
    ++points;
    ++r_.counters.points;
    if (landed) {
      Finish(ContinuationStatus::kReachedEnd, "reached " + r_.branch.parameter + " = " +
                                                  NumberForMessage(o_.target) + " after " +
                                                  std::to_string(pts.size()) + " points");
      return;
    }
    if (callback_ && !callback_(r_.branch)) {
      Finish(ContinuationStatus::kStopped, "stopped by the callback at " + r_.branch.parameter +
                                               " = " + NumberForMessage(pts.back().parameter));
      return;
    }
    // The chord corrector converges linearly: one iteration more than Newton's for the same
    // predictor error.
    if (c.iterations <= o_.easy_iterations + (o_.corrector == CorrectorMethod::kNewton ? 1 : 0)) {
      ds = std::min(ds * o_.step_growth, o_.max_step);
    }
    last_jacobian = jac;
  }
}

void Tracer::Finish(ContinuationStatus status, std::string message) {
  r_.status = status;
  r_.message = std::move(message);
  if (callback_ && status == ContinuationStatus::kReachedEnd) callback_(r_.branch);
}

}  // namespace hybridgait::continuation_internal
