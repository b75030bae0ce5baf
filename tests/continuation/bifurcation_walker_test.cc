// The simplest walker's period-doubling cascade (Garcia, Chatterjee, Ruina, Coleman 1998, Fig. 4)
// as a bifurcation tree: P1 -> P2 -> P4 -> P8 from slope 0.009, checked against the brute-force
// orbit diagram, against the period-2 branch continued on its own from a brute-force orbit, and
// against the branch point (a symmetric pitchfork) that the same period doubling is for the
// two-stride map.
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/continuation/bifurcation_tree.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/scan/orbit_diagram.h"

namespace hybridgait {
namespace {

constexpr double kResidualTol = 1e-9;
constexpr double kFirstDoubling = 0.015088437941;  // the brief's reference value

LimitCycleProblemOptions SlopeOptions(int strides,
                                      IntegratorMethod method = IntegratorMethod::kAdams) {
  LimitCycleProblemOptions o;
  o.parameter = "slope";
  o.stride_map.simulator.rtol = 1e-10;
  o.stride_map.simulator.atol = 1e-12;
  o.stride_map.simulator.method = method;
  o.stride_map.strides = strides;
  return o;
}

ContinuationOptions TreeContinuation(double target) {
  ContinuationOptions o;
  o.target = target;
  o.residual_tolerance = kResidualTol;
  o.max_step = 0.02;
  o.max_points = 400;
  return o;
}

// The brute-force orbit diagram at `values` as the study runs it (600 transient strides,
// tolerance 1e-6, each slope from the previous one's last state).
OrbitDiagramResult WalkerOrbits(const HybridModel& model, std::vector<double> values, int recorded,
                                int max_period) {
  OrbitDiagramOptions o;
  o.parameter = "slope";
  o.values = std::move(values);
  o.transient_strides = 600;
  o.recorded_strides = recorded;
  o.tolerance = 1e-6;
  o.max_period = max_period;
  o.follow = true;
  o.map = SlopeOptions(1).stride_map;
  return OrbitDiagram(model, model.DefaultContinuousState(), model.DefaultDiscreteState(),
                      model.DefaultParameters(), o);
}

const Bifurcation* FirstOf(const Branch& b, BifurcationType t) {
  for (const Bifurcation& f : b.bifurcations) {
    if (f.type == t) return &f;
  }
  return nullptr;
}

// The walker's tree P1 -> P8 from slope 0.009 with this integrator.
BifurcationTree WalkerCascade(const HybridModel& model, IntegratorMethod method) {
  BifurcationTreeOptions o;
  o.continuation = TreeContinuation(0.0185);
  o.max_period = 8;
  o.max_depth = 3;
  const PeriodicProblemFactory make = [&model, method](int period) -> std::unique_ptr<ContinuationProblem> {
    return std::make_unique<LimitCycleProblem>(model, SlopeOptions(period, method));
  };
  LimitCycleProblem p1(model, SlopeOptions(1, method));
  return ContinueBifurcationTree(make, p1.FreeCoordinates(model.DefaultContinuousState()), 0.009, o);
}

class WalkerTree : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = BuiltinModels().Create("simplest_walker").release();
    tree_ = new BifurcationTree(WalkerCascade(*model_, IntegratorMethod::kAdams));
  }
  static void TearDownTestSuite() {
    delete tree_;
    delete model_;
  }
  // The branch of `period` (the first one of that period in the tree).
  static const TreeBranch* OfPeriod(int period) {
    for (const TreeBranch& b : tree_->branches) {
      if (b.period == period) return &b;
    }
    return nullptr;
  }
  static HybridModel* model_;
  static BifurcationTree* tree_;
};
HybridModel* WalkerTree::model_ = nullptr;
BifurcationTree* WalkerTree::tree_ = nullptr;

