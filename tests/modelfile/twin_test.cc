// The built-in models as model files (models/files/*.toml), each against its built-in twin: the
// flow, guards, jump maps and their Jet Jacobians at sample states, one simulated stride, the limit
// cycle and its Floquet multipliers. The file twin derives its equations symbolically from body
// positions, the built-in through the multibody layer's automatic differentiation: agreement to
// rounding is an independent check of both.
#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "bounding_quadruped/bounding_quadruped.h"
#include "builtin_models.h"
#include "hybridgait/core/plugin_loader.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/modelfile/generated_model.h"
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
  EXPECT_LT((ra.y_final - rb.y_final).cwiseAbs().maxCoeff(), tol) << (ra.y_final - rb.y_final).transpose();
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

TEST(ModelFileTwin, BoundingQuadrupedDeclaresTheSame) {
  const Twin t = Load("bounding_quadruped");
  ExpectSameDeclarations(*t.builtin, *t.file);
  EXPECT_EQ(t.builtin->discrete_states().Names(), t.file->discrete_states().Names());
  EXPECT_EQ(t.builtin->DefaultDiscreteState(), t.file->DefaultDiscreteState());
  for (int i = 0; i < t.builtin->nz(); ++i) {  // the phases' range 1..2
    EXPECT_EQ(t.builtin->discrete_states()[i].lower, t.file->discrete_states()[i].lower) << i;
    EXPECT_EQ(t.builtin->discrete_states()[i].upper, t.file->discrete_states()[i].upper) << i;
  }
  for (int i = 0; i < t.builtin->np(); ++i) {  // parameter ranges, the excitation's included
    EXPECT_EQ(t.builtin->parameters()[i].lower, t.file->parameters()[i].lower) << i;
    EXPECT_EQ(t.builtin->parameters()[i].upper, t.file->parameters()[i].upper) << i;
    EXPECT_EQ(t.builtin->parameters()[i].lower_open, t.file->parameters()[i].lower_open) << i;
    EXPECT_EQ(t.builtin->parameters()[i].unit, t.file->parameters()[i].unit) << i;
  }
}

// In all four contact phases, at the default state and at a state with both feet near the
// ground, with excitation harmonics beyond the defaults' two and a nonzero resting angle.
void ExpectSameQuadrupedMaps(const HybridModel& a, const HybridModel& b, double tol) {
  const Vec p = a.DefaultParameters();
  Vec p2 = p;
  p2[a.parameters().IndexOf("sinlF_3")] = 0.02;
  p2[a.parameters().IndexOf("coslB_10")] = -0.01;
  p2[a.parameters().IndexOf("alphaF_0")] = 0.1;
  p2[a.parameters().IndexOf("slope")] = 0.05;
  Vec y1 = a.DefaultContinuousState();
  y1[a.continuous_states().IndexOf("time")] = 0.7;
  y1[a.continuous_states().IndexOf("y")] = 0.85;
  for (const Vec& pp : {p, p2}) {
    for (const Vec& y : {a.DefaultContinuousState(), y1}) {
      for (double zf : {1.0, 2.0}) {
        for (double zb : {1.0, 2.0}) {
          const Vec z = (Vec(3) << zf, zb, 0.0).finished();
          ExpectSameMaps(a, b, y, z, pp, tol);
        }
      }
    }
  }
}

TEST(ModelFileTwin, BoundingQuadrupedMapsAgree) {
  const Twin t = Load("bounding_quadruped");
  ExpectSameQuadrupedMaps(*t.builtin, *t.file, 1e-12);
}

