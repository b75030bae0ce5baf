// Joint trees in model files: a hopper on a planar floating base (a trunk, a leg on a revolute
// hip, a foot on a prismatic slide along the leg) written with [[joints]] against the same hopper
// written with position expressions (the flow, its Jacobian and the energy agree to rounding); every
// bad tree giving one line "FILE:LINE: key 'x': problem; fix"; then seeded fuzzing of the tree file.
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"
#include "bad_files.h"
#include "fuzz_files.h"
#include "hybridgait/modelfile/model_file.h"

namespace hybridgait::modelfile {
namespace tree_test {

// What both hoppers share: parameters, coordinates, the leg spring, the event.
constexpr const char* kCommon = R"TOML([model]
name = "hopper"
gravity = ["0", "-g"]
[[parameters]]
name = "g"
default = 9.81
[[parameters]]
name = "k"
default = 400.0
[[parameters]]
name = "hip"
default = 0.3
[[coordinates]]
name = "x"
rate_default = 0.7
[[coordinates]]
name = "y"
default = 1.2
[[coordinates]]
name = "phi"
default = 0.1
rate_default = -0.4
[[coordinates]]
name = "alpha"
default = -0.2
rate_default = 1.3
[[coordinates]]
name = "s"
default = 0.5
rate_default = 0.2
[forces]
s = "-k*(s - 0.5)"
[[events]]
name = "apex"
guard = "dy"
direction = "falling"
ends_stride = true
)TOML";

constexpr const char* kTree = R"TOML([[joints]]
name = "trunk"
parent = "ground"
type = "floating"
coordinates = ["x", "y", "phi"]
[[joints]]
name = "leg"
parent = "trunk"
type = "revolute"
coordinate = "alpha"
at = ["0", "-hip"]
[[joints]]
name = "foot"
parent = "leg"
type = "prismatic"
coordinate = "s"
axis = "-pi/2"
[points]
toe = { link = "foot" }
[[bodies]]
name = "trunk"
mass = 8
inertia = 0.4
link = "trunk"
at = ["0.05", "0"]
[[bodies]]
name = "leg"
mass = 2
inertia = 0.05
link = "leg"
at = ["0", "-0.2"]
[[bodies]]
name = "foot"
mass = 0.5
inertia = 0.002
link = "foot"
[[contacts]]
name = "toe"
point = "toe"
)TOML";

constexpr const char* kExpressions = R"TOML([definitions]
th = "phi + alpha"
[points]
hip_joint = ["x + hip*sin(phi)", "y - hip*cos(phi)"]
toe = ["hip_joint.x + s*sin(th)", "hip_joint.y - s*cos(th)"]
[[bodies]]
name = "trunk"
mass = 8
inertia = 0.4
position = ["x + 0.05*cos(phi)", "y + 0.05*sin(phi)"]
angle = "phi"
[[bodies]]
name = "leg"
mass = 2
inertia = 0.05
position = ["hip_joint.x + 0.2*sin(th)", "hip_joint.y - 0.2*cos(th)"]
angle = "th"
[[bodies]]
name = "foot"
mass = 0.5
inertia = 0.002
point = "toe"
angle = "th"
[[contacts]]
name = "toe"
point = "toe"
)TOML";

std::string TreeFile() { return std::string(kCommon) + kTree; }

