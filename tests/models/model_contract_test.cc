// The contract every registered model passes, run over every name in BuiltinModels() (models that
// are added later are covered automatically) and the model files of models/files/: the checks of
// hybridgait/poincare/model_check.h (declared layouts, default state, exact (Jet) derivatives
// against central finite differences, the jump map lands on the declared Poincare section, the
// stride-ending event is armed correctly at the default state, one stride from the default state)
// that `hybridgait check-model` runs on a plugin author's model, and the hot path allocates nothing.
// The checks are shown to fail on models that break them (ModelChecks.*).
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "builtin_models.h"
#include "hybridgait/core/model.h"
#include "hybridgait/poincare/model_check.h"

namespace hybridgait {
namespace model_contract_test {

using Vec = Eigen::VectorXd;

class ModelContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = BuiltinModels().Create(GetParam());
    ASSERT_NE(model_, nullptr);
    y0_ = model_->DefaultContinuousState();
    p0_ = model_->DefaultParameters();
    // Never hand a model a null pointer, even for an empty layout.
    zbuf_.assign(static_cast<size_t>(std::max(1, model_->nz())), 0.0);
    const Vec z0 = model_->DefaultDiscreteState();
    for (int i = 0; i < model_->nz(); ++i) zbuf_[static_cast<size_t>(i)] = z0[i];
  }

  const double* z() const { return zbuf_.data(); }
  const double* p() const { return p0_.data(); }

  std::unique_ptr<HybridModel> model_;
  Vec y0_, p0_;
  std::vector<double> zbuf_;
};

TEST_P(ModelContract, NamesItself) {
  const std::string& param = GetParam();
  if (param.size() < 5 || param.compare(param.size() - 5, 5, ".toml") != 0) {
    EXPECT_EQ(model_->name(), param);  // a model file names itself in its [model] table
  }
}

