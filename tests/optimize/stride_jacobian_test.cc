// StrideJacobian (the one place for derivatives of the stride map and its outputs, used by the
// cycle search, continuation and optimize): exact state columns against central differences of
// the stride map, parameter columns, and the outputs' chain rule.
#include "hybridgait/poincare/stride_jacobian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bounding_quadruped/bounding_quadruped.h"
#include "builtin_models.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

double MaxRelError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return ((a - b).cwiseAbs().array() / (1.0 + b.cwiseAbs().array())).maxCoeff();
}

// d y_end / d p_k and d outputs / d p_k of `map` by Richardson extrapolation of central
// differences with steps h and h/2, h = 1e-3 max(|p_k|, 1e-2): truncation O(h^4) on the scale of
// the parameter itself (the simplest walker's gait changes on the scale of its slope, 0.009, so a
// step relative to max(1, |p|) is not small there).
void ParameterColumn(StrideMap& map, const Vec& y, const Vec& z, const Vec& p, int k, Vec* dyend,
                     Vec* doutputs) {
  auto central = [&](double h, Vec* dy, Vec* dout) {
    Vec pa = p, pb = p;
    pa[k] += h;
    pb[k] -= h;
    const StrideResult a = map.Apply(y, z, pa), b = map.Apply(y, z, pb);
    ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
    *dy = (a.y_end - b.y_end) / (2 * h);
    *dout = (a.outputs - b.outputs) / (2 * h);
  };
  const double h = 1e-3 * std::max(std::abs(p[k]), 1e-2);
  Vec dy1, do1, dy2, do2;
  central(h, &dy1, &do1);
  central(h / 2, &dy2, &do2);
  *dyend = (4 * dy2 - dy1) / 3;
  *doutputs = (4 * do2 - do1) / 3;
}

