// Branch switching, normal forms and the bifurcation tree on maps with closed-form cascades: the
// logistic map (period doublings at r = 3, 1 + sqrt 6, 3.5440903595519...), a flip with a
// quadratic coupling to a contracting coordinate (normal-form coefficient +-2 by the centre
// manifold), and a fold.
#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hybridgait/continuation/bifurcation_tree.h"
#include "hybridgait/continuation/branch_switching.h"
#include "hybridgait/core/errors.h"
#include "test_problems.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;

// The logistic map applied `period` times.
class IteratedLogistic : public FixedPointProblem {
 public:
  explicit IteratedLogistic(int period) : period_(period) {}
  int dimension() const override { return 1; }
  std::string ParameterName() const override { return "r"; }
  std::vector<std::string> UnknownNames() const override { return {"x"}; }
  EvalStatus Map(const Eigen::VectorXd& x, double r, Eigen::VectorXd* next) override {
    double v = x(0);
    for (int k = 0; k < period_; ++k) v = r * v * (1 - v);
    (*next)(0) = v;
    return EvalStatus::kOk;
  }

 private:
  int period_;
};

// (x, y) -> (-(1 + l) x + s x y, y / 2 + x^2), applied `period` times: the fixed point 0 doubles
// its period at l = 0 with q = p = (1, 0). On the centre manifold of the 2-cycle y = 2 x^2, so
// x^2 = s l / 2: the normal-form coefficient is c = 2 s (Kuznetsov's formula: B(q,q) = (0, 2),
// (I - A)^{-1} B(q,q) = (0, 4), 1/2 <p, B(q, (0, 4))> = 2 s), the period-2 orbit lies on the side
// sign(s) with (l - 0) / x^2 = 2 s, and mu' = -1.
class CoupledFlip : public FixedPointProblem {
 public:
  CoupledFlip(int period, double s) : period_(period), s_(s) {}
  int dimension() const override { return 2; }
  std::string ParameterName() const override { return "l"; }
  EvalStatus Map(const Eigen::VectorXd& x, double l, Eigen::VectorXd* next) override {
    double a = x(0), b = x(1);
    for (int k = 0; k < period_; ++k) {
      const double a1 = -(1 + l) * a + s_ * a * b;
      b = 0.5 * b + a * a;
      a = a1;
    }
    (*next) << a, b;
    return EvalStatus::kOk;
  }

 private:
  int period_;
  double s_;
};

ContinuationOptions Options(double target) {
  ContinuationOptions o;
  o.target = target;
  o.max_step = 0.02;
  o.residual_tolerance = 1e-12;
  o.bifurcation_tolerance = 1e-11;
  return o;
}

const Bifurcation* Find(const Branch& b, BifurcationType t) {
  for (const Bifurcation& f : b.bifurcations) {
    if (f.type == t) return &f;
  }
  return nullptr;
}

TEST(BranchSwitching, LogisticPeriodDoublingStartsThePeriodTwoOrbitAboveRThree) {
  IteratedLogistic p1(1), p2(2);
  const ContinuationResult r = Continue(p1, Eigen::VectorXd::Constant(1, 1 - 1 / 2.8), 2.8, Options(3.2));
  ASSERT_TRUE(r.ok()) << r.message;
  const Bifurcation* pd = Find(r.branch, BifurcationType::kPeriodDoubling);
  ASSERT_NE(pd, nullptr);
  EXPECT_NEAR(pd->parameter, 3.0, 1e-9);
  const BranchSwitch sw = SwitchAtPeriodDoubling(p1, p2, *pd, r.options);
  ASSERT_TRUE(sw.ok) << sw.message;
  ASSERT_EQ(sw.starts.size(), 1u);
  const BranchStart& s = sw.starts[0];
  EXPECT_EQ(s.side, 1);
  // The closed form of the 2-cycle: x = (r + 1 +- sqrt((r + 1)(r - 3))) / (2 r).
  const double rr = s.parameter, root = std::sqrt((rr + 1) * (rr - 3));
  const double xa = (rr + 1 + root) / (2 * rr), xb = (rr + 1 - root) / (2 * rr);
  EXPECT_LT(std::min(std::abs(s.x(0) - xa), std::abs(s.x(0) - xb)), 1e-10);

  // Normal form: c = f''^2 / 4 = 9, mu' = -1, so r - 3 = 9 eta^2.
  const NormalForm nf = ComputeNormalForm(p1, *pd, r.options);
  ASSERT_TRUE(nf.ok) << nf.message;
  EXPECT_EQ(nf.criticality, Criticality::kSupercritical);
  EXPECT_NEAR(nf.coefficient, 9, 1e-5);
  EXPECT_NEAR(nf.multiplier_slope, -1, 1e-5);
  EXPECT_NEAR(nf.parameter_curvature, 9, 1e-4);
  EXPECT_EQ(nf.side, s.side);
}

