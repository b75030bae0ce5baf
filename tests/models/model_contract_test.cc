// The contract every registered model passes, run over every name in BuiltinModels() (models that
// are added later are covered automatically): declared layouts, default state, exact (Jet)
// derivatives against central finite differences, the jump map lands on the declared Poincare
// section, the stride-ending event is armed correctly at the default state, and the hot path
// allocates nothing.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "builtin_models.h"
#include "hybridgait/core/model.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

// Central finite-difference Jacobian of fn: R^n -> R^m at x. Step 1e-5 (1 + |x_j|): truncation
// error ~1e-10 |f'''|, round-off ~1e-11 |f|, both far below the 1e-6 tolerance of the checks.
Mat CentralDifference(const std::function<void(const Vec&, Vec*)>& fn, const Vec& x, int m) {
  Mat jac(m, x.size());
  Vec xp = x, xm = x, fp(m), fm(m);
  for (int j = 0; j < x.size(); ++j) {
    const double h = 1e-5 * (1.0 + std::abs(x[j]));
    xp = x;
    xm = x;
    xp[j] += h;
    xm[j] -= h;
    fn(xp, &fp);
    fn(xm, &fm);
    jac.col(j) = (fp - fm) / (xp[j] - xm[j]);
  }
  return jac;
}

// |exact - fd| <= 1e-6 max(1, largest |entry|), entry by entry.
void ExpectJacobianNear(const Mat& exact, const Mat& fd, const std::string& what) {
  ASSERT_EQ(exact.rows(), fd.rows());
  ASSERT_EQ(exact.cols(), fd.cols());
  const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
  for (int r = 0; r < exact.rows(); ++r) {
    for (int c = 0; c < exact.cols(); ++c) {
      EXPECT_NEAR(exact(r, c), fd(r, c), 1e-6 * scale)
          << what << " entry (" << r << ", " << c << ")\nexact:\n" << exact << "\nfd:\n" << fd;
    }
  }
}

class ModelContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = BuiltinModels().Create(GetParam());
    ASSERT_NE(model_, nullptr);
    y0_ = model_->DefaultContinuousState();
    z0_ = model_->DefaultDiscreteState();
    p0_ = model_->DefaultParameters();
    // Never hand a model a null pointer, even for an empty layout.
    zbuf_.assign(static_cast<size_t>(std::max(1, model_->nz())), 0.0);
    for (int i = 0; i < model_->nz(); ++i) zbuf_[static_cast<size_t>(i)] = z0_[i];
  }

  const double* z() const { return zbuf_.data(); }
  const double* p() const { return p0_.data(); }

  // The default state and a few seeded perturbations of it (the same ones on every run).
  std::vector<Vec> TestStates() const {
    std::vector<Vec> states{y0_};
    std::mt19937 rng(20261213);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int k = 0; k < 3; ++k) {
      Vec y = y0_;
      for (int i = 0; i < y.size(); ++i) y[i] += 0.05 * (1.0 + std::abs(y0_[i])) * normal(rng);
      states.push_back(y);
    }
    return states;
  }

  // A state on the guard of `event`, found by Newton steps from y along the guard's gradient.
  bool ProjectOntoGuard(int event, Vec* y) const {
    const int ny = model_->ny();
    Vec grad(ny);
    for (int it = 0; it < 50; ++it) {
      double g = 0;
      model_->EventGradient(event, 0.0, y->data(), z(), p(), &g, grad.data());
      if (std::abs(g) <= 1e-14 * (1.0 + y->cwiseAbs().maxCoeff())) return true;
      const double n2 = grad.squaredNorm();
      if (!(n2 > 0)) return false;
      *y -= (g / n2) * grad;
    }
    return false;
  }

  bool EndsStride(int event, const Vec& y) const {
    Vec yp(model_->ny());
    std::vector<double> zp(zbuf_.size());
    return model_->JumpMap(event, 0.0, y.data(), z(), p(), yp.data(), zp.data());
  }

  std::unique_ptr<HybridModel> model_;
  Vec y0_, z0_, p0_;
  std::vector<double> zbuf_;
};