// One stride with its events (times, which events, contact phases) and COT, at tight integrator
// tolerances. The twins' flows differ in round-off only (the built-in solves through its leg
// block, the file through the whole mass matrix), so they take other steps and agree on the
// positive work, an integral, to its integration error: about 1e-8 at the default rtol 1e-10,
// 1e-10 at rtol 1e-12 (0.27 * 4e-10 seen), and within 1e-10 at rtol 1e-13.
void ExpectSameQuadrupedStride(const HybridModel& a, const HybridModel& b) {
  const Vec y0 = a.DefaultContinuousState(), z0 = a.DefaultDiscreteState();
  const Vec p = a.DefaultParameters();
  SimulatorOptions tight;
  tight.rtol = 1e-13;
  tight.atol = 1e-15;
  Simulator sa(a, tight), sb(b, tight);
  const SimulationResult ra = sa.Simulate(y0, z0, p, 1);
  const SimulationResult rb = sb.Simulate(y0, z0, p, 1);
  ASSERT_TRUE(ra.ok()) << ra.message;
  ASSERT_TRUE(rb.ok()) << rb.message;
  ASSERT_EQ(ra.events.size(), rb.events.size());
  int touchdowns = 0, liftoffs = 0;
  for (int k = 0; k < ra.events.size(); ++k) {
    EXPECT_EQ(ra.events[k].event, rb.events[k].event) << k;
    EXPECT_NEAR(ra.events[k].time, rb.events[k].time, 1e-10) << k;
    EXPECT_EQ(ra.events.z_plus(k).head(2), rb.events.z_plus(k).head(2)) << k;  // contact phases
    touchdowns += ra.events[k].event == 0 || ra.events[k].event == 2;
    liftoffs += ra.events[k].event == 1 || ra.events[k].event == 3;
  }
  EXPECT_EQ(touchdowns, 2);  // each foot touches down and lifts off once
  EXPECT_EQ(liftoffs, 2);
  EXPECT_GT(ra.events.size(), 20);  // and the power kinks
  EXPECT_NEAR(ra.t_final, rb.t_final, 1e-10);
  EXPECT_LT((ra.y_final - rb.y_final).cwiseAbs().maxCoeff(), 1e-10) << (ra.y_final - rb.y_final).transpose();
  const int cot = a.discrete_states().IndexOf("COT");
  EXPECT_GT(ra.z_final[cot], 0.05);
  EXPECT_NEAR(ra.z_final[cot], rb.z_final[cot], 1e-10);
}

TEST(ModelFileTwin, BoundingQuadrupedStrideAgrees) {
  const Twin t = Load("bounding_quadruped");
  ExpectSameQuadrupedStride(*t.builtin, *t.file);
}

// The periodic gait and its exact multipliers, searched from near it (the gait rounded to 6
// digits) with the exact Jacobian: a couple of Newton steps, where a search from the default state
// takes about 140 strides of each model.
void ExpectSameQuadrupedCycle(const HybridModel& a, const HybridModel& b) {
  const Vec z = a.DefaultDiscreteState(), p = a.DefaultParameters();
  const Vec near = (Vec(16) << 0, 0.734229, 1.174358, 0.007203, 0.000928, 0.174403, -0.359717,
                    0.600941, 1.064852, -0.370348, 0.084776, 0.996112, 0.969425, -0.068375, 0, 0)
                       .finished();
  CycleOptions o;
  o.jacobian = CycleJacobian::kExact;
  o.floquet.method = FloquetMethod::kExact;
  const CycleResult ca = FindCycle(a, near, z, p, o);
  const CycleResult cb = FindCycle(b, near, z, p, o);
  ASSERT_TRUE(ca.converged()) << ca.message;
  ASSERT_TRUE(cb.converged()) << cb.message;
  EXPECT_LT((ca.state - cb.state).cwiseAbs().maxCoeff(), 1e-10) << ca.state.transpose() << "\n" << cb.state.transpose();
  EXPECT_NEAR(ca.stride_time, cb.stride_time, 1e-10);
  ASSERT_EQ(ca.outputs.size(), cb.outputs.size());
  for (int o2 = 0; o2 < ca.outputs.size(); ++o2) {
    // positive_work and COT carry the work integral's integration error (see above).
    const std::string& name = a.outputs()[static_cast<size_t>(o2)].name;
    const double tol = name == "positive_work" || name == "COT" ? 1e-8 : 1e-10;
    EXPECT_NEAR(ca.outputs[o2], cb.outputs[o2], tol) << name;
  }
  ASSERT_TRUE(ca.floquet.ok() && cb.floquet.ok());
  const auto ma = Multipliers(ca.floquet), mb = Multipliers(cb.floquet);
  ASSERT_EQ(ma.size(), mb.size());
  for (size_t k = 0; k < ma.size(); ++k) {
    EXPECT_NEAR(std::abs(ma[k] - mb[k]), 0, 1e-10) << k << ": " << ma[k] << " vs " << mb[k];
  }
  EXPECT_GT(std::abs(ma[0]), 1.5);  // the default excitation's gait is unstable
  EXPECT_EQ(ca.floquet.stable, cb.floquet.stable);
}

