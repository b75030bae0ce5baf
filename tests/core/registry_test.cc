#include "hybridgait/core/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/model_impl.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A one-state model with one event, to exercise the interface and its Jet adapter.
class Decay final : public ModelImpl<Decay, 1, 1> {
 public:
  Decay()
      : ModelImpl("decay", "y' = -k y^2",
                  Layout("continuous state", {{"y", "1", 1.0, "value"}}),
                  Layout("discrete state", {}),
                  Layout("parameter", {{"k", "1", 2.0, "rate"}}),
                  {{"half", Direction::kFalling, 0, "y crosses 1/2"}}, {}) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double* p, T* dydt) const {
    dydt[0] = -p[0] * y[0] * y[0];
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double*, T* g) const {
    g[0] = y[0] * y[0] - 0.25;
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double*, T* y_plus, double*) const {
    y_plus[0] = 3.0 * y[0];
    return true;
  }
};

TEST(Registry, CreatesByNameAndListsKnownOnUnknown) {
  ModelRegistry r;
  r.Register("decay", [] { return std::make_unique<Decay>(); });
  EXPECT_TRUE(r.Contains("decay"));
  EXPECT_EQ(r.Create("decay")->name(), "decay");
  EXPECT_THAT([&] { r.Create("decy"); },
              ThrowsMessage<UnknownName>(HasSubstr("unknown model 'decy'; known: decay")));
  EXPECT_THROW(r.Register("decay", [] { return std::make_unique<Decay>(); }), InvalidArgument);
}

TEST(Registry, ReplacesAndRemovesModelsAddedAtRunTime) {
  ModelRegistry r;
  int made = 0;
  r.Replace("decay", [&made] {
    ++made;
    return std::make_unique<Decay>();
  }, "python");
  r.Replace("decay", [&made] {
    made += 10;
    return std::make_unique<Decay>();
  }, "python");
  EXPECT_EQ(r.Names(), std::vector<std::string>{"decay"});
  r.Create("decay");
  EXPECT_EQ(made, 10);  // the second factory replaced the first
  EXPECT_TRUE(r.Remove("decay", "python"));
  EXPECT_FALSE(r.Remove("decay", "python"));
  EXPECT_FALSE(r.Contains("decay"));
  EXPECT_THROW(r.Replace("decay", nullptr, "python"), InvalidArgument);
  // A model of another origin (a built-in, a plugin) is neither replaced nor removed.
  r.Register("builtin", [] { return std::make_unique<Decay>(); });
  EXPECT_THAT([&] { r.Replace("builtin", [] { return std::make_unique<Decay>(); }, "python"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("taken by a built-in model")));
  EXPECT_THROW(r.Remove("builtin", "python"), InvalidArgument);
  EXPECT_TRUE(r.Contains("builtin"));
}

TEST(ModelImpl, JetDerivativesMatchClosedForm) {
  const Decay m;
  const double y = 0.7, k = 2.0;
  double f, dfdy, g, dgdy, yp, dyp;
  m.FlowJacobian(0, &y, nullptr, &k, &f, &dfdy);
  EXPECT_DOUBLE_EQ(f, -k * y * y);
  EXPECT_DOUBLE_EQ(dfdy, -2 * k * y);
  m.EventGradient(0, 0, &y, nullptr, &k, &g, &dgdy);
  EXPECT_DOUBLE_EQ(g, y * y - 0.25);
  EXPECT_DOUBLE_EQ(dgdy, 2 * y);
  EXPECT_TRUE(m.JumpJacobian(0, 0, &y, nullptr, &k, &yp, nullptr, &dyp));
  EXPECT_DOUBLE_EQ(yp, 2.1);
  EXPECT_DOUBLE_EQ(dyp, 3.0);
  EXPECT_EQ(m.EventIndex("half"), 0);
  EXPECT_THAT([&] { m.EventIndex("full"); },
              ThrowsMessage<UnknownName>(HasSubstr("unknown event 'full' for model decay")));
}

}  // namespace
}  // namespace hybridgait