TEST_P(ModelContract, DeclaresLayoutsWithUnitsAndDescriptions) {
  const HybridModel& m = *model_;
  const std::string& param = GetParam();
  if (param.size() < 5 || param.compare(param.size() - 5, 5, ".toml") != 0) {
    EXPECT_EQ(m.name(), param);  // a model file names itself in its [model] table
  }
  EXPECT_FALSE(m.description().empty());
  EXPECT_GT(m.ny(), 0) << "a model needs continuous states";
  EXPECT_GT(m.ne(), 0) << "a model needs at least one event";
  for (const Layout* layout : {&m.continuous_states(), &m.discrete_states(), &m.parameters()}) {
    for (const Variable& v : layout->variables()) {
      EXPECT_FALSE(v.unit.empty()) << layout->kind() << " '" << v.name << "' has no unit";
      EXPECT_FALSE(v.description.empty())
          << layout->kind() << " '" << v.name << "' has no description";
      EXPECT_TRUE(std::isfinite(v.default_value)) << layout->kind() << " '" << v.name << "'";
    }
  }
  for (const EventSpec& e : m.events()) {
    EXPECT_FALSE(e.name.empty());
    EXPECT_FALSE(e.description.empty()) << "event '" << e.name << "' has no description";
  }
  const SectionSpec& s = m.section();
  EXPECT_FALSE(s.periodic.empty()) << "the Poincare section needs periodic coordinates";
  EXPECT_FALSE(s.free.empty()) << "the Poincare section needs free coordinates";
  EXPECT_FALSE(s.description.empty());
  for (const std::string& d : s.dependent) {
    EXPECT_EQ(std::count(s.free.begin(), s.free.end(), d), 0)
        << "'" << d << "' is both free and dependent on the section";
  }
}

TEST_P(ModelContract, DefaultsAreFiniteAndValid) {
  EXPECT_EQ(y0_.size(), model_->ny());
  EXPECT_EQ(z0_.size(), model_->nz());
  EXPECT_EQ(p0_.size(), model_->np());
  EXPECT_TRUE(y0_.allFinite()) << y0_.transpose();
  EXPECT_TRUE(z0_.allFinite()) << z0_.transpose();
  EXPECT_NO_THROW(model_->CheckParameters(p()));
  Vec f(model_->ny()), g(model_->ne());
  model_->FlowMap(0.0, y0_.data(), z(), p(), f.data());
  model_->EventFunctions(0.0, y0_.data(), z(), p(), g.data());
  EXPECT_TRUE(f.allFinite()) << f.transpose();
  EXPECT_TRUE(g.allFinite()) << g.transpose();
  if (const auto energy = model_->MechanicalEnergy(y0_.data(), z(), p())) {
    EXPECT_TRUE(std::isfinite(*energy));
  }
}

TEST_P(ModelContract, FlowJacobianMatchesFiniteDifferences) {
  const int ny = model_->ny();
  for (const Vec& y : TestStates()) {
    Vec f(ny), f_jet(ny);
    Mat jac(ny, ny);
    model_->FlowMap(0.0, y.data(), z(), p(), f.data());
    model_->FlowJacobian(0.0, y.data(), z(), p(), f_jet.data(), jac.data());
    EXPECT_LE((f - f_jet).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + f.cwiseAbs().maxCoeff()));
    const Mat fd = CentralDifference(
        [&](const Vec& x, Vec* out) { model_->FlowMap(0.0, x.data(), z(), p(), out->data()); }, y,
        ny);
    ExpectJacobianNear(jac, fd, "flow map at y = " + ::testing::PrintToString(y.transpose()));
  }
}

TEST_P(ModelContract, EventGradientsMatchFiniteDifferences) {
  const int ny = model_->ny(), ne = model_->ne();
  for (const Vec& y : TestStates()) {
    Vec g_all(ne);
    model_->EventFunctions(0.0, y.data(), z(), p(), g_all.data());
    for (int i = 0; i < ne; ++i) {
      double g = 0;
      Mat grad(1, ny);
      model_->EventGradient(i, 0.0, y.data(), z(), p(), &g, grad.data());
      EXPECT_NEAR(g, g_all[i], 1e-14 * (1.0 + std::abs(g_all[i])));
      const Mat fd = CentralDifference(
          [&](const Vec& x, Vec* out) {
            Vec all(ne);
            model_->EventFunctions(0.0, x.data(), z(), p(), all.data());
            (*out)[0] = all[i];
          },
          y, 1);
      ExpectJacobianNear(grad, fd, "event " + model_->events()[static_cast<size_t>(i)].name);
    }
  }
}