TEST_P(ModelContract, PassesEveryModelCheck) {
  const std::vector<ModelCheckResult> results = CheckModel(*model_);
  ASSERT_EQ(results.size(), ModelCheckNames().size());
  for (const ModelCheckResult& r : results) {
    EXPECT_EQ(r.status, ModelCheckStatus::kPassed)
        << r.name << " (" << r.title << "): " << r.message << "; fix: " << r.fix;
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

// A registered model with one part deliberately broken, so that each check is seen to fail with
// its own message and every other check still passes.
enum class Break { kFlowJacobian, kEventDirection, kJumpOffSection };

class Broken final : public HybridModel {
 public:
  Broken(std::unique_ptr<HybridModel> inner, Break what)
      : HybridModel(inner->name(), inner->description(), inner->continuous_states(),
                    inner->discrete_states(), inner->parameters(), Events(*inner, what),
                    inner->section(), OwnOutputs(*inner)),
        inner_(std::move(inner)),
        what_(what),
        dependent_(inner_->section().dependent.empty()
                       ? 0
                       : inner_->continuous_states().IndexOf(inner_->section().dependent[0])) {}

  Vec DefaultContinuousState() const override { return inner_->DefaultContinuousState(); }
  Vec DefaultDiscreteState() const override { return inner_->DefaultDiscreteState(); }
  void CheckParameters(const double* p) const override { inner_->CheckParameters(p); }
  void FlowMap(double t, const double* y, const double* z, const double* p,
               double* dydt) const override {
    inner_->FlowMap(t, y, z, p, dydt);
  }
  void EventFunctions(double t, const double* y, const double* z, const double* p,
                      double* g) const override {
    inner_->EventFunctions(t, y, z, p, g);
  }
  bool EventActive(int event, double t, const double* y, const double* z,
                   const double* p) const override {
    return inner_->EventActive(event, t, y, z, p);
  }
  bool JumpMap(int event, double t, const double* y, const double* z, const double* p,
               double* y_plus, double* z_plus) const override {
    const bool ends = inner_->JumpMap(event, t, y, z, p, y_plus, z_plus);
    if (what_ == Break::kJumpOffSection && ends) y_plus[dependent_] += 0.1;
    return ends;
  }
  void CompleteSection(const double* y_in, const double* z, const double* p,
                       double* y_out) const override {
    inner_->CompleteSection(y_in, z, p, y_out);
  }
  void FlowJacobian(double t, const double* y, const double* z, const double* p, double* dydt,
                    double* dfdy) const override {
    inner_->FlowJacobian(t, y, z, p, dydt, dfdy);
    if (what_ == Break::kFlowJacobian) dfdy[ny() - 1] += 0.5;  // d(last rate) / d(first state)
  }
  void EventGradient(int event, double t, const double* y, const double* z, const double* p,
                     double* g, double* dgdy) const override {
    inner_->EventGradient(event, t, y, z, p, g, dgdy);
  }
  bool JumpJacobian(int event, double t, const double* y, const double* z, const double* p,
                    double* y_plus, double* z_plus, double* jac) const override {
    const bool ends = inner_->JumpJacobian(event, t, y, z, p, y_plus, z_plus, jac);
    if (what_ == Break::kJumpOffSection && ends) y_plus[dependent_] += 0.1;  // consistent
    return ends;
  }
  void CompleteSectionJacobian(const double* y_in, const double* z, const double* p,
                               double* y_out, double* jac) const override {
    inner_->CompleteSectionJacobian(y_in, z, p, y_out, jac);
  }
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override {
    return inner_->MechanicalEnergy(y, z, p);
  }
  void StrideOutputs(const StrideEnds& s, double* values) const override {
    inner_->StrideOutputs(s, values);
  }

 private:
  static std::vector<EventSpec> Events(const HybridModel& m, Break what) {
    std::vector<EventSpec> events = m.events();
    if (what == Break::kEventDirection) {
      for (EventSpec& e : events) {
        e.direction = e.direction == Direction::kFalling ? Direction::kRising : Direction::kFalling;
      }
    }
    return events;
  }
  static std::vector<OutputSpec> OwnOutputs(const HybridModel& m) {  // without stride_time
    return std::vector<OutputSpec>(m.outputs().begin() + 1, m.outputs().end());
  }

  std::unique_ptr<HybridModel> inner_;
  Break what_;
  int dependent_;
};

// The checks that fail on `model`, each with its message.
std::vector<ModelCheckResult> Failures(const HybridModel& model) {
  std::vector<ModelCheckResult> failed;
  for (const ModelCheckResult& r : CheckModel(model)) {
    if (r.failed()) failed.push_back(r);
  }
  return failed;
}

TEST(ModelChecks, AWrongFlowJacobianEntryIsNamed) {
  const Broken model(BuiltinModels().Create("simplest_walker"), Break::kFlowJacobian);
  const std::vector<ModelCheckResult> failed = Failures(model);
  ASSERT_EQ(failed.size(), 1u) << failed.at(0).name;
  EXPECT_EQ(failed[0].name, "flow_jacobian");
  EXPECT_NE(failed[0].message.find("d dphi / d theta is "), std::string::npos) << failed[0].message;
  EXPECT_NE(failed[0].message.find("central differences give"), std::string::npos);
  EXPECT_NE(failed[0].fix.find("FlowJacobian must be the derivative of FlowMap"), std::string::npos);
}

TEST(ModelChecks, AJumpOffTheSectionIsFound) {
  const Broken model(BuiltinModels().Create("simplest_walker"), Break::kJumpOffSection);
  const std::vector<ModelCheckResult> failed = Failures(model);
  ASSERT_EQ(failed.size(), 1u) << failed.at(0).name;
  EXPECT_EQ(failed[0].name, "jumps_land_on_section");
  EXPECT_NE(failed[0].message.find("off the Poincare section"), std::string::npos)
      << failed[0].message;
}

TEST(ModelChecks, AReversedEventDirectionIsFound) {
  // The ball starts above the floor with its falling guard positive: declared rising, the event is
  // past its guard at the start, and the first bounce is never detected.
  const Broken model(BuiltinModels().Create("bouncing_ball"), Break::kEventDirection);
  bool direction = false;
  for (const ModelCheckResult& r : Failures(model)) {
    if (r.name == "event_directions") {
      direction = true;
      EXPECT_NE(r.message.find("rising event"), std::string::npos) << r.message;
      EXPECT_NE(r.message.find("already past its guard"), std::string::npos) << r.message;
    } else {
      EXPECT_EQ(r.name, "one_stride") << r.message;  // the ball falls through the floor
    }
  }
  EXPECT_TRUE(direction);
  // The same model with its directions right passes.
  for (const ModelCheckResult& r : CheckModel(*BuiltinModels().Create("bouncing_ball"))) {
    EXPECT_FALSE(r.failed()) << r.name << ": " << r.message;
  }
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

}  // namespace model_contract_test
}  // namespace hybridgait
