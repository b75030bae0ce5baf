// [[conditions]] of model files: the passive biped's rFoot <= l_0, refused where the built-in
// refuses it and accepted where the built-in accepts it; and bad conditions as one-line errors.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "bad_files.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/modelfile/model_file.h"

namespace hybridgait {
namespace {

using modelfile::ErrorOf;
using modelfile::ExpectOneLineError;

std::string CheckMessage(const HybridModel& m, const Eigen::VectorXd& p) {
  try {
    m.CheckParameters(p.data());
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ModelFileConditions, PassiveBipedFootWithinLegAsTheBuiltin) {
  const auto builtin = BuiltinModels().Create("passive_biped");
  const auto file = BuiltinModels().Create(std::string(HYBRIDGAIT_SOURCE_DIR) + "/models/files/passive_biped.toml");
  const int r = builtin->parameters().IndexOf("rFoot"), l = builtin->parameters().IndexOf("l_0");
  for (const auto& [rfoot, l0] : std::vector<std::pair<double, double>>{{0.5, 1}, {1, 1}, {1.2, 1}, {0.9, 0.8}, {0.7, 0.8}}) {
    Eigen::VectorXd p = builtin->DefaultParameters();
    p[r] = rfoot;
    p[l] = l0;
    const std::string a = CheckMessage(*builtin, p), b = CheckMessage(*file, p);
    EXPECT_EQ(a == "(accepted)", b == "(accepted)") << rfoot << " " << l0 << ": " << a << " | " << b;
    if (b != "(accepted)") {
      EXPECT_NE(b.find("condition 'foot_within_leg' (rFoot <= l_0)"), std::string::npos) << b;
      std::ostringstream values;
      values << " at l_0 = " << l0 << ", rFoot = " << rfoot << ";";
      EXPECT_NE(b.find(values.str()), std::string::npos) << b;
      EXPECT_NE(b.find("; use 0 <= rFoot <= l_0"), std::string::npos) << b;
    }
  }
  // The layout's own bounds come first.
  Eigen::VectorXd p = file->DefaultParameters();
  p[r] = -1;
  EXPECT_NE(CheckMessage(*file, p).find("out of range"), std::string::npos) << CheckMessage(*file, p);
}

TEST(ModelFileConditions, BadConditionsGiveOneLineWithFileLineKeyAndFix) {
  const std::string base = R"TOML([model]
gravity = ["0", "-g"]
[[parameters]]
name = "g"
default = 9.81
[[parameters]]
name = "l"
default = 1.0
[[coordinates]]
name = "q"
[points]
bob = ["l*sin(q)", "-l*cos(q)"]
[[bodies]]
name = "bob"
mass = 1
point = "bob"
[[events]]
name = "vertical"
guard = "q"
ends_stride = true
)TOML";
  EXPECT_EQ(ErrorOf(base + "[[conditions]]\nname = \"short\"\nholds = \"l < g\"\n"), "(loaded)");
  struct Case {
    std::string text, expected, contains;
  };
  const std::vector<Case> cases = {
      {"[[conditions]]\nname = \"c\"\nholds = \"l < q\"\n", "bad.toml:23: key 'conditions[0].holds'", "depends on the state 'q'"},
      {"[[conditions]]\nname = \"c\"\nholds = \"l < x\"\n", "bad.toml:23: key 'conditions[0].holds'", "unknown name 'x'"},
      {"[[conditions]]\nname = \"c\"\n", "bad.toml:21: key 'conditions[0].holds'", "missing"},
      {"[[conditions]]\nholds = \"l < g\"\n", "bad.toml:21: key 'conditions[0].name'", "missing"},
      {"[[conditions]]\nname = \"c\"\nholds = \"l > g\"\nfix = \"make l longer than g\"\n", "bad.toml:21: key 'conditions'",
       "the default parameters break a condition: the parameters of model bad break its condition 'c' (l > g) at g = 9.81, l = 1; make l longer than g"},
      {"[[conditions]]\nname = \"c\"\nholds = \"l < g\"\n[[conditions]]\nname = \"c\"\nholds = \"l < 2*g\"\n", "bad.toml:25: key 'conditions[1].name'", "declared twice"},
      {"[[conditions]]\nname = \"c\"\nholds = \"l < g\"\nwhen = 1\n", "bad.toml:24: key 'conditions[0].when'", "unknown key"},
  };
  for (const Case& c : cases) {
    ExpectOneLineError(ErrorOf(base + c.text), c.expected, c.contains, c.text);
  }
}

}  // namespace
}  // namespace hybridgait