// A jump map need only be defined near its guard: a multibody impact map with complementarity
// returns NaN where its solve fails (e.g. both feet at one point). States where the double jump map
// is not finite at the point or anywhere in the difference stencil are skipped (the Jet and double
// values must still agree there); every event must be checked at one state at least. The check
// at a simulated event state is in models_sim_test.
TEST_P(ModelContract, JumpJacobiansMatchFiniteDifferences) {
  const int ny = model_->ny(), ne = model_->ne();
  std::vector<double> zp(zbuf_.size()), zp_jet(zbuf_.size());
  for (int i = 0; i < ne; ++i) {
    const std::string name = model_->events()[static_cast<size_t>(i)].name;
    int checked = 0;
    for (const Vec& y : TestStates()) {
      Vec yp(ny), yp_jet(ny);
      Mat jac(ny, ny);
      const bool ends = model_->JumpMap(i, 0.0, y.data(), z(), p(), yp.data(), zp.data());
      const bool ends_jet =
          model_->JumpJacobian(i, 0.0, y.data(), z(), p(), yp_jet.data(), zp_jet.data(), jac.data());
      EXPECT_EQ(ends, ends_jet);
      EXPECT_EQ(yp.allFinite(), yp_jet.allFinite())
          << "jump map " << name << ": double " << yp.transpose() << ", Jet " << yp_jet.transpose();
      bool stencil_finite = yp.allFinite();
      const Mat fd = CentralDifference(
          [&](const Vec& x, Vec* out) {
            std::vector<double> zz(zbuf_.size());
            model_->JumpMap(i, 0.0, x.data(), z(), p(), out->data(), zz.data());
            stencil_finite = stencil_finite && out->allFinite();
          },
          y, ny);
      if (!stencil_finite) continue;
      ++checked;
      EXPECT_LE((yp - yp_jet).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + yp.cwiseAbs().maxCoeff()));
      ExpectJacobianNear(jac, fd, "jump map " + name + " at y = " +
                                      ::testing::PrintToString(y.transpose()));
    }
    EXPECT_GT(checked, 0) << "jump map " << name
                          << " is not finite near any of the test states";
  }
}

TEST_P(ModelContract, SectionCompletionIsAProjectionWithExactJacobian) {
  const int ny = model_->ny();
  const std::vector<int> dependent =
      model_->continuous_states().IndicesOf(model_->section().dependent);
  for (const Vec& y : TestStates()) {
    Vec c(ny), cc(ny), c_jet(ny);
    Mat jac(ny, ny);
    model_->CompleteSection(y.data(), z(), p(), c.data());
    model_->CompleteSection(c.data(), z(), p(), cc.data());
    EXPECT_LE((c - cc).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + c.cwiseAbs().maxCoeff()))
        << "completing twice changes the state";
    for (int i = 0; i < ny; ++i) {
      if (std::find(dependent.begin(), dependent.end(), i) == dependent.end()) {
        EXPECT_EQ(c[i], y[i]) << "CompleteSection changed '"
                              << model_->continuous_states()[i].name
                              << "', which is not a dependent coordinate of the section";
      }
    }
    model_->CompleteSectionJacobian(y.data(), z(), p(), c_jet.data(), jac.data());
    EXPECT_LE((c - c_jet).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + c.cwiseAbs().maxCoeff()));
    const Mat fd = CentralDifference(
        [&](const Vec& x, Vec* out) { model_->CompleteSection(x.data(), z(), p(), out->data()); },
        y, ny);
    ExpectJacobianNear(jac, fd, "section completion");
  }
}

TEST_P(ModelContract, StrideEndingJumpLandsOnTheSection) {
  const int ny = model_->ny();
  int stride_ending = 0;
  std::vector<double> zp(zbuf_.size());
  for (int i = 0; i < model_->ne(); ++i) {
    for (Vec y : TestStates()) {
      // A guard that is constant in this discrete state (disarmed: Remy's -1) has no surface.
      Vec grad(ny);
      double g0 = 0;
      model_->EventGradient(i, 0.0, y.data(), z(), p(), &g0, grad.data());
      if (grad.squaredNorm() == 0 && !model_->EventActive(i, 0.0, y.data(), z(), p())) continue;
      ASSERT_TRUE(ProjectOntoGuard(i, &y)) << "cannot find a state on the guard of event "
                                           << model_->events()[static_cast<size_t>(i)].name;
      Vec yp(ny), completed(ny);
      if (!model_->JumpMap(i, 0.0, y.data(), z(), p(), yp.data(), zp.data())) continue;
      ++stride_ending;
      ASSERT_TRUE(yp.allFinite()) << yp.transpose();
      model_->CompleteSection(yp.data(), z(), p(), completed.data());
      EXPECT_LE((completed - yp).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + yp.cwiseAbs().maxCoeff()))
          << "jump map " << model_->events()[static_cast<size_t>(i)].name << " from "
          << y.transpose() << " gives " << yp.transpose()
          << ", which is off the Poincare section (completed: " << completed.transpose() << ")";
    }
  }
  EXPECT_GT(stride_ending, 0) << "no event ends a stride";
}