TEST_F(WalkerTree, CascadeOfPeriodDoublingsEachLocatedAndSupercritical) {
  ASSERT_TRUE(tree_->ok) << tree_->message;
  // P1, P2, P4 and P8 (max_depth 3), each branch continued to the end of the range.
  ASSERT_EQ(tree_->branches.size(), 4u);
  // The doublings of P1, P2 and P4 (Garcia et al. 1998 Fig. 4; the orbit diagram has period 4
  // at slopes 0.0177 to 0.0181 and period 8 at 0.0182).
  const double lo[] = {kFirstDoubling - 1e-9, 0.0176, 0.0181};
  const double hi[] = {kFirstDoubling + 1e-9, 0.0177, 0.0182};
  double previous = 0.009;
  for (int k = 0; k < 4; ++k) {
    const TreeBranch& b = tree_->branches[static_cast<size_t>(k)];
    EXPECT_EQ(b.period, 1 << k);
    EXPECT_EQ(b.parent, k - 1);
    EXPECT_TRUE(b.result.ok()) << "period " << b.period << ": " << b.result.message;
    if (k == 3) break;
    const Bifurcation* pd = FirstOf(b.result.branch, BifurcationType::kPeriodDoubling);
    ASSERT_NE(pd, nullptr) << "period " << b.period << ": " << b.result.message;
    EXPECT_TRUE(pd->located);
    EXPECT_LE(pd->parameter_high - pd->parameter_low, 1e-9);
    EXPECT_GT(pd->parameter, previous);
    previous = pd->parameter;
    EXPECT_GE(pd->parameter, lo[k]);
    EXPECT_LE(pd->parameter, hi[k]);
    // At the located point the multiplier of the branch's map is -1.
    EXPECT_NEAR(pd->multipliers(0).real(), -1, 1e-6);
    const TreeBifurcation& info =
        b.bifurcations[static_cast<size_t>(pd - &b.result.branch.bifurcations[0])];
    ASSERT_TRUE(info.normal_form.ok) << info.normal_form.message;
    EXPECT_EQ(info.criticality, Criticality::kSupercritical);
    ASSERT_TRUE(info.agrees.has_value());
    EXPECT_TRUE(*info.agrees);
    ASSERT_EQ(info.children.size(), 1u);
    // Supercritical: the child is born beyond the doubling and stable.
    const TreeBranch& child = tree_->branches[static_cast<size_t>(info.children[0])];
    EXPECT_GT(child.result.branch.points.front().parameter, pd->parameter);
    EXPECT_TRUE(child.result.branch.points.front().stable);
    EXPECT_NEAR(child.born_at, pd->parameter, 0);
  }
}

// The same tree with Dormand-Prince (several times faster on this cheap model, BENCHMARKS.md):
// the same branches, each doubling located to 1e-9 and within 5e-10 of the Adams tree's (two
// integrators' errors at rtol 1e-10, each bracket 1e-9 wide), the first within 1e-9 of the
// reference value.
TEST_F(WalkerTree, DormandPrinceTreeLocatesTheSameDoublings) {
  const BifurcationTree dp = WalkerCascade(*model_, IntegratorMethod::kDopri5);
  ASSERT_TRUE(dp.ok) << dp.message;
  ASSERT_EQ(dp.branches.size(), tree_->branches.size());
  for (size_t k = 0; k < dp.branches.size(); ++k) {
    const TreeBranch& mine = dp.branches[k];
    const TreeBranch& adams = tree_->branches[k];
    EXPECT_EQ(mine.period, adams.period);
    EXPECT_EQ(mine.parent, adams.parent);
    const Bifurcation* a = FirstOf(adams.result.branch, BifurcationType::kPeriodDoubling);
    const Bifurcation* d = FirstOf(mine.result.branch, BifurcationType::kPeriodDoubling);
    ASSERT_EQ(a == nullptr, d == nullptr) << "period " << mine.period;
    if (a == nullptr) continue;
    EXPECT_TRUE(d->located);
    EXPECT_LE(d->parameter_high - d->parameter_low, 1e-9);
    EXPECT_NEAR(d->parameter, a->parameter, 5e-10) << "period " << mine.period;
  }
  const Bifurcation* first = FirstOf(dp.branches[0].result.branch, BifurcationType::kPeriodDoubling);
  ASSERT_NE(first, nullptr);
  EXPECT_NEAR(first->parameter, kFirstDoubling, 1e-9);
}

TEST_F(WalkerTree, NormalFormPredictsTheFirstPeriodTwoPoint) {
  // lambda - lambda* = -c eta^2 / mu' to leading order in the amplitude eta = <p, x - x*>.
  const TreeBranch& p1 = tree_->branches[0];
  const Bifurcation* pd = FirstOf(p1.result.branch, BifurcationType::kPeriodDoubling);
  ASSERT_NE(pd, nullptr);
  const NormalForm& nf =
      p1.bifurcations[static_cast<size_t>(pd - &p1.result.branch.bifurcations[0])].normal_form;
  ASSERT_TRUE(nf.ok);
  const BranchPoint& first = tree_->branches[1].result.branch.points.front();
  const double eta = nf.p.dot(first.x - pd->x);
  // The first point is at a finite amplitude: O(eta) corrections (about 30 % here).
  EXPECT_NEAR((first.parameter - pd->parameter) / (eta * eta), nf.parameter_curvature,
              0.4 * std::abs(nf.parameter_curvature));
}

