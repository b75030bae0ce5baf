// The bifurcation tree: continue, switch at every period doubling and branch point, continue the
// new branches, breadth first (bifurcation_tree.h).
#include "hybridgait/continuation/bifurcation_tree.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <utility>

#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

// The side (sign of parameter - the bifurcation's) on which the branch is unstable next to
// bifurcation `f`, from its points on either side; 0 if both sides have the same stability or
// one has no multipliers.
int UnstableSide(const Branch& b, const Bifurcation& f) {
  const BranchPoint* before = nullptr;
  const BranchPoint* after = nullptr;
  for (const BranchPoint& p : b.points) {
    if (p.arclength < f.arclength) before = &p;
    if (p.arclength > f.arclength && after == nullptr) after = &p;
  }
  if (before == nullptr || after == nullptr || !before->has_multipliers ||
      !after->has_multipliers || before->stable == after->stable) {
    return 0;
  }
  const BranchPoint& unstable = before->stable ? *after : *before;
  const double side = unstable.parameter - f.parameter;
  return (side > 0) - (side < 0);
}

}  // namespace

bool BifurcationTreeOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!continuation.IsValid(why)) return false;
  if (!switching.IsValid(why)) return false;
  if (max_period < 2 || max_period > 1024) {
    return fail("max_period = " + std::to_string(max_period) +
                " is invalid; give 2..1024 (a period doubling's branch has twice its parent's "
                "period)");
  }
  if (max_depth < 1 || max_depth > 32) {
    return fail("max_depth = " + std::to_string(max_depth) + " is invalid; give 1..32");
  }
  if (switch_at && !std::isfinite(*switch_at)) return fail("switch_at is not finite");
  if (!(switch_at_tolerance > 0)) {
    return fail("switch_at_tolerance = " + NumberForMessage(switch_at_tolerance) +
                " is invalid; give a value > 0");
  }
  return true;
}

