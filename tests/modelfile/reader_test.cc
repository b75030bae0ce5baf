// The model-file reader: a small valid file against closed forms (a pendulum's mass matrix and
// gravity torque, its energy), and every kind of bad file giving one line "FILE:LINE: key 'x':
// problem; fix" with the right line; then seeded fuzzing of a valid file.
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/excitation.h"
#include "bad_files.h"
#include "fuzz_files.h"
#include "hybridgait/modelfile/model_file.h"

namespace hybridgait::modelfile {
namespace {

// A pendulum of length l with a point mass m and a rotational spring of stiffness c, swinging
// until the bob crosses the vertical.
constexpr const char* kPendulum = R"TOML([model]
name = "pendulum"
gravity = ["0", "-g"]
[[parameters]]
name = "m"
default = 2.0
lower = 0
lower_open = true
[[parameters]]
name = "l"
default = 0.5
[[parameters]]
name = "g"
default = 9.81
[[parameters]]
name = "c"
default = 0.3
[[coordinates]]
name = "q"
default = 0.4
rate_default = 0.1
[definitions]
s = "sin(q)"
[points]
bob = ["l*s", "-l*cos(q)"]
[[bodies]]
name = "bob"
mass = "m"
inertia = "0.01"
point = "bob"
angle = "q"
[[contacts]]
name = "tip"
point = "bob"
[forces]
q = "-c*q"
[[events]]
name = "vertical"
guard = "q"
direction = "falling"
ends_stride = true
[events.jump]
dq = "-dq"
[[outputs]]
name = "swing"
value = "start.q - q"
)TOML";

TEST(ModelFileReader, PendulumMatchesClosedForm) {
  const auto m = ParseModelFile(kPendulum, "pendulum.toml");
  EXPECT_EQ(m->name(), "pendulum");
  EXPECT_EQ(m->continuous_states().Names(), (std::vector<std::string>{"q", "dq"}));
  const double mm = 2.0, l = 0.5, g = 9.81, c = 0.3, J = 0.01;
  const double y[2] = {0.4, 0.1}, p[4] = {mm, l, g, c};
  double f[2];
  m->FlowMap(0, y, nullptr, p, f);
  EXPECT_DOUBLE_EQ(f[0], 0.1);
  EXPECT_NEAR(f[1], (-mm * g * l * std::sin(0.4) - c * 0.4) / (mm * l * l + J), 1e-14);
  // Energy: kinetic + gravity (the force -c q is not a potential here).
  const double T = 0.5 * (mm * l * l + J) * 0.01, V = -mm * g * l * std::cos(0.4);
  EXPECT_NEAR(*m->MechanicalEnergy(y, nullptr, p), T + V, 1e-14);
  // Jet Jacobian against central differences.
  double f0[2], jac[4];
  m->FlowJacobian(0, y, nullptr, p, f0, jac);
  for (int k = 0; k < 2; ++k) {
    double yp[2] = {y[0], y[1]}, ym[2] = {y[0], y[1]}, fp[2], fm[2];
    yp[k] += 1e-6;
    ym[k] -= 1e-6;
    m->FlowMap(0, yp, nullptr, p, fp);
    m->FlowMap(0, ym, nullptr, p, fm);
    for (int r = 0; r < 2; ++r) EXPECT_NEAR(jac[r + 2 * k], (fp[r] - fm[r]) / 2e-6, 1e-7);
  }
  double yplus[2];
  EXPECT_TRUE(m->JumpMap(0, 0, y, nullptr, p, yplus, nullptr));
  EXPECT_DOUBLE_EQ(yplus[1], -0.1);
}

// The excitation's motor position and rate (with an offset and a third harmonic) as an actuator's
// force and a state's rate, against FourierExcitation::Evaluate.
TEST(ModelFileReader, ExcitationMatchesFourierExcitation) {
  const std::string text = std::string(kPendulum) + R"TOML([[states]]
name = "clock"
rate = "du_hip"
[excitation]
clock = "t + 0.1"
frequency = "f"
frequency_default = 0.7
harmonics = 3
[[excitation.actuators]]
name = "hip"
offset = 0.2
sin = [0.3, 0.0, -0.1]
cos = [0.05]
[[actuators]]
name = "motor"
coordinate = "q"
force = "u_hip"
motor_rate = "du_hip"
)TOML";
  const auto m = ParseModelFile(text, "excited.toml");
  const std::vector<std::string> names = {"m", "l", "g", "c", "f", "hip_offset", "sinhip_1", "sinhip_2",
                                          "sinhip_3", "coship_1", "coship_2", "coship_3"};
  ASSERT_EQ(m->parameters().Names(), names);
  const Eigen::VectorXd p = m->DefaultParameters();
  EXPECT_EQ(p[5], 0.2);
  EXPECT_EQ(p[8], -0.1);
  const FourierExcitation reference({{"hip", "1", {0.3, 0.0, -0.1}, {0.05}, true, 0.2}}, 3, 4, "f", 0.7);
  const double y[3] = {0.4, 0.1, 0};
  for (double t : {0.0, 0.37, 2.9}) {
    double u, du, f[3];
    reference.Evaluate(t + 0.1, p.data(), &u, &du);
    m->FlowMap(t, y, nullptr, p.data(), f);
    const double mm = 2.0, l = 0.5, g = 9.81, c = 0.3, J = 0.01;
    EXPECT_NEAR(f[1], (-mm * g * l * std::sin(0.4) - c * 0.4 + u) / (mm * l * l + J), 1e-14) << t;
    EXPECT_NEAR(f[2], du, 1e-14) << t;
  }
}