TEST(ModelFileTree, FloatingBaseRevoluteAndPrismaticMatchExpressions) {
  const auto tree = ParseModelFile(TreeFile(), "tree.toml");
  const auto expr = ParseModelFile(std::string(kCommon) + kExpressions, "expr.toml");
  ASSERT_EQ(tree->ny(), 10);
  const Eigen::VectorXd p = tree->DefaultParameters();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int n = 0; n < 5; ++n) {
    Eigen::VectorXd y(10);
    for (int i = 0; i < 10; ++i) y[i] = u(rng);
    y[4] = 0.3 + 0.2 * u(rng);  // the slide s
    Eigen::VectorXd fa(10), fb(10), ja(100), jb(100);
    tree->FlowJacobian(0, y.data(), nullptr, p.data(), fa.data(), ja.data());
    expr->FlowJacobian(0, y.data(), nullptr, p.data(), fb.data(), jb.data());
    EXPECT_LT((fa - fb).cwiseAbs().maxCoeff(), 1e-12 * (1 + fb.cwiseAbs().maxCoeff())) << fa.transpose() << "\n" << fb.transpose();
    EXPECT_LT((ja - jb).cwiseAbs().maxCoeff(), 1e-11 * (1 + jb.cwiseAbs().maxCoeff()));
    const auto ea = tree->MechanicalEnergy(y.data(), nullptr, p.data());
    const auto eb = expr->MechanicalEnergy(y.data(), nullptr, p.data());
    ASSERT_TRUE(ea && eb);
    EXPECT_NEAR(*ea, *eb, 1e-12 * (1 + std::abs(*eb)));
  }
  // A closed form: with the legs straight down and at rest, the trunk only falls (x and phi have
  // no acceleration) and the slide's spring at rest length exerts nothing.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(10), f(10);
  y[1] = 1.0;
  y[4] = 0.5;
  tree->FlowMap(0, y.data(), nullptr, p.data(), f.data());
  EXPECT_NEAR(f[5], 0, 1e-14);
  EXPECT_NEAR(f[6], -9.81, 1e-12);
  EXPECT_NEAR(f[7], 0, 1e-14);
}

TEST(ModelFileTree, LinkFramesAreNamesInExpressions) {
  const std::string text = TreeFile() + "[[outputs]]\nname = \"foot_angle\"\nvalue = \"foot.angle + 0*foot.x + 0*leg.y\"\n";
  const auto m = ParseModelFile(text, "tree.toml");
  EXPECT_EQ(m->num_outputs(), 2);
}

struct BadCase {
  const char* what;
  std::string text;
  std::string expected;  // the start of the message, FILE:LINE: key '...'
  const char* contains;
};

