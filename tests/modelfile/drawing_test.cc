// The [drawing] sections of the shipped model files against the built-in twins' hand-written
// drawings (models/<name>/<name>_drawing.cc): the same parts at the same places, at several
// states; and every bad drawing section giving one line "FILE:LINE: key 'x': problem; fix".
#include <algorithm>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "bad_files.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/modelfile/model_file.h"

namespace hybridgait {
namespace drawing_test {

using modelfile::ErrorOf;
using modelfile::ExpectOneLineError;

using Vec = Eigen::VectorXd;

std::string FilePath(const std::string& name) {
  return std::string(HYBRIDGAIT_SOURCE_DIR) + "/models/files/" + name + ".toml";
}

Vec V4(double a, double b, double c, double d) {
  Vec v(4);
  v << a, b, c, d;
  return v;
}

// The parts in a canonical order (the files list links, feet, bodies; a built-in may interleave).
std::vector<FigurePart> Sorted(std::vector<FigurePart> parts) {
  std::sort(parts.begin(), parts.end(), [](const FigurePart& a, const FigurePart& b) {
    return std::make_tuple(static_cast<int>(a.kind), a.a.x(), a.a.y(), a.b.x(), a.b.y()) <
           std::make_tuple(static_cast<int>(b.kind), b.a.x(), b.a.y(), b.b.x(), b.b.y());
  });
  return parts;
}

void ExpectSameFigure(const Figure& a, const Figure& b) {
  EXPECT_NEAR(a.slope, b.slope, 1e-15);
  EXPECT_EQ(a.has_stance_foot, b.has_stance_foot);
  EXPECT_LT((a.stance_foot - b.stance_foot).norm(), 1e-12);
  EXPECT_LT((a.focus - b.focus).norm(), 1e-12);
  const auto pa = Sorted(a.parts), pb = Sorted(b.parts);
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t k = 0; k < pa.size(); ++k) {
    EXPECT_EQ(pa[k].kind, pb[k].kind) << k;
    EXPECT_LT((pa[k].a - pb[k].a).norm(), 1e-12) << k;
    EXPECT_LT((pa[k].b - pb[k].b).norm(), 1e-12) << k;
    EXPECT_NEAR(pa[k].size, pb[k].size, 1e-12) << k;
  }
}

void ExpectDrawsAsBuiltin(const std::string& builtin, const std::string& file, const std::vector<Vec>& states) {
  const auto b = BuiltinModels().Create(builtin);
  const auto f = BuiltinModels().Create(FilePath(file));
  const ModelDrawing* db = BuiltinModels().Drawing(builtin);
  const ModelDrawing* df = modelfile::FileModelDrawing(*f);
  ASSERT_NE(db, nullptr);
  ASSERT_NE(df, nullptr) << file << " has no drawing";
  EXPECT_FALSE(static_cast<bool>(df->frame_shift));  // the frame moves by the step_length output
  const Vec z = b->DefaultDiscreteState();
  Vec p = b->DefaultParameters();
  p[0] *= 1.1;  // not just the defaults
  for (const Vec& y : states) ExpectSameFigure(db->draw(y.data(), z.data(), p.data()), df->draw(y.data(), z.data(), p.data()));
}

TEST(ModelFileDrawing, CompassGaitFilesDrawAsTheBuiltin) {
  std::vector<Vec> states;
  states.push_back(V4(-0.2, 0.25, 1.1, -0.4));
  states.push_back(V4(0.3, -0.3, -0.7, 2.0));
  ExpectDrawsAsBuiltin("compass_gait", "compass_gait", states);
  ExpectDrawsAsBuiltin("compass_gait", "compass_gait_tree", states);
}

TEST(ModelFileDrawing, PassiveBipedFileDrawsAsTheBuiltin) {
  std::vector<Vec> states;
  states.push_back(V4(0.2, -0.4, 0.35, 0.6));
  states.push_back(V4(-0.1, 0.3, 0.5, -0.2));
  ExpectDrawsAsBuiltin("passive_biped", "passive_biped", states);
}

// The SLIP runner (no built-in twin): the spring leg from the foot to the mass, in stance from the
// foot on the ground, in flight held at the angle of attack.
TEST(ModelFileDrawing, SlipRunnerDrawsItsLegAtTheAngleOfAttackInFlight) {
  const auto m = BuiltinModels().Create(FilePath("slip_runner"));
  const ModelDrawing* d = modelfile::FileModelDrawing(*m);
  ASSERT_NE(d, nullptr);
  const Vec p = m->DefaultParameters();
  const double L0 = p[m->parameters().IndexOf("L0")], alpha = p[m->parameters().IndexOf("alpha0")] * M_PI / 180;
  Vec y = m->DefaultContinuousState();
  y[m->continuous_states().IndexOf("x")] = 0.3;
  y[m->continuous_states().IndexOf("y")] = 0.9;
  y[m->continuous_states().IndexOf("x_foot")] = 0.5;
  for (const double phase : {0.0, 1.0}) {
    Vec z(1);
    z[0] = phase;
    const Figure f = d->draw(y.data(), z.data(), p.data());
    ASSERT_EQ(f.parts.size(), 3u);
    EXPECT_EQ(f.parts[0].kind, FigurePartKind::kFoot);
    EXPECT_EQ(f.parts[1].kind, FigurePartKind::kBody);
    EXPECT_EQ(f.parts[2].kind, FigurePartKind::kSpring);
    const Eigen::Vector2d mass(0.3, 0.9);
    const Eigen::Vector2d foot = phase == 1 ? Eigen::Vector2d(0.5, 0) : Eigen::Vector2d(0.3 + L0 * std::cos(alpha), 0.9 - L0 * std::sin(alpha));
    EXPECT_LT((f.parts[2].a - foot).norm(), 1e-14);
    EXPECT_LT((f.parts[2].b - mass).norm(), 1e-14);
    EXPECT_LT((f.focus - mass).norm(), 1e-14);
    EXPECT_FALSE(f.has_stance_foot);
  }
}

TEST(ModelFileDrawing, ModelsWithoutADrawingSectionHaveNone) {
  const auto builtin = BuiltinModels().Create("compass_gait");
  EXPECT_EQ(modelfile::FileModelDrawing(*builtin), nullptr);
}

TEST(ModelFileDrawing, BadDrawingSectionsGiveOneLineWithFileLineKeyAndFix) {
  // A pendulum on a joint: the drawing may name points, contacts, bodies and links.
  const std::string base = R"TOML([model]
gravity = ["0", "-9.81"]
[[coordinates]]
name = "q"
default = 0.3
[[joints]]
name = "rod"
parent = "ground"
type = "revolute"
coordinate = "q"
[points]
bob = { link = "rod", at = ["0", "-1"] }
pivot = { link = "rod" }
[[bodies]]
name = "bob"
mass = 1
point = "bob"
[[springs]]
name = "tether"
from = "bob"
to = "pivot"
stiffness = 0
rest_length = 1
[[events]]
name = "vertical"
guard = "q"
ends_stride = true
)TOML";
  EXPECT_EQ(ErrorOf(base + "[drawing]\nlinks = [[\"rod\", \"bob\"]]\nsprings = [\"tether\", [\"rod\", \"bob\"]]\nbodies = [\"bob\"]\n"), "(loaded)");
  struct Case {
    std::string drawing, expected, contains;
  };
  const std::vector<Case> cases = {
      {"links = [[\"rod\", \"knee\"]]\n", "bad.toml:29: key 'drawing.links[0][1]'", "there is nothing named 'knee' to draw; known points, contacts, bodies and links: bob, pivot, rod"},
      {"links = [\"rod\"]\n", "bad.toml:29: key 'drawing.links[0]'", "must be an array"},
      {"links = \"rod\"\n", "bad.toml:29: key 'drawing.links'", "must be an array"},
      {"springs = [\"rope\"]\n", "bad.toml:29: key 'drawing.springs[0]'", "there is no spring 'rope'"},
      {"bodies = [{ size = 1 }]\n", "bad.toml:29: key 'drawing.bodies[0].name'", "missing"},
      {"bodies = [{ name = \"bob\", colour = 1 }]\n", "bad.toml:29: key 'drawing.bodies[0].colour'", "unknown key"},
      {"feet = [\"toe\"]\n", "bad.toml:29: key 'drawing.feet[0]'", "nothing named 'toe'"},
      {"focus = \"bob\"\n", "bad.toml:28: key 'drawing'", "draws nothing"},
      {"links = [[\"rod\", \"bob\"]]\nslope = \"slop\"\n", "bad.toml:30: key 'drawing.slope'", "unknown name 'slop'"},
      {"links = [[\"rod\", \"bob\"]]\nstand = \"floor\"\n", "bad.toml:30: key 'drawing.stand'", "nothing named 'floor'"},
      {"links = [[\"rod\", \"bob\"]]\nlinkz = []\n", "bad.toml:30: key 'drawing.linkz'", "unknown key"},
  };
  for (const Case& c : cases) {
    ExpectOneLineError(ErrorOf(base + "[drawing]\n" + c.drawing), c.expected, c.contains, c.drawing);
  }
  const std::string not_table = ErrorOf("drawing = 1\n" + base);
  EXPECT_EQ(not_table.rfind("bad.toml:1: key 'drawing'", 0), 0u) << not_table;
}

}  // namespace drawing_test
}  // namespace hybridgait