TEST_F(WalkerTree, PeriodTwoPointsAreFixedPointsOfTheTwoStrideMapOnly) {
  const TreeBranch* p2 = OfPeriod(2);
  ASSERT_NE(p2, nullptr);
  LimitCycleProblem one(*model_, SlopeOptions(1)), two(*model_, SlopeOptions(2));
  Eigen::VectorXd r1(2), r2(2);
  ASSERT_GE(p2->result.branch.points.size(), 5u);
  for (const BranchPoint& p : p2->result.branch.points) {
    ASSERT_EQ(two.Residual(p.x, p.parameter, &r2), EvalStatus::kOk);
    EXPECT_LE(r2.lpNorm<Eigen::Infinity>(), kResidualTol) << p.parameter;
    ASSERT_EQ(one.Residual(p.x, p.parameter, &r1), EvalStatus::kOk);
    EXPECT_GT(r1.lpNorm<Eigen::Infinity>(), 1e3 * kResidualTol) << p.parameter;
  }
}

TEST_F(WalkerTree, BruteForceOrbitDiagramLiesOnTheStableBranches) {
  // A subset of the study's slopes (studies/simplest_walker_orbit_diagram.toml: 600 transient
  // strides, 64 recorded, tolerance 1e-6, follow) in each regime: P1, P2, P4, P8.
  const std::vector<double> values{0.012, 0.0145, 0.016, 0.0168, 0.0172, 0.01755, 0.0179, 0.0182};
  const OrbitDiagramResult d = WalkerOrbits(*model_, values, 64, 16);
  int checked = 0;
  for (const OrbitDiagramPoint& pt : d.points) {
    ASSERT_EQ(pt.status, OrbitStatus::kPeriodic) << pt.value << ": " << pt.message;
    const TreeBranch* b = OfPeriod(pt.period);
    ASSERT_NE(b, nullptr) << "no branch of period " << pt.period << " at slope " << pt.value;
    // The branch's segment over this slope: both ends stable, x interpolated between them.
    const auto& pts = b->result.branch.points;
    bool found = false;
    for (size_t k = 0; k + 1 < pts.size() && !found; ++k) {
      const double a = pts[k].parameter, c = pts[k + 1].parameter;
      if ((a - pt.value) * (c - pt.value) > 0) continue;
      // The end nearer this slope is stable (a segment may hold the doubling that ends it).
      const bool near_k = std::abs(a - pt.value) <= std::abs(c - pt.value);
      ASSERT_TRUE(near_k ? pts[k].stable : pts[k + 1].stable)
          << "the period-" << pt.period << " branch is not stable at slope " << pt.value;
      const Eigen::VectorXd guess = pts[k].x + (pt.value - a) / (c - a) * (pts[k + 1].x - pts[k].x);
      // The branch's point at exactly this slope.
      LimitCycleProblem problem(*model_, SlopeOptions(pt.period));
      CycleOptions find;
      find.residual_tolerance = kResidualTol;
      find.compute_floquet = false;
      const CycleResult cyc = problem.FindCycle(problem.SectionState(guess, pt.value), pt.value, find);
      ASSERT_TRUE(cyc.converged()) << cyc.message;
      const Eigen::VectorXd x = problem.FreeCoordinates(cyc.state);
      EXPECT_LT((x - guess).norm(), 1e-2);
      // One of the recorded section states is that point (to the diagram's tolerance).
      double nearest = INFINITY;
      for (Eigen::Index j = 0; j < pt.states.cols(); ++j) {
        nearest = std::min(nearest, (pt.states.col(j).head(2) - x).lpNorm<Eigen::Infinity>());
      }
      EXPECT_LT(nearest, 1e-5) << "slope " << pt.value << ", period " << pt.period;
      found = true;
      ++checked;
    }
    EXPECT_TRUE(found) << "the period-" << pt.period << " branch does not reach slope " << pt.value;
  }
  EXPECT_EQ(checked, static_cast<int>(values.size()));
}