TEST(BranchSwitching, CoupledFlipCoefficientAndSideFollowTheCentreManifold) {
  for (double sgn : {1.0, -1.0}) {
    CoupledFlip p1(1, sgn), p2(2, sgn);
    const ContinuationResult r = Continue(p1, Eigen::VectorXd::Zero(2), -0.1, Options(0.1));
    ASSERT_TRUE(r.ok()) << r.message;
    const Bifurcation* pd = Find(r.branch, BifurcationType::kPeriodDoubling);
    ASSERT_NE(pd, nullptr);
    EXPECT_NEAR(pd->parameter, 0, 1e-9);
    const NormalForm nf = ComputeNormalForm(p1, *pd, r.options);
    ASSERT_TRUE(nf.ok) << nf.message;
    EXPECT_NEAR(nf.coefficient, 2 * sgn, 1e-4);
    EXPECT_EQ(nf.criticality, sgn > 0 ? Criticality::kSupercritical : Criticality::kSubcritical);
    const BranchSwitch sw = SwitchAtPeriodDoubling(p1, p2, *pd, r.options);
    ASSERT_TRUE(sw.ok) << sw.message;
    const BranchStart& s = sw.starts[0];
    EXPECT_EQ(s.side, static_cast<int>(sgn));
    EXPECT_EQ(nf.side, s.side);
    // (l - 0) / x^2 = 2 s to leading order in the amplitude.
    EXPECT_NEAR(s.parameter / (s.x(0) * s.x(0)), nf.parameter_curvature, 0.02);
  }
}

TEST(BranchSwitching, FoldCoefficientGivesTheSideOfTheBranch) {
  // x -> x + l - x^2: fixed points l = x^2, a fold at (0, 0) with the branch above it.
  class FoldMap : public FixedPointProblem {
   public:
    int dimension() const override { return 1; }
    EvalStatus Map(const Eigen::VectorXd& x, double l, Eigen::VectorXd* next) override {
      (*next)(0) = x(0) + l - x(0) * x(0);
      return EvalStatus::kOk;
    }
  } map;
  ContinuationOptions o = Options(1.0);
  o.initial_direction = -1;  // through the fold to x = 1
  const ContinuationResult r = Continue(map, Eigen::VectorXd::Constant(1, -0.5), 0.25, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const Bifurcation* fold = Find(r.branch, BifurcationType::kFold);
  ASSERT_NE(fold, nullptr);
  const NormalForm nf = ComputeNormalForm(map, *fold, r.options);
  ASSERT_TRUE(nf.ok) << nf.message;
  // l - 0 = x^2 exactly: the curvature is 1 whichever sign q has (a and <p, F_l> both follow it).
  EXPECT_NEAR(std::abs(nf.coefficient), 1, 1e-6);
  EXPECT_NEAR(nf.parameter_curvature, 1, 1e-6);
  EXPECT_EQ(nf.side, 1);
  EXPECT_EQ(nf.criticality, Criticality::kNotApplicable);
  for (const BranchPoint& p : r.branch.points) EXPECT_GE(p.parameter, -1e-12);
}

TEST(BranchSwitching, TwiceIteratedLogisticHasABranchPointNotAFoldAtRThree) {
  IteratedLogistic p2(2);
  const ContinuationResult r = Continue(p2, Eigen::VectorXd::Constant(1, 1 - 1 / 2.8), 2.8, Options(3.2));
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.branch.bifurcations.size(), 1u);
  const Bifurcation& bp = r.branch.bifurcations[0];
  EXPECT_EQ(bp.type, BifurcationType::kBranchPoint);
  EXPECT_NEAR(bp.parameter, 3.0, 1e-8);
  const BranchSwitch sw = SwitchAtBranchPoint(p2, r.branch, bp, r.options);
  ASSERT_TRUE(sw.ok) << sw.message;
  ASSERT_EQ(sw.starts.size(), 2u);
  // The two daughters are the two phases of the 2-cycle: each maps to the other.
  for (const BranchStart& s : sw.starts) {
    EXPECT_EQ(s.side, 1);
    const double rr = s.parameter, root = std::sqrt((rr + 1) * (rr - 3));
    const double xa = (rr + 1 + root) / (2 * rr), xb = (rr + 1 - root) / (2 * rr);
    EXPECT_LT(std::min(std::abs(s.x(0) - xa), std::abs(s.x(0) - xb)), 1e-10);
  }
  // One on each side of the period-1 point.
  EXPECT_LT((sw.starts[0].x(0) - 2.0 / 3) * (sw.starts[1].x(0) - 2.0 / 3), 0);
}

