// The built-in models as model files (models/files/*.toml), each against its built-in twin: the
// flow, guards, jump maps and their Jet Jacobians at sample states, one simulated stride, the limit
// cycle and its Floquet multipliers. The file twin derives its equations symbolically from body
// positions, the built-in through the multibody layer's automatic differentiation: agreement to
// rounding is an independent check of both.
#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/modelfile/model_file.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

std::string FilePath(const std::string& name) {
  return std::string(HYBRIDGAIT_SOURCE_DIR) + "/models/files/" + name + ".toml";
}

std::vector<std::complex<double>> Multipliers(const FloquetResult& f) {
  std::vector<std::complex<double>> v;
  for (const auto& m : f.multipliers) v.push_back(m.value);
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    if (std::abs(std::abs(a) - std::abs(b)) > 1e-7) return std::abs(a) > std::abs(b);
    return a.imag() > b.imag();
  });
  return v;
}

struct Twin {
  std::unique_ptr<HybridModel> builtin, file;
};

Twin Load(const std::string& name) {
  Twin t;
  t.builtin = BuiltinModels().Create(name);
  t.file = BuiltinModels().Create(FilePath(name));  // through the registry's .toml loader
  return t;
}

void ExpectSameDeclarations(const HybridModel& a, const HybridModel& b) {
  EXPECT_EQ(a.continuous_states().Names(), b.continuous_states().Names());
  EXPECT_EQ(a.discrete_states().Names(), b.discrete_states().Names());
  EXPECT_EQ(a.parameters().Names(), b.parameters().Names());
  EXPECT_LT((a.DefaultContinuousState() - b.DefaultContinuousState()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((a.DefaultParameters() - b.DefaultParameters()).cwiseAbs().maxCoeff(), 1e-15);
  ASSERT_EQ(a.ne(), b.ne());
  for (int e = 0; e < a.ne(); ++e) {
    EXPECT_EQ(a.events()[static_cast<size_t>(e)].name, b.events()[static_cast<size_t>(e)].name);
    EXPECT_EQ(a.events()[static_cast<size_t>(e)].direction, b.events()[static_cast<size_t>(e)].direction);
  }
  EXPECT_EQ(a.section().free, b.section().free);
  EXPECT_EQ(a.section().periodic, b.section().periodic);
  EXPECT_EQ(a.section().dependent, b.section().dependent);
  EXPECT_EQ(a.section().fixed, b.section().fixed);
  ASSERT_EQ(a.num_outputs(), b.num_outputs());
  for (int o = 0; o < a.num_outputs(); ++o) {
    EXPECT_EQ(a.outputs()[static_cast<size_t>(o)].name, b.outputs()[static_cast<size_t>(o)].name);
  }
}

// Flow, guards, activity, jump maps and Jacobians of both at state y.
void ExpectSameMaps(const HybridModel& a, const HybridModel& b, const Vec& y, const Vec& z,
                    const Vec& p, double tol) {
  const int n = a.ny();
  Vec fa(n), fb(n), ja(n * n), jb(n * n);
  a.FlowJacobian(0.3, y.data(), z.data(), p.data(), fa.data(), ja.data());
  b.FlowJacobian(0.3, y.data(), z.data(), p.data(), fb.data(), jb.data());
  EXPECT_LT((fa - fb).cwiseAbs().maxCoeff(), tol * (1 + fa.cwiseAbs().maxCoeff())) << fa.transpose() << "\n" << fb.transpose();
  EXPECT_LT((ja - jb).cwiseAbs().maxCoeff(), tol * (1 + ja.cwiseAbs().maxCoeff()));
  Vec f2(n);
  b.FlowMap(0.3, y.data(), z.data(), p.data(), f2.data());
  EXPECT_LT((f2 - fb).cwiseAbs().maxCoeff(), 1e-14 * (1 + fb.cwiseAbs().maxCoeff()));
  Vec ga(a.ne()), gb(a.ne());
  a.EventFunctions(0.3, y.data(), z.data(), p.data(), ga.data());
  b.EventFunctions(0.3, y.data(), z.data(), p.data(), gb.data());
  EXPECT_LT((ga - gb).cwiseAbs().maxCoeff(), tol);
  for (int e = 0; e < a.ne(); ++e) {
    EXPECT_EQ(a.EventActive(e, 0.3, y.data(), z.data(), p.data()),
              b.EventActive(e, 0.3, y.data(), z.data(), p.data()));
    Vec ya(n), yb(n), za = z, zb = z, Ja(n * n), Jb(n * n);
    const bool ea = a.JumpJacobian(e, 0.3, y.data(), z.data(), p.data(), ya.data(), za.data(), Ja.data());
    const bool eb = b.JumpJacobian(e, 0.3, y.data(), z.data(), p.data(), yb.data(), zb.data(), Jb.data());
    EXPECT_EQ(ea, eb);
    EXPECT_LT((ya - yb).cwiseAbs().maxCoeff(), tol * (1 + ya.cwiseAbs().maxCoeff())) << ya.transpose() << "\n" << yb.transpose();
    EXPECT_LT((Ja - Jb).cwiseAbs().maxCoeff(), tol * (1 + Ja.cwiseAbs().maxCoeff()));
    Vec yd(n), zd = z;
    b.JumpMap(e, 0.3, y.data(), z.data(), p.data(), yd.data(), zd.data());
    EXPECT_LT((yd - yb).cwiseAbs().maxCoeff(), 1e-14 * (1 + yb.cwiseAbs().maxCoeff()));
  }
}

// One stride, the cycle and its multipliers of both, to `tol`.
void ExpectSameGait(const HybridModel& a, const HybridModel& b, const Vec& guess, double tol) {
  const Vec z = a.DefaultDiscreteState(), p = a.DefaultParameters();
  Simulator sa(a), sb(b);
  const SimulationResult ra = sa.Simulate(guess, z, p, 1);
  const SimulationResult rb = sb.Simulate(guess, z, p, 1);
  ASSERT_TRUE(ra.ok()) << ra.message;
  ASSERT_TRUE(rb.ok()) << rb.message;
  EXPECT_NEAR(ra.t_final, rb.t_final, tol);
  EXPECT_LT((ra.y_final - rb.y_final).cwiseAbs().maxCoeff(), tol);
  // Exact multipliers (sensitivities through the Jet Jacobians of flow, guards and jump maps):
  // central differences of the stride map carry errors of about 1e-8.
  CycleOptions o;
  o.floquet.method = FloquetMethod::kExact;
  const CycleResult ca = FindCycle(a, guess, z, p, o);
  const CycleResult cb = FindCycle(b, guess, z, p, o);
  ASSERT_TRUE(ca.converged()) << ca.message;
  ASSERT_TRUE(cb.converged()) << cb.message;
  EXPECT_LT((ca.state - cb.state).cwiseAbs().maxCoeff(), tol) << ca.state.transpose() << "\n" << cb.state.transpose();
  EXPECT_NEAR(ca.stride_time, cb.stride_time, tol);
  ASSERT_EQ(ca.outputs.size(), cb.outputs.size());
  EXPECT_LT((ca.outputs - cb.outputs).cwiseAbs().maxCoeff(), tol);
  ASSERT_TRUE(ca.floquet.ok() && cb.floquet.ok());
  const auto ma = Multipliers(ca.floquet), mb = Multipliers(cb.floquet);
  ASSERT_EQ(ma.size(), mb.size());
  for (size_t k = 0; k < ma.size(); ++k) {
    EXPECT_NEAR(std::abs(ma[k] - mb[k]), 0, tol) << k << ": " << ma[k] << " vs " << mb[k];
  }
  EXPECT_EQ(ca.floquet.stable, cb.floquet.stable);
}

TEST(ModelFileTwin, CompassGaitDeclaresTheSame) {
  const Twin t = Load("compass_gait");
  ExpectSameDeclarations(*t.builtin, *t.file);
}

TEST(ModelFileTwin, CompassGaitMapsAgree) {
  const Twin t = Load("compass_gait");
  const Vec z(0), p = t.builtin->DefaultParameters();
  for (const Vec& y : {Vec((Vec(4) << -0.2, 0.25, 1.1, -0.4).finished()),
                       Vec((Vec(4) << 0.3, -0.3, -0.7, 2.0).finished()),
                       t.builtin->DefaultContinuousState()}) {
    ExpectSameMaps(*t.builtin, *t.file, y, z, p, 1e-12);
  }
}

TEST(ModelFileTwin, CompassGaitGaitAgrees) {
  const Twin t = Load("compass_gait");
  ExpectSameGait(*t.builtin, *t.file, t.builtin->DefaultContinuousState(), 1e-10);
}

TEST(ModelFileTwin, PassiveBipedDeclaresTheSame) {
  const Twin t = Load("passive_biped");
  ExpectSameDeclarations(*t.builtin, *t.file);
}

TEST(ModelFileTwin, PassiveBipedMapsAgree) {
  const Twin t = Load("passive_biped");
  const Vec z(0), p = t.builtin->DefaultParameters();
  Vec p2 = p;  // an offset leg CoG and another foot radius: every term of the kinematics
  p2[t.builtin->parameters().IndexOf("l2y")] = 0.05;
  p2[t.builtin->parameters().IndexOf("rFoot")] = 0.3;
  for (const Vec& pp : {p, p2}) {
    for (const Vec& y : {Vec((Vec(4) << 0.2, -0.4, 0.35, 0.6).finished()),
                         Vec((Vec(4) << -0.1, 0.3, 0.5, -0.2).finished()),
                         t.builtin->DefaultContinuousState()}) {
      ExpectSameMaps(*t.builtin, *t.file, y, z, pp, 1e-12);
    }
  }
}

TEST(ModelFileTwin, PassiveBipedGaitAgrees) {
  const Twin t = Load("passive_biped");
  ExpectSameGait(*t.builtin, *t.file, t.builtin->DefaultContinuousState(), 1e-10);
}

// The compass gait with its bodies placed by a joint tree (compass_gait_tree.toml) against the
// same walker written with position expressions (compass_gait.toml): the tree builds the positions
// from link frames, so the two graphs differ, yet the physics is the same to rounding.
TEST(ModelFileTwin, CompassGaitJointTreeAgreesWithExpressions) {
  const auto expressions = BuiltinModels().Create(FilePath("compass_gait"));
  const auto tree = BuiltinModels().Create(FilePath("compass_gait_tree"));
  EXPECT_EQ(tree->name(), "compass_gait_tree");
  ExpectSameDeclarations(*expressions, *tree);
  const Vec z(0), p = expressions->DefaultParameters();
  for (const Vec& y : {Vec((Vec(4) << -0.2, 0.25, 1.1, -0.4).finished()),
                       Vec((Vec(4) << 0.3, -0.3, -0.7, 2.0).finished())}) {
    ExpectSameMaps(*expressions, *tree, y, z, p, 1e-12);
  }
  ExpectSameGait(*expressions, *tree, expressions->DefaultContinuousState(), 1e-10);
}

}  // namespace
}  // namespace hybridgait