TEST(ModelFileTwin, BoundingQuadrupedCycleAgrees) {
  const Twin t = Load("bounding_quadruped");
  ExpectSameQuadrupedCycle(*t.builtin, *t.file);
}

// The built-in's remy_impacts is the file's `complementarity = false` on both touchdowns: the foot
// already down stays closed whatever the sign of its impulse.
std::unique_ptr<HybridModel> QuadrupedFile(bool complementarity) {
  std::ifstream in(FilePath("bounding_quadruped"));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string on = "complementarity = true", off = "complementarity = false";
  int replaced = 0;
  for (size_t at = s.find(on); !complementarity && at != std::string::npos; at = s.find(on, at)) {
    s.replace(at, on.size(), off);
    ++replaced;
  }
  EXPECT_EQ(replaced, complementarity ? 0 : 2);  // both touchdowns
  return modelfile::ParseModelFile(s, "bounding_quadruped.toml");
}

TEST(ModelFileTwin, BoundingQuadrupedRemyImpactsAgree) {
  BoundingQuadrupedOptions options;
  options.remy_impacts = true;
  const BoundingQuadruped builtin(options);
  const std::unique_ptr<HybridModel> file = QuadrupedFile(false), plain = QuadrupedFile(true);
  ExpectSameQuadrupedMaps(builtin, *file, 1e-12);
  ExpectSameQuadrupedStride(builtin, *file);
  // Where the option matters: the front foot touches down, the back foot in stance, at a state
  // where complementarity releases the back foot (its impulse would pull).
  const Vec p = file->DefaultParameters(), z = (Vec(3) << 2.0, 1.0, 0.0).finished();
  Vec y = file->DefaultContinuousState();
  y[file->continuous_states().IndexOf("dphi")] = -3.0;  // pitching nose down: the back foot rises
  const int front = file->events().front().name == "front_touchdown" ? 0 : -1;
  ASSERT_EQ(front, 0);
  Vec ya(16), yb(16), yc(16), za = z, zb = z, zc = z;
  builtin.JumpMap(front, 0, y.data(), z.data(), p.data(), ya.data(), za.data());
  file->JumpMap(front, 0, y.data(), z.data(), p.data(), yb.data(), zb.data());
  plain->JumpMap(front, 0, y.data(), z.data(), p.data(), yc.data(), zc.data());
  EXPECT_LT((ya - yb).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(za, zb);
  EXPECT_EQ(zb[1], 1.0);  // held: stance
  EXPECT_EQ(zc[1], 2.0);  // released: flight
  EXPECT_GT((yb - yc).cwiseAbs().maxCoeff(), 1e-3);
}

// The flow with held contacts, the guards reading their forces and the impacts with a foot held:
// no allocation once a thread's buffers are sized.
TEST(ModelFileTwin, BoundingQuadrupedHotPathAllocatesNothing) {
  if (!testing::AllocationCounter::Available()) GTEST_SKIP() << "allocation counting unavailable";
  const Twin t = Load("bounding_quadruped");
  const HybridModel& m = *t.file;
  const Vec y = m.DefaultContinuousState(), p = m.DefaultParameters();
  const int n = m.ny();
  Vec f(n), jac(n * n), g(m.ne()), dg(n), yp(n), zp(m.nz());
  const Vec both = (Vec(3) << 1.0, 1.0, 0.0).finished(), front = (Vec(3) << 1.0, 2.0, 0.0).finished();
  const auto all = [&] {
    for (const Vec* zz : {&both, &front}) {
      m.FlowMap(0, y.data(), zz->data(), p.data(), f.data());
      m.FlowJacobian(0, y.data(), zz->data(), p.data(), f.data(), jac.data());
      m.EventFunctions(0, y.data(), zz->data(), p.data(), g.data());
      m.EventGradient(1, 0, y.data(), zz->data(), p.data(), g.data(), dg.data());
      zp = *zz;  // same size: no allocation
      m.JumpMap(2, 0, y.data(), zz->data(), p.data(), yp.data(), zp.data());
      m.JumpJacobian(2, 0, y.data(), zz->data(), p.data(), yp.data(), zp.data(), jac.data());
    }
  };
  all();
  testing::AllocationCounter counter;
  all();
  EXPECT_EQ(counter.count(), 0);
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

#ifdef HYBRIDGAIT_GENERATED_COMPASS_GAIT
// Model files compiled into plugins (hybridgait_add_model(TARGET FILE.toml), tests/modelfile/
// CMakeLists.txt) against the same files read at run time: the compiled programs run the graph's
// operations in its order, so the maps and Jet Jacobians agree to rounding, and the gait (stride,
// cycle, exact multipliers) to 1e-10.
struct Generated {
  ModelRegistry registry;
  std::unique_ptr<HybridModel> file, generated;
};

void LoadGenerated(const std::string& plugin, const std::string& file, Generated* g) {
  const LoadedPlugin loaded = LoadPlugin(plugin, &g->registry);
  g->file = modelfile::LoadModelFile(FilePath(file));
  ASSERT_EQ(loaded.models, std::vector<std::string>{g->file->name()});  // the file's [model] name
  g->generated = g->registry.Create(g->file->name());
  ExpectSameDeclarations(*g->file, *g->generated);
}

TEST(GeneratedModelFile, CompassGaitAgreesWithItsFile) {
  Generated g;
  LoadGenerated(HYBRIDGAIT_GENERATED_COMPASS_GAIT, "compass_gait", &g);
  const Vec z(0), p = g.file->DefaultParameters();
  for (const Vec& y : {Vec((Vec(4) << -0.2, 0.25, 1.1, -0.4).finished()), g.file->DefaultContinuousState()}) {
    ExpectSameMaps(*g.file, *g.generated, y, z, p, 1e-14);
  }
  ExpectSameGait(*g.file, *g.generated, g.file->DefaultContinuousState(), 1e-10);
  // The flow map is the emitted one with its solve unrolled (no contact held by the discrete
  // state), behind the simulator's one-call binding; the file reads its graph without one.
  EXPECT_NE(g.generated->BoundFlow(), nullptr);
  EXPECT_EQ(g.file->BoundFlow(), nullptr);
  ASSERT_NE(modelfile::FileModelDrawing(*g.file), nullptr);  // the file has a [drawing] ...
  const ModelDrawing* drawing = g.registry.Drawing(g.file->name());  // ... and so has the plugin
  ASSERT_NE(drawing, nullptr);
  EXPECT_TRUE(drawing->draw);
}

TEST(GeneratedModelFile, BoundingQuadrupedAgreesWithItsFile) {
  Generated g;
  LoadGenerated(HYBRIDGAIT_GENERATED_BOUNDING_QUADRUPED, "bounding_quadruped", &g);
  ExpectSameQuadrupedMaps(*g.file, *g.generated, 1e-14);
  ExpectSameQuadrupedStride(*g.file, *g.generated);
  ExpectSameQuadrupedCycle(*g.file, *g.generated);
  EXPECT_EQ(g.generated->BoundFlow(), nullptr);  // contacts held by the phases: the file's loops
}
#endif

// The flow map hybridgait-emit-cpp writes with the mass-matrix solve unrolled: the SLIP runner's
// point mass has a diagonal mass matrix, so its factor has no off-diagonal entry; the compass
// gait's is full; the quadruped holds contacts through its discrete state and gets none.
TEST(GeneratedModelFile, UnrollsTheFlowSolveWithoutStructuralZeros) {
  const std::string slip = modelfile::EmitModelFilePlugin(FilePath("slip_runner"), "slip");
  EXPECT_NE(slip.find("void FusedFlow("), std::string::npos);
  EXPECT_NE(slip.find("const T L1_1 = sqrt(d1);"), std::string::npos);
  EXPECT_EQ(slip.find("L1_0"), std::string::npos);
  EXPECT_NE(slip.find(", &FusedFlow},"), std::string::npos);
  const std::string compass = modelfile::EmitModelFilePlugin(FilePath("compass_gait"), "cg");
  EXPECT_NE(compass.find("const T d1 = t"), std::string::npos);
  EXPECT_NE(compass.find(" - L1_0 * L1_0;"), std::string::npos) << "a full 2 x 2 factor";
  const std::string quadruped =
      modelfile::EmitModelFilePlugin(FilePath("bounding_quadruped"), "bq");
  EXPECT_EQ(quadruped.find("FusedFlow"), std::string::npos);
}

}  // namespace
}  // namespace hybridgait