TEST(BranchSwitching, RefusesPointsThatAreNotTheBifurcationAsked) {
  IteratedLogistic p1(1), p2(2);
  Bifurcation f;
  f.type = BifurcationType::kPeriodDoubling;
  f.located = true;
  f.parameter = 2.5;
  f.x = Eigen::VectorXd::Constant(1, 1 - 1 / 2.5);
  EXPECT_THROW(
      {
        try {
          SwitchAtPeriodDoubling(p1, p2, f, Options(3.2));
        } catch (const InvalidArgument& e) {
          EXPECT_THAT(e.what(), HasSubstr("no multiplier -1"));
          throw;
        }
      },
      InvalidArgument);
  f.type = BifurcationType::kFold;
  EXPECT_THROW(SwitchAtPeriodDoubling(p1, p2, f, Options(3.2)), InvalidArgument);
  Branch b;
  b.points.resize(1);
  b.points[0].tangent = Eigen::VectorXd::Unit(2, 1);
  f.type = BifurcationType::kBranchPoint;
  f.index = 0;
  EXPECT_THROW(SwitchAtBranchPoint(p2, b, f, Options(3.2)), InvalidArgument);
}

// The logistic map whose twice-applied form cannot be evaluated away from the period-1 points:
// the switch finds no new branch and says why.
class UnreachableDouble : public IteratedLogistic {
 public:
  UnreachableDouble() : IteratedLogistic(2) {}
  EvalStatus Map(const Eigen::VectorXd& x, double r, Eigen::VectorXd* next) override {
    if (std::abs(x(0) - (1 - 1 / r)) > 1e-6) return EvalStatus::kFailed;
    return IteratedLogistic::Map(x, r, next);
  }
};

TEST(BranchSwitching, NoNewBranchIsAFailureWithItsReason) {
  IteratedLogistic p1(1);
  UnreachableDouble p2;
  const ContinuationResult r = Continue(p1, Eigen::VectorXd::Constant(1, 1 - 1 / 2.8), 2.8, Options(3.2));
  const Bifurcation* pd = Find(r.branch, BifurcationType::kPeriodDoubling);
  ASSERT_NE(pd, nullptr);
  const BranchSwitch sw = SwitchAtPeriodDoubling(p1, p2, *pd, r.options);
  EXPECT_FALSE(sw.ok);
  EXPECT_TRUE(sw.starts.empty());
  EXPECT_THAT(sw.message, HasSubstr("no period-2 branch found at the period doubling r = "));
  EXPECT_THAT(sw.message, HasSubstr("cannot be evaluated"));

  BifurcationTreeOptions o;
  o.continuation = Options(3.2);
  const PeriodicProblemFactory make = [](int period) -> std::unique_ptr<ContinuationProblem> {
    if (period == 1) return std::make_unique<IteratedLogistic>(1);
    return std::make_unique<UnreachableDouble>();
  };
  const BifurcationTree t =
      ContinueBifurcationTree(make, Eigen::VectorXd::Constant(1, 1 - 1 / 2.8), 2.8, o);
  EXPECT_FALSE(t.ok);
  EXPECT_THAT(t.message, HasSubstr("no period-2 branch found"));
  ASSERT_EQ(t.branches.size(), 1u);
  EXPECT_TRUE(t.branches[0].bifurcations[0].switched);
  EXPECT_TRUE(t.branches[0].bifurcations[0].children.empty());
}