TEST_P(ModelContract, StrideEndingEventIsNotPastItsGuardAtTheDefaultState) {
  Vec g(model_->ne());
  model_->EventFunctions(0.0, y0_.data(), z(), p(), g.data());
  for (int i = 0; i < model_->ne(); ++i) {
    if (!EndsStride(i, y0_)) continue;
    if (!model_->EventActive(i, 0.0, y0_.data(), z(), p())) continue;
    // On the guard (g = 0) is allowed: the simulator never counts a crossing at a restart point.
    switch (model_->events()[static_cast<size_t>(i)].direction) {
      case Direction::kRising:
        EXPECT_LE(g[i], 0.0) << "rising event " << model_->events()[static_cast<size_t>(i)].name
                             << " is active and already past its guard at the default state";
        break;
      case Direction::kFalling:
        EXPECT_GE(g[i], 0.0) << "falling event " << model_->events()[static_cast<size_t>(i)].name
                             << " is active and already past its guard at the default state";
        break;
      case Direction::kEither:
        break;
    }
  }
}

TEST_P(ModelContract, HotPathAllocatesNothing) {
  if (!testing::AllocationCounter::Available()) {
    GTEST_SKIP() << "allocation counting is unavailable in this build (sanitizers)";
  }
  const int ny = model_->ny(), ne = model_->ne();
  Vec f(ny), g(ne), yp(ny), jac_storage(ny * ny), grad(ny);
  std::vector<double> zp(zbuf_.size());
  const Vec y = y0_;
  double gi = 0;
  bool sink = false;
  auto run = [&] {
    model_->FlowMap(0.0, y.data(), z(), p(), f.data());
    model_->EventFunctions(0.0, y.data(), z(), p(), g.data());
    for (int i = 0; i < ne; ++i) {
      sink ^= model_->EventActive(i, 0.0, y.data(), z(), p());
      sink ^= model_->JumpMap(i, 0.0, y.data(), z(), p(), yp.data(), zp.data());
      model_->EventGradient(i, 0.0, y.data(), z(), p(), &gi, grad.data());
      sink ^= model_->JumpJacobian(i, 0.0, y.data(), z(), p(), yp.data(), zp.data(),
                                   jac_storage.data());
    }
    model_->CompleteSection(y.data(), z(), p(), yp.data());
    model_->FlowJacobian(0.0, y.data(), z(), p(), f.data(), jac_storage.data());
    model_->CompleteSectionJacobian(y.data(), z(), p(), yp.data(), jac_storage.data());
  };
  run();  // any first-use initialization happens outside the count
  testing::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) run();
  EXPECT_EQ(counter.count(), 0) << "the hot path of " << GetParam() << " allocated";
  EXPECT_TRUE(f.allFinite() && (sink || !sink));
}

std::string ParamName(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

INSTANTIATE_TEST_SUITE_P(Builtin, ModelContract, ::testing::ValuesIn(BuiltinModels().Names()),
                         ParamName);

// The model files of models/files/ (through the registry's .toml loader) pass the same contract.
std::vector<std::string> ModelFiles() {
  std::vector<std::string> files;
  for (const char* name :
       {"compass_gait", "compass_gait_tree", "passive_biped", "bounding_quadruped", "slip_runner"}) {
    files.push_back(std::string(HYBRIDGAIT_SOURCE_DIR) + "/models/files/" + name + ".toml");
  }
  return files;
}
std::string FileParamName(const ::testing::TestParamInfo<std::string>& info) {
  const size_t slash = info.param.rfind('/');
  return info.param.substr(slash + 1, info.param.size() - slash - 1 - 5);  // the file's stem
}
INSTANTIATE_TEST_SUITE_P(File, ModelContract, ::testing::ValuesIn(ModelFiles()), FileParamName);

}  // namespace
}  // namespace hybridgait