TEST(ModelFileReader, HotPathAllocatesNothingAfterTheFirstCall) {
  if (!testing::AllocationCounter::Available()) GTEST_SKIP() << "allocation counting unavailable";
  const auto m = ParseModelFile(kPendulum, "pendulum.toml");
  const double y[2] = {0.4, 0.1}, p[4] = {2.0, 0.5, 9.81, 0.3};
  double f[2], jac[4], g[1], dg[2], yp[2];
  const auto all = [&] {
    m->FlowMap(0, y, nullptr, p, f);
    m->FlowJacobian(0, y, nullptr, p, f, jac);
    m->EventFunctions(0, y, nullptr, p, g);
    m->EventGradient(0, 0, y, nullptr, p, g, dg);
    (void)m->EventActive(0, 0, y, nullptr, p);
    m->JumpMap(0, 0, y, nullptr, p, yp, nullptr);
    m->JumpJacobian(0, 0, y, nullptr, p, yp, nullptr, jac);
    m->CompleteSection(y, nullptr, p, yp);
    m->CompleteSectionJacobian(y, nullptr, p, yp, jac);
  };
  all();  // sizes this thread's buffers
  testing::AllocationCounter counter;
  all();
  EXPECT_EQ(counter.count(), 0);
}

// The message of loading `text` (which must fail).
struct BadCase {
  const char* what;
  std::string text;
  const char* expected;  // the start of the message, FILE:LINE: key '...'
  const char* contains;
};