// The line of the first occurrence of `pattern` in the tree file.
int LineOf(const std::string& pattern) {
  const std::string text = TreeFile();
  const size_t at = text.find(pattern);
  if (at == std::string::npos) return -1;
  int line = 1;
  for (size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

std::string At(const std::string& pattern, const std::string& key) {
  return "bad.toml:" + std::to_string(LineOf(pattern)) + ": key '" + key + "'";
}

TEST(ModelFileTree, BadTreesGiveOneLineWithFileLineKeyAndFix) {
  const std::string base = TreeFile();
  const std::vector<BadCase> cases = {
      {"cycle", Replace(Replace(base, "parent = \"ground\"", "parent = \"foot\""), "type = \"floating\"\ncoordinates = [\"x\", \"y\", \"phi\"]",
                         "type = \"revolute\"\ncoordinate = \"phi\""),
       "bad.toml:", "cycle (trunk -> foot -> leg -> trunk)"},
      {"a link its own parent", Replace(base, "parent = \"leg\"", "parent = \"foot\""), At("parent = \"leg\"", "joints[2].parent"),
       "cycle (foot -> foot)"},
      {"orphan body", Replace(base, "link = \"leg\"\nat", "link = \"thigh\"\nat"), At("link = \"leg\"\nat", "bodies[1].link"),
       "there is no link 'thigh' in the joint tree"},
      {"orphan point", Replace(base, "toe = { link = \"foot\" }", "toe = { link = \"shin\" }"), At("toe = {", "points.toe.link"),
       "hangs from nothing"},
      {"missing parent", Replace(base, "parent = \"trunk\"", "parent = \"torso\""), At("parent = \"trunk\"", "joints[1].parent"),
       "there is no link 'torso'; known links: ground, trunk, leg, foot"},
      {"no parent", Replace(base, "parent = \"trunk\"\n", ""), "bad.toml:", "joints[1].parent"},
      {"missing coordinate", Replace(base, "coordinate = \"alpha\"", "coordinate = \"beta\""), At("coordinate = \"alpha\"", "joints[1].coordinate"),
       "there is no coordinate 'beta'; known coordinates: x, y, phi, alpha, s"},
      {"a coordinate driving two joints", Replace(base, "coordinate = \"s\"", "coordinate = \"alpha\""),
       At("coordinate = \"s\"", "joints[2].coordinate"), "already drives joint 'leg'"},
      {"unknown joint type", Replace(base, "\"prismatic\"", "\"slider\""), At("\"prismatic\"", "joints[2].type"), "unknown joint type 'slider'"},
      {"floating base with two coordinates", Replace(base, "[\"x\", \"y\", \"phi\"]", "[\"x\", \"y\"]"),
       At("coordinates = [\"x\"", "joints[0].coordinates"), "three coordinates"},
      {"floating base off the ground", Replace(Replace(base, "type = \"revolute\"\ncoordinate = \"alpha\"", "type = \"floating\"\ncoordinates = [\"alpha\", \"s\", \"phi\"]"), "type = \"floating\"\ncoordinates = [\"x\", \"y\", \"phi\"]", "type = \"revolute\"\ncoordinate = \"x\""),
       "bad.toml:", "hangs from the ground"},
      {"sign not 1 or -1", Replace(base, "coordinate = \"alpha\"", "coordinate = \"alpha\"\nsign = 2"), "bad.toml:", "must be 1 or -1"},
      {"axis on a revolute joint", Replace(base, "coordinate = \"alpha\"", "coordinate = \"alpha\"\naxis = 0"), "bad.toml:", "prismatic joints only"},
      {"a linked body with its own angle", Replace(base, "link = \"foot\"\n", "link = \"foot\"\nangle = \"s\"\n"), "bad.toml:", "turns with it"},
      {"at without a link", Replace(base, "name = \"toe\"\npoint = \"toe\"", "name = \"toe\"\npoint = \"toe\"\nat = [\"0\", \"1\"]"), "bad.toml:",
       "give link = \"NAME\" too"},
      {"link and position", Replace(base, "link = \"foot\"\n", "link = \"foot\"\nposition = [\"0\", \"0\"]\n"), "bad.toml:", "exactly one of"},
      {"ground as a link name", Replace(base, "name = \"foot\"", "name = \"ground\""), At("name = \"foot\"", "joints[2].name"), "fixed world frame"},
      {"a link named twice", Replace(base, "name = \"foot\"", "name = \"leg\""), At("name = \"foot\"", "joints[2].name"), "moved by two joints"},
      {"a link named as a coordinate", Replace(base, "name = \"foot\"", "name = \"s\""), At("name = \"foot\"", "joints[2].name"), "declared twice"},
      {"a frame depending on itself", Replace(base, "axis = \"-pi/2\"", "axis = \"foot.angle\""), "bad.toml:", "depends on itself"},
      {"unknown key in a joint", Replace(base, "axis = \"-pi/2\"", "axes = \"-pi/2\""), At("axis = ", "joints[2].axes"), "unknown key"},
      {"unknown name in a joint", Replace(base, "at = [\"0\", \"-hip\"]", "at = [\"0\", \"-hips\"]"), At("at = [\"0\", \"-hip\"]", "joints[1].at[1]"),
       "unknown name 'hips'"},
  };
  for (const BadCase& c : cases) {
    ExpectOneLineError(ErrorOf(c.text), c.expected, c.contains, c.what);
  }
}

// Mutated copies of the tree file: every one loads or fails with one InvalidArgument line
// "bad.toml:LINE: key '...'"; a model that loads evaluates its maps without crashing.
TEST(ModelFileTree, FuzzedTreesLoadOrFailCleanly) {
  const std::string base = TreeFile();
  const std::vector<std::string> fragments{
      "", " ", "\n", "=", "\"", "[", "]", "{", "}", ",", "-", "[[joints]]\n", "parent = \"foot\"\n",
      "parent = \"ground\"\n", "parent = \"nowhere\"\n", "type = \"floating\"\n", "type = \"prismatic\"\n",
      "type = \"revolute\"\n", "coordinate = \"phi\"\n", "coordinates = [\"x\", \"y\", \"s\"]\n", "link = \"leg\"\n",
      "link = \"trunk\"\n", "at = [\"0\", \"1\"]\n", "sign = -1\n", "sign = 0\n", "measured = \"absolute\"\n",
      "axis = \"foot.angle\"\n", "leg.angle", "trunk.x", "foot", "ground", "toe", "0", "1e999", "nan"};
  int loaded = 0;
  ASSERT_NO_FATAL_FAILURE(
      FuzzModelFile(base, fragments, std::string(kCommon).size(), 1500, 20261226u, &loaded));
  EXPECT_GT(loaded, 30);
}

}  // namespace tree_test
}  // namespace hybridgait::modelfile