TEST_F(WalkerTree, PeriodTwoBranchMatchesOneContinuedFromABruteForceOrbit) {
  // An independent start: the two-stride cycle at slope 0.016 from 600 strides of simulation.
  const OrbitDiagramResult d = WalkerOrbits(*model_, {0.012, 0.0145, 0.016}, 8, 4);
  ASSERT_EQ(d.points[2].period, 2);
  LimitCycleProblem two(*model_, SlopeOptions(2));
  const ContinuationResult r =
      Continue(two, d.points[2].states.col(0).head(2), 0.016, TreeContinuation(0.0178));
  ASSERT_TRUE(r.ok()) << r.message;
  const Bifurcation* mine = FirstOf(r.branch, BifurcationType::kPeriodDoubling);
  const Bifurcation* tree = FirstOf(OfPeriod(2)->result.branch, BifurcationType::kPeriodDoubling);
  ASSERT_NE(mine, nullptr);
  ASSERT_NE(tree, nullptr);
  EXPECT_NEAR(mine->parameter, tree->parameter, 2e-9);
}

TEST_F(WalkerTree, TwoStrideMapBranchPointIsLocatedAndSwitchesOntoBothPhasesOfThePeriodTwoGait) {
  // The period-1 gait as fixed points of the two-stride map: its multiplier squared crosses +1
  // at the period doubling without a fold, a symmetric pitchfork (the one-stride map exchanges
  // the two daughters). Located on the branch to the doubling's reference value.
  LimitCycleProblem two(*model_, SlopeOptions(2));
  const ContinuationResult r = Continue(
      two, two.FreeCoordinates(model_->DefaultContinuousState()), 0.009, TreeContinuation(0.0165));
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.branch.bifurcations.size(), 1u);
  const Bifurcation& bp = r.branch.bifurcations[0];
  EXPECT_EQ(bp.type, BifurcationType::kBranchPoint);
  ASSERT_TRUE(bp.located);
  EXPECT_NEAR(bp.parameter, kFirstDoubling, 1e-9);
  EXPECT_LE(bp.parameter_high - bp.parameter_low, 1e-9);
  EXPECT_NEAR(bp.multipliers(0).real(), 1, 1e-6);

  // Switching there gives two daughters, one on each side of the period-1 gait in the null
  // direction: fixed points of the two-stride map, not of the one-stride map.
  const BranchSwitch sw = SwitchAtBranchPoint(two, r.branch, bp, r.options);
  ASSERT_TRUE(sw.ok) << sw.message;
  ASSERT_EQ(sw.starts.size(), 2u);
  LimitCycleProblem one(*model_, SlopeOptions(1));
  // Each daughter continued to slope 0.016 is one phase of the period-2 gait that 600 strides of
  // simulation settle on there (an independent reference), and the two are different phases.
  const OrbitDiagramResult d = WalkerOrbits(*model_, {0.012, 0.0145, 0.016}, 8, 4);
  ASSERT_EQ(d.points[2].period, 2);
  std::vector<int> phases;
  for (const BranchStart& start : sw.starts) {
    EXPECT_GT(start.parameter, bp.parameter);  // supercritical: born beyond the pitchfork
    Eigen::VectorXd f;
    ASSERT_EQ(two.Residual(start.x, start.parameter, &f), EvalStatus::kOk);
    EXPECT_LE(f.lpNorm<Eigen::Infinity>(), kResidualTol);
    ASSERT_EQ(one.Residual(start.x, start.parameter, &f), EvalStatus::kOk);
    EXPECT_GT(f.lpNorm<Eigen::Infinity>(), 100 * kResidualTol);
    // Its first step no longer than its distance from the branch point, and the tree's guard:
    // the period-1 branch crosses this one at 7 degrees, so a long step's corrector can land on
    // it, and the guard retries such a step shorter (the tree's maximum step, 0.02).
    ContinuationOptions o = TreeContinuation(0.016);
    o.initial_step = std::min(o.max_step, start.amplitude);
    const ContinuationResult daughter = Continue(two, start.x, start.parameter, o, {},
                                                 AwayFromOldBranch(r.branch, bp, o.parameter_weight));
    ASSERT_TRUE(daughter.ok()) << daughter.message;
    const Eigen::VectorXd x = daughter.branch.points.back().x;
    ASSERT_EQ(daughter.branch.points.back().parameter, 0.016);
    int phase = -1;
    for (Eigen::Index j = 0; j < d.points[2].states.cols(); ++j) {
      if ((d.points[2].states.col(j).head(2) - x).lpNorm<Eigen::Infinity>() < 1e-5) {
        phase = static_cast<int>(j);
      }
    }
    EXPECT_GE(phase, 0) << "daughter at " << start.parameter << " is not on the period-2 gait";
    phases.push_back(phase);
  }
  EXPECT_NE(phases[0], phases[1]);
}

}  // namespace
}  // namespace hybridgait