BifurcationTree ContinueBifurcationTree(const PeriodicProblemFactory& make,
                                        const Eigen::VectorXd& x0, double lambda0,
                                        const BifurcationTreeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgument(why);
  const double lo = std::min(lambda0, options.continuation.target);
  const double hi = std::max(lambda0, options.continuation.target);
  std::map<int, std::unique_ptr<ContinuationProblem>> problems;
  std::map<int, long> work0;
  const auto problem = [&](int period) -> ContinuationProblem& {
    auto it = problems.find(period);
    if (it == problems.end()) {
      std::unique_ptr<ContinuationProblem> p = make(period);
      Require(p != nullptr, "ContinueBifurcationTree: no problem for period " +
                                std::to_string(period));
      work0[period] = p->WorkCount();
      it = problems.emplace(period, std::move(p)).first;
    }
    return *it->second;
  };

  BifurcationTree tree;
  tree.ok = true;
  const auto fail = [&tree](const std::string& m) {
    if (tree.ok) tree.message = m;
    tree.ok = false;
  };
  // A branch stops where it leaves [lo, hi] (a new branch that folds back, say).
  const double margin = 1e-12 * std::max(1.0, hi - lo);
  const ContinuationCallback in_range = [&](const Branch& b) {
    const double v = b.points.back().parameter;
    return v >= lo - margin && v <= hi + margin;
  };
  const auto run = [&](TreeBranch* tb, const Eigen::VectorXd& x, double lambda, int direction,
                       double first_step, const ContinuationGuard& guard) {
    ContinuationOptions copt = options.continuation;
    copt.initial_step = std::clamp(first_step, copt.min_step, copt.initial_step);
    copt.target = direction > 0 ? hi : lo;
    copt.initial_direction = direction;
    tb->result = Continue(problem(tb->period), x, lambda, copt, in_range, guard);
    if (tb->result.status == ContinuationStatus::kStopped) {
      tb->result.message = "left the range [" + NumberForMessage(lo) + ", " + NumberForMessage(hi) +
                           "] of " + tb->result.branch.parameter + " at " +
                           NumberForMessage(tb->result.branch.points.back().parameter);
    }
    tb->bifurcations.assign(tb->result.branch.bifurcations.size(), TreeBifurcation{});
  };

  {
    TreeBranch root;
    root.id = 0;
    run(&root, x0, lambda0, options.continuation.target > lambda0 ? 1 : -1,
        options.continuation.initial_step, {});
    if (!root.result.ok()) fail("the first branch: " + root.result.message);
    tree.branches.push_back(std::move(root));
  }
  if (options.switch_at) {
    const Branch& b = tree.branches[0].result.branch;
    const double v = *options.switch_at;
    const bool found = std::any_of(b.bifurcations.begin(), b.bifurcations.end(),
                                   [&](const Bifurcation& f) {
                                     return (f.type == BifurcationType::kPeriodDoubling ||
                                             f.type == BifurcationType::kBranchPoint) &&
                                            std::abs(f.parameter - v) <=
                                                options.switch_at_tolerance * std::max(1.0, std::abs(v));
                                   });
    if (!found) {
      std::string known;
      for (const Bifurcation& f : b.bifurcations) {
        known += (known.empty() ? "" : ", ") + std::string(ToString(f.type)) + " at " +
                 NumberForMessage(f.parameter, 12);
      }
      throw InvalidArgument("no period doubling or branch point at " + b.parameter + " = " +
                            NumberForMessage(v, 12) + " on the first branch (" +
                            (known.empty() ? std::string("it has no bifurcations") : known) +
                            "); give one of its values");
    }
  }

  std::deque<int> queue{0};
  while (!queue.empty()) {
    const int id = queue.front();
    queue.pop_front();
    const int period = tree.branches[static_cast<size_t>(id)].period;
    const int depth = tree.branches[static_cast<size_t>(id)].depth;
    const size_t count = tree.branches[static_cast<size_t>(id)].result.branch.bifurcations.size();
    for (size_t i = 0; i < count; ++i) {
      // Copies: tree.branches grows below.
      const Bifurcation f = tree.branches[static_cast<size_t>(id)].result.branch.bifurcations[i];
      TreeBifurcation info;
      ContinuationProblem& own = problem(period);
      if (f.located && (f.type == BifurcationType::kPeriodDoubling ||
                        f.type == BifurcationType::kFold)) {
        info.normal_form = ComputeNormalForm(own, f, options.continuation, options.switching);
        info.criticality = info.normal_form.criticality;
        if (!info.normal_form.ok) info.note = info.normal_form.message;
      }
      const bool pd = f.type == BifurcationType::kPeriodDoubling;
      const bool bp = f.type == BifurcationType::kBranchPoint && options.switch_at_branch_points;
      bool wanted = pd || bp;
      if (wanted && id == 0 && options.switch_at) {
        wanted = std::abs(f.parameter - *options.switch_at) <=
                 options.switch_at_tolerance * std::max(1.0, std::abs(*options.switch_at));
      }
      const int child_period = pd ? 2 * period : period;
      if (wanted && !f.located) {
        info.note = "not switched: detected but not located";
        wanted = false;
      } else if (wanted && depth + 1 > options.max_depth) {
        info.note = "not switched: max_depth " + std::to_string(options.max_depth) + " reached";
        wanted = false;
      } else if (wanted && child_period > options.max_period) {
        info.note = "not switched: period " + std::to_string(child_period) + " > max_period " +
                    std::to_string(options.max_period);
        wanted = false;
      }
      if (wanted) {
        info.switched = true;
        const Branch branch_copy = tree.branches[static_cast<size_t>(id)].result.branch;
        const BranchSwitch sw =
            pd ? SwitchAtPeriodDoubling(own, problem(child_period), f, options.continuation,
                                        options.switching)
               : SwitchAtBranchPoint(own, branch_copy, f, options.continuation, options.switching);
        if (!sw.ok) {
          info.note = sw.message;
          fail(sw.message);
        }
        for (const BranchStart& s : sw.starts) {
          if (!(s.parameter > lo && s.parameter < hi)) {
            info.note = "the new branch starts at " + NumberForMessage(s.parameter, 12) +
                        ", outside the range; not continued";
            continue;
          }
          TreeBranch child;
          child.id = static_cast<int>(tree.branches.size());
          child.parent = id;
          child.period = child_period;
          child.depth = depth + 1;
          child.born_type = f.type;
          child.born_at = f.parameter;
          child.born_index = static_cast<int>(i);
          // Away from the bifurcation; a transcritical daughter through it: along its direction.
          const int direction = s.side != 0 ? s.side : (s.direction(s.direction.size() - 1) >= 0 ? 1 : -1);
          // The first step no longer than the distance from the bifurcation, so that it does
          // not jump back across it onto the old branch,
          // and keeping its corrector off the old branch (which it crosses at the bifurcation).
          run(&child, s.x, s.parameter, direction, s.amplitude,
              AwayFromOldBranch(branch_copy, f, options.continuation.parameter_weight));
          info.children.push_back(child.id);
          if (info.switched_side == 0) info.switched_side = s.side;
          queue.push_back(child.id);
          tree.branches.push_back(std::move(child));
        }
        if (pd && info.normal_form.ok && info.normal_form.side != 0 && info.switched_side != 0) {
          info.agrees = info.normal_form.side == info.switched_side;
        }
        if (bp && info.switched_side != 0) {
          const int unstable = UnstableSide(branch_copy, f);
          if (unstable != 0) {
            info.criticality = unstable == info.switched_side ? Criticality::kSupercritical
                                                              : Criticality::kSubcritical;
          }
        }
      }
      tree.branches[static_cast<size_t>(id)].bifurcations[i] = std::move(info);
    }
  }
  for (const auto& [period, p] : problems) {
    if (p->WorkCount() >= 0) tree.problem_work += p->WorkCount() - work0[period];
  }
  if (tree.ok) {
    tree.message = std::to_string(tree.branches.size()) + " branch" +
                   (tree.branches.size() == 1 ? "" : "es") + " over " +
                   tree.branches[0].result.branch.parameter + " in [" + NumberForMessage(lo) +
                   ", " + NumberForMessage(hi) + "]";
  }
  return tree;
}

}  // namespace hybridgait