TEST(ModelFileReader, BadFilesGiveOneLineWithFileLineKeyAndFix) {
  const std::string base = kPendulum;
  const std::vector<BadCase> cases = {
      {"empty file", "", "bad.toml:1: key 'model'", "empty"},
      {"comments only", "# nothing\n\n", "bad.toml:1: key 'model'", "empty"},
      {"not TOML", "[model\n", "bad.toml:1: key ''", "not a valid TOML file"},
      {"unknown name", Replace(base, "mass = \"m\"", "mass = \"mm\""), "bad.toml:28: key 'bodies[0].mass'",
       "unknown name 'mm'"},
      {"unknown name in a definition", Replace(base, "s = \"sin(q)\"", "s = \"sin(qq)\""),
       "bad.toml:23: key 'definitions.s'", "unknown name 'qq'"},
      {"cycle of definitions", Replace(base, "s = \"sin(q)\"", "s = \"u\"\nu = \"2*s\""),
       "bad.toml:", "cycle"},
      {"body without mass", Replace(base, "mass = \"m\"\n", ""), "bad.toml:26: key 'bodies[0].mass'",
       "missing"},
      {"contact on a missing point", Replace(base, "name = \"tip\"\npoint = \"bob\"", "name = \"tip\"\npoint = \"toe\""),
       "bad.toml:34: key 'contacts[0].point'", "there is no point 'toe'"},
      {"wrong type", Replace(base, "default = 0.5", "default = \"half\""), "bad.toml:11: key 'parameters[1].default'",
       "must be a number"},
      {"wrong type of a table", "definitions = 3\n" + Replace(base, "[definitions]\ns = \"sin(q)\"", ""),
       "bad.toml:1: key 'definitions'", "must be a table"},
      {"duplicate name", Replace(base, "name = \"c\"", "name = \"l\""), "bad.toml:", "declared twice"},
      {"duplicate body", Replace(base, "[[contacts]]", "[[bodies]]\nname = \"bob\"\nmass = 1\nposition = [\"0\", \"0\"]\n[[contacts]]"),
       "bad.toml:", "declared twice"},
      {"unknown key", Replace(base, "inertia = \"0.01\"", "inertia = \"0.01\"\nmas = 2"),
       "bad.toml:30: key 'bodies[0].mas'", "unknown key"},
      {"dependent names itself", base + "[section]\n[section.dependent]\ndq = \"2*dq\"\n",
       "bad.toml:", "in terms of itself"},
      {"dependent on a dependent", base + "[section]\n[section.dependent]\ndq = \"2*q\"\nq = \"dq\"\n",
       "bad.toml:", "another dependent coordinate"},
      {"no stride end", Replace(base, "ends_stride = true\n", ""), "bad.toml:", "no event ends the stride"},
      {"jump of a non-state", Replace(base, "dq = \"-dq\"", "m = \"1\""), "bad.toml:43: key 'events[0].jump.m'",
       "not a state"},
      {"syntax error", Replace(base, "guard = \"q\"", "guard = \"q +\""), "bad.toml:39: key 'events[0].guard'",
       "column"},
      {"massless coordinate", Replace(Replace(base, "mass = \"m\"", "mass = \"0*m\""), "inertia = \"0.01\"", "inertia = 0"), "bad.toml:",
       "not positive definite"},
      {"mass depends on the state", Replace(base, "mass = \"m\"", "mass = \"m*q\""), "bad.toml:", "parameters only"},
      {"force on a non-coordinate", Replace(base, "q = \"-c*q\"", "dq = \"-c*q\""), "bad.toml:36: key 'forces.dq'",
       "not a coordinate"},
      {"bad direction", Replace(base, "\"falling\"", "\"down\""), "bad.toml:40: key 'events[0].direction'",
       "unknown direction 'down'; use \"rising\", \"falling\" or \"either\""},
      {"default out of bounds", Replace(base, "default = 2.0\nlower = 0", "default = -2.0\nlower = 0"),
       "bad.toml:6: key 'parameters[0].default'", "out of range"},
      {"reserved name", Replace(base, "name = \"c\"", "name = \"pi\""), "bad.toml:16: key 'parameters[3].name'",
       "reserved"},
      {"ratio of an unknown output", base + "[[outputs]]\nname = \"r\"\nratio = [\"swing\", \"nope\"]\n",
       "bad.toml:", "not a summed output"},
      {"held contact on a continuous state", Replace(base, "name = \"tip\"\npoint = \"bob\"", "name = \"tip\"\npoint = \"bob\"\nclosed = \"q > 0\""),
       "bad.toml:35: key 'contacts[0].closed'", "discrete states and parameters only, not on 'q'"},
      {"contact force outside a guard", Replace(base, "q = \"-c*q\"", "q = \"-c*q + tip.force_y\""),
       "bad.toml:36: key 'forces.q'", "unknown name 'tip.force_y'"},
      {"actuator on a non-coordinate", base + "[[actuators]]\nname = \"a\"\ncoordinate = \"dq\"\nforce = \"1\"\n",
       "bad.toml:49: key 'actuators[0].coordinate'", "not a coordinate"},
      {"power without a motor rate",
       Replace(base, "guard = \"q\"", "guard = \"a.power\"") + "[[actuators]]\nname = \"a\"\ncoordinate = \"q\"\nforce = \"1\"\n",
       "bad.toml:", "key 'actuators[0].motor_rate': the actuator's power needs its motor rate"},
      {"excitation without harmonics", base + "[excitation]\nclock = \"t\"\n[[excitation.actuators]]\nname = \"hip\"\n",
       "bad.toml:", "key 'excitation.harmonics': missing"},
      {"more excitation defaults than harmonics",
       base + "[excitation]\nclock = \"t\"\nharmonics = 1\n[[excitation.actuators]]\nname = \"hip\"\nsin = [0.1, 0.2]\n",
       "bad.toml:52: key 'excitation.actuators[0].sin'", "more entries than harmonics"},
      {"complementarity without held contacts", Replace(base, "ends_stride = true\n", "ends_stride = true\ncomplementarity = false\n"),
       "bad.toml:42: key 'events[0].complementarity'", "holds none"},
      {"complementarity not a bool", Replace(base, "ends_stride = true\n", "ends_stride = true\nheld = [\"tip\"]\ncomplementarity = 0\n"),
       "bad.toml:43: key 'events[0].complementarity'", "true or false"},
      {"excitation parameter named twice", Replace(base, "name = \"c\"", "name = \"sinhip_1\"") +
           "[excitation]\nclock = \"t\"\nharmonics = 1\n[[excitation.actuators]]\nname = \"hip\"\n",
       "bad.toml:", "declared twice"},
  };
  for (const BadCase& c : cases) {
    ExpectOneLineError(ErrorOf(c.text), c.expected, c.contains, c.what);
  }
}