void Compare(const HybridModel& m, const Vec& y, const Vec& z, const Vec& p,
             const std::vector<std::string>& params, double tol, double param_tol) {
  // The reference: central differences (step 1e-5) of a map integrated to rtol 1e-13 for the
  // state columns, Richardson-extrapolated ones on each parameter's own scale for the parameter
  // columns (ParameterColumn). Measured agreement: state columns 5.5e-6 on the quadruped (the
  // reference's own noise: a step of 1e-6 makes it 1.4e-5) and 2e-6 elsewhere; parameter columns
  // 2.6e-8 on the quadruped, 1.2e-8 on the rimless wheel and 3e-10 on the other walkers. (With
  // the plain central differences of StrideJacobian, whose parameter step is cbrt(rtol) max(1, |p|),
  // the simplest walker's slope column differed by 1.2e-5: truncation on the slope's own scale.)
  StrideMap map(m);
  StrideMapOptions tight;
  tight.simulator.rtol = 1e-13;
  tight.simulator.atol = 1e-15;
  StrideMap tight_map(m, tight);
  const StrideResult center = map.Apply(y, z, p), tight_center = tight_map.Apply(y, z, p);
  ASSERT_TRUE(center.ok() && tight_center.ok()) << center.message;
  const std::vector<int> pi = m.parameters().IndicesOf(params);
  SimulatorOptions sens;
  sens.rtol = 1e-12;
  sens.atol = 1e-14;
  StrideJacobian exact(map, true, 1e-6, sens), fd(tight_map, false, 1e-5);
  StrideJacobianResult a, b;
  exact.Compute(y, z, p, center, map.free_states(), pi, &a);
  fd.Compute(y, z, p, tight_center, map.free_states(), pi, &b);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(b.ok) << b.message;
  const int ns = static_cast<int>(map.free_states().size());
  for (int c = 0; c < ns; ++c) {
    EXPECT_LT(MaxRelError(a.dyend.col(c), b.dyend.col(c)), tol) << m.name() << " dy_end column " << c;
    EXPECT_LT(MaxRelError(a.doutputs.col(c), b.doutputs.col(c)), tol)
        << m.name() << " d outputs column " << c;
  }
  for (size_t j = 0; j < pi.size(); ++j) {
    const int c = ns + static_cast<int>(j);
    Vec dyend, doutputs;
    ParameterColumn(tight_map, y, z, p, pi[j], &dyend, &doutputs);
    const double e_y = MaxRelError(a.dyend.col(c), dyend), e_o = MaxRelError(a.doutputs.col(c), doutputs);
    std::printf("%s: d/d %s: exact against Richardson: dy_end %.1e, d outputs %.1e\n",
                m.name().c_str(), params[j].c_str(), e_y, e_o);
    EXPECT_LT(e_y, param_tol) << m.name() << " dy_end / d " << params[j];
    EXPECT_LT(e_o, param_tol) << m.name() << " d outputs / d " << params[j];
  }
  EXPECT_LT(MaxRelError(a.dystart, b.dystart), 1e-9) << m.name() << " dy_start";
  // Something to compare: the objective's gradient is not zero.
  EXPECT_GT(a.doutputs.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(StrideJacobian, ExactMatchesCentralDifferencesOnTheQuadruped) {
  const BoundingQuadruped m;
  Compare(m, m.DefaultContinuousState(), m.DefaultDiscreteState(), m.DefaultParameters(),
          {"sinalphaF_1", "kl"}, 1e-5, 3e-7);
}

TEST(StrideJacobian, ExactMatchesCentralDifferencesOnWalkersWithSectionCompletion) {
  for (const char* name : {"simplest_walker", "passive_biped", "rimless_wheel"}) {
    const auto m = BuiltinModels().Create(name);
    Compare(*m, m->DefaultContinuousState(), m->DefaultDiscreteState(), m->DefaultParameters(),
            {"slope"}, 3e-6, 1e-7);
  }
}

// The fd parameter columns (exact = false) take their step on the parameter's own scale: for the
// actuated biped's hip_offset (0.012) a step of cbrt(rtol) max(1, |p|) = 4.6e-4 is 4% of the
// parameter, and its truncation error dominates the column.
TEST(StrideJacobian, FiniteDifferenceParameterStepFollowsTheParameterScale) {
  const auto m = BuiltinModels().Create("actuated_biped");
  const Vec y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(),
            p = m->DefaultParameters();
  const int k = m->parameters().IndicesOf({"hip_offset"})[0];
  ASSERT_LT(std::abs(p[k]), 0.1);
  StrideMap map(*m);
  const StrideResult center = map.Apply(y, z, p);
  ASSERT_TRUE(center.ok()) << center.message;
  // Reference: the exact column, with sensitivities integrated tighter than the map.
  SimulatorOptions sens;
  sens.rtol = 1e-12;
  sens.atol = 1e-14;
  StrideJacobian exact(map, true, 1e-6, sens), fd(map, false);
  StrideJacobianResult a, b;
  exact.Compute(y, z, p, center, {}, {k}, &a);
  fd.Compute(y, z, p, center, {}, {k}, &b);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(b.ok) << b.message;
  // The step the library used before: cbrt(rtol) max(1, |p|).
  const double h_old = std::cbrt(map.options().simulator.rtol) * std::max(1.0, std::abs(p[k]));
  Vec pa = p, pb = p;
  pa[k] += h_old;
  pb[k] -= h_old;
  const StrideResult ra = map.Apply(y, z, pa), rb = map.Apply(y, z, pb);
  ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << rb.message;
  const Vec old_dyend = (ra.y_end - rb.y_end) / (2 * h_old);
  const Vec old_doutputs = (ra.outputs - rb.outputs) / (2 * h_old);
  const double new_y = MaxRelError(b.dyend.col(0), a.dyend.col(0));
  const double old_y = MaxRelError(old_dyend, a.dyend.col(0));
  const double new_o = MaxRelError(b.doutputs.col(0), a.doutputs.col(0));
  const double old_o = MaxRelError(old_doutputs, a.doutputs.col(0));
  std::printf("d/d hip_offset, fd against exact: dy_end %.1e (old step %.1e), d outputs %.1e "
              "(old step %.1e)\n", new_y, old_y, new_o, old_o);
  EXPECT_GT(a.dyend.col(0).cwiseAbs().maxCoeff(), 1e-2);  // a column worth comparing
  // Measured: dy_end 1.8e-6 against 1.4e-5 with the old step, d outputs 2.5e-6 against 1.7e-5
  // (what is left is the map's integration noise, rtol / h).
  EXPECT_LT(new_y, 5e-6);
  EXPECT_LT(new_o, 5e-6);
  EXPECT_LT(new_y, old_y / 4);
  EXPECT_LT(new_o, old_o / 4);
}

}  // namespace
}  // namespace hybridgait