TEST(BranchGuard, RejectsAStepBackOntoTheOldBranchAndKeepsOneAlongTheDaughter) {
  // The old branch x = 0 over l in [-1, 1] (points 0.1 apart), a branch point at the origin, and
  // a daughter x = k l crossing it at 7 degrees (the walker's two-stride pitchfork).
  const double k = std::tan(7 * M_PI / 180);
  Branch old;
  old.parameter = "l";
  for (int i = -10; i <= 10; ++i) {
    BranchPoint p;
    p.x = Eigen::VectorXd::Zero(1);
    p.parameter = 0.1 * i;
    p.arclength = 0.1 * (i + 10);
    old.points.push_back(p);
  }
  Bifurcation at;
  at.type = BifurcationType::kBranchPoint;
  at.x = Eigen::VectorXd::Zero(1);
  at.parameter = 0.03;  // off the old branch's points: the bifurcation is a vertex of its own
  at.arclength = 1.03;
  const ContinuationGuard guard = AwayFromOldBranch(old, at, 1.0);
  const auto point = [](double x, double l) {
    BranchPoint p;
    p.x = Eigen::VectorXd::Constant(1, x);
    p.parameter = l;
    return p;
  };
  Branch daughter;
  daughter.parameter = "l";
  daughter.points.push_back(point(k * 0.02, 0.03 + 0.02));
  std::string why;
  // Along the daughter, a long step is accepted.
  EXPECT_TRUE(guard(daughter, point(k * 0.5, 0.53), &why)) << why;
  // A point a third as far from x = 0 as the last one is not (a corrector that converged back).
  EXPECT_FALSE(guard(daughter, point(k * 0.02 / 3, 0.6), &why));
  EXPECT_THAT(why, HasSubstr("converged back onto it"));
  EXPECT_THAT(why, HasSubstr("l = 0.6"));
  // Distances are to the polyline through the bifurcation: a point on the old branch between
  // its vertices is on it.
  EXPECT_FALSE(guard(daughter, point(0, 0.045), &why));
  // Halving the distance per step is allowed (a daughter that returns to the old branch).
  EXPECT_TRUE(guard(daughter, point(k * 0.0101, 0.6), &why)) << why;
  // Sizes must match.
  Bifurcation wrong = at;
  wrong.x = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(AwayFromOldBranch(old, wrong, 1.0), InvalidArgument);
}

TEST(BifurcationTree, LogisticCascadeToPeriodEight) {
  BifurcationTreeOptions o;
  o.continuation = Options(3.56);
  o.max_period = 8;
  o.max_depth = 3;
  const PeriodicProblemFactory make = [](int period) {
    return std::make_unique<IteratedLogistic>(period);
  };
  const BifurcationTree t = ContinueBifurcationTree(make, Eigen::VectorXd::Constant(1, 1 - 1 / 2.8), 2.8, o);
  ASSERT_TRUE(t.ok) << t.message;
  ASSERT_EQ(t.branches.size(), 4u);
  // Feigenbaum's cascade: r_1 = 3, r_2 = 1 + sqrt 6, r_3 = 3.5440903595519228536.
  const double expected[] = {3.0, 1 + std::sqrt(6.0), 3.5440903595519228536};
  for (int k = 0; k < 4; ++k) {
    const TreeBranch& b = t.branches[static_cast<size_t>(k)];
    EXPECT_EQ(b.period, 1 << k);
    EXPECT_EQ(b.parent, k - 1);
    EXPECT_EQ(b.depth, k);
    if (k > 0) {
      EXPECT_EQ(*b.born_type, BifurcationType::kPeriodDoubling);
      EXPECT_NEAR(b.born_at, expected[k - 1], 1e-9);
    }
    EXPECT_EQ(b.result.status, ContinuationStatus::kReachedEnd) << b.result.message;
    if (k < 3) {
      const Bifurcation* pd = Find(b.result.branch, BifurcationType::kPeriodDoubling);
      ASSERT_NE(pd, nullptr) << "branch " << k;
      EXPECT_NEAR(pd->parameter, expected[k], 1e-9);
      const TreeBifurcation& info = b.bifurcations[static_cast<size_t>(pd - &b.result.branch.bifurcations[0])];
      EXPECT_EQ(info.criticality, Criticality::kSupercritical);
      ASSERT_TRUE(info.agrees.has_value());
      EXPECT_TRUE(*info.agrees);
      EXPECT_EQ(info.children, std::vector<int>{k + 1});
      // Supercritical: the new branch is stable where it is born.
      EXPECT_TRUE(t.branches[static_cast<size_t>(k + 1)].result.branch.points.front().stable);
    }
  }
}

TEST(BifurcationTree, LimitsAndSwitchAtAreChecked) {
  BifurcationTreeOptions o;
  o.continuation = Options(3.2);
  std::string why;
  o.max_period = 1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("max_period"));
  o.max_period = 8;
  const PeriodicProblemFactory make = [](int period) {
    return std::make_unique<IteratedLogistic>(period);
  };
  o.switch_at = 3.1;
  EXPECT_THROW(
      {
        try {
          ContinueBifurcationTree(make, Eigen::VectorXd::Constant(1, 1 - 1 / 2.8), 2.8, o);
        } catch (const InvalidArgument& e) {
          EXPECT_THAT(e.what(), HasSubstr("(period_doubling at 2.99999999"));
          throw;
        }
      },
      InvalidArgument);
  o.switch_at = 3.0;
  o.max_period = 2;
  const BifurcationTree t =
      ContinueBifurcationTree(make, Eigen::VectorXd::Constant(1, 1 - 1 / 2.8), 2.8, o);
  EXPECT_TRUE(t.ok) << t.message;
  EXPECT_EQ(t.branches.size(), 2u);
}

}  // namespace
}  // namespace hybridgait