TEST(ModelFileReader, MissingFileNamesThePath) {
  try {
    LoadModelFile("/nonexistent/walker.toml");
    FAIL();
  } catch (const InvalidArgument& e) {
    // Not a place in the file (there is none): the path, that it cannot be read, why, the fix.
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/walker.toml: cannot read the model file: "
                                          "it does not exist; give the path of a .toml model file", 0),
              0u) << e.what();
  }
}

// Mutated copies of a valid file: every one loads or fails with one InvalidArgument line
// "bad.toml:LINE: key '...'"; a model that loads evaluates its maps without crashing.
TEST(ModelFileReader, FuzzedFilesLoadOrFailCleanly) {
  const std::string base = kPendulum;
  const std::vector<std::string> fragments{
      "", " ", "\n", "=", "\"", "'", "[", "]", "(", ")", "*", "^", "-", ",", "[[bodies]]\n",
      "[[events]]\n", "[points]\n", "[section]\n", "[section.dependent]\n", "q = \"q\"\n",
      "mass = 0\n", "nan", "inf", "1e999", "-1", "0", "/0", "sqrt(-1)", "if(", "q", "dq", "s",
      "bob.x", "start.q", "true", "[]", "{}", "\xff", "#", "\t", "point = \"bob\"\n",
      "impact = [\"tip\"]\n", "held = [\"tip\"]\n", "complementarity = false\n", "log(0)", "atan2(q)",
      "min(q, dq)"};
  int loaded = 0;
  ASSERT_NO_FATAL_FAILURE(FuzzModelFile(base, fragments, 0, 3000, 20261225u, &loaded));
  EXPECT_GT(loaded, 30);  // some mutations leave the file valid: their maps ran too
}

}  // namespace
}  // namespace hybridgait::modelfile
