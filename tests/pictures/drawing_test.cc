// The models' pictures and the animation scene built from them: the stance foot stands on the
// ground during stance, the new stance foot is where the old swing foot struck (the drawing frame's
// shift at an event is right), and frames are the simulator's samples at t = k / fps.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "builtin_models.h"
#include "drawings.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/pictures/animation.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {
namespace {

struct Walk {
  std::unique_ptr<HybridModel> model;
  Eigen::VectorXd p;
  SimulationResult r;
};

Walk Simulate(const std::string& name, int strides, double interval) {
  Walk w;
  w.model = BuiltinModels().Create(name);
  w.p = w.model->DefaultParameters();
  SimulatorOptions o;
  o.output_interval = interval;
  Simulator sim(*w.model, o);
  w.r = sim.Simulate(w.model->DefaultContinuousState(), w.model->DefaultDiscreteState(), w.p,
                     strides);
  return w;
}

TEST(Drawings, EveryBuiltinModelHasOne) {
  const std::vector<std::string> names = DrawnModels();
  const std::set<std::string> drawn(names.begin(), names.end());
  for (const std::string& name : BuiltinModels().Names()) {
    EXPECT_TRUE(drawn.count(name)) << name;
    ASSERT_NE(FindDrawing(name), nullptr) << name;
    EXPECT_NE(FindDrawing(name)->draw, nullptr) << name;
  }
  EXPECT_EQ(FindDrawing("no_such_model"), nullptr);
}

// The quadruped: a foot in stance is drawn where its contact point is, on the ground; the figure
// has the body, both legs with actuator and spring, and both feet.
TEST(Drawings, QuadrupedStanceFootOnTheGround) {
  const Walk w = Simulate("bounding_quadruped", 1, 0.01);
  ASSERT_TRUE(w.r.ok()) << w.r.message;
  const ModelDrawing& d = *FindDrawing("bounding_quadruped");
  int stance = 0;
  for (int i = 0; i < w.r.samples.size(); ++i) {
    const Eigen::VectorXd y = w.r.samples.y(i), z = w.r.samples.z(i);
    const Figure f = d.draw(y.data(), z.data(), w.p.data());
    EXPECT_EQ(f.parts.size(), 9u);
    if (!f.has_stance_foot) continue;
    ++stance;
    EXPECT_NEAR(f.stance_foot.y(), 0.0, 1e-8) << "t = " << w.r.samples.t(i);
  }
  EXPECT_GT(stance, 50);
}

class WalkerDrawing : public ::testing::TestWithParam<const char*> {};

// Every sample of three strides: the stance foot's contact point lies on the ground (y = 0) and a
// drawn foot touches it there (a point foot at it, a round foot's rim through it).
TEST_P(WalkerDrawing, StanceFootOnTheGround) {
  const Walk w = Simulate(GetParam(), 3, 0.01);
  ASSERT_TRUE(w.r.ok()) << w.r.message;
  const ModelDrawing& d = *FindDrawing(GetParam());
  ASSERT_GT(w.r.samples.size(), 100);
  for (int i = 0; i < w.r.samples.size(); ++i) {
    const Eigen::VectorXd y = w.r.samples.y(i), z = w.r.samples.z(i);
    const Figure f = d.draw(y.data(), z.data(), w.p.data());
    ASSERT_TRUE(f.has_stance_foot);
    EXPECT_NEAR(f.stance_foot.y(), 0.0, 1e-12) << "t = " << w.r.samples.t(i);
    double gap = 1e300;
    for (const FigurePart& part : f.parts) {
      if (part.kind != FigurePartKind::kFoot) continue;
      gap = std::min(gap, std::fabs((part.a - f.stance_foot).norm() - part.size));
    }
    EXPECT_LT(gap, 1e-9) << "no foot touches the stance point at t = " << w.r.samples.t(i);
    EXPECT_DOUBLE_EQ(f.slope, w.p[w.model->parameters().IndexOf("slope")]);
  }
}

// At each stride-ending event, the new stance foot (after the jump, in the shifted frame) is where
// a foot of the figure just before the jump touched the ground: the figure does not jump.
TEST_P(WalkerDrawing, NewStanceFootIsWhereTheSwingFootStruck) {
  const Walk w = Simulate(GetParam(), 3, 0);
  ASSERT_TRUE(w.r.ok()) << w.r.message;
  const ModelDrawing& d = *FindDrawing(GetParam());
  ASSERT_EQ(d.frame_shift, nullptr);
  // The stride's start: the initial state, then the state after the previous stride end.
  Eigen::VectorXd y0 = w.model->DefaultContinuousState(), z0 = w.model->DefaultDiscreteState();
  double t0 = 0;
  int strides = 0;
  for (int k = 0; k < w.r.events.size(); ++k) {
    if (!w.r.events[k].ends_stride) continue;  // e.g. the actuated biped's power_hip
    ++strides;
    const Eigen::VectorXd ym = w.r.events.y_minus(k), zm = w.r.events.z_minus(k);
    const Eigen::VectorXd yp = w.r.events.y_plus(k), zp = w.r.events.z_plus(k);
    const StrideEnds ends{y0.data(), z0.data(), ym.data(), zm.data(), yp.data(), zp.data(),
                          w.p.data(), w.r.events[k].time - t0};
    y0 = yp;
    z0 = zp;
    t0 = w.r.events[k].time;
    std::vector<double> out(static_cast<size_t>(w.model->num_outputs()));
    w.model->StrideOutputs(ends, out.data());
    const double shift = out[static_cast<size_t>(w.model->OutputIndex("step_length"))];
    const Figure before = d.draw(ym.data(), zm.data(), w.p.data());
    const Figure after = d.draw(yp.data(), zp.data(), w.p.data());
    const Eigen::Vector2d struck = after.stance_foot + Eigen::Vector2d(shift, 0);
    double gap = 1e300;
    for (const FigurePart& part : before.parts) {
      if (part.kind != FigurePartKind::kFoot) continue;
      // The lowest point of the foot, in the frame before the jump.
      gap = std::min(gap, (part.a - Eigen::Vector2d(0, part.size) - struck).norm());
    }
    EXPECT_LT(gap, 1e-8) << "event " << k;
    // And the figure's focus (hip) is continuous through the jump.
    EXPECT_LT((before.focus - (after.focus + Eigen::Vector2d(shift, 0))).norm(), 1e-8);
  }
  EXPECT_EQ(strides, 3);
}

INSTANTIATE_TEST_SUITE_P(Walkers, WalkerDrawing,
                         ::testing::Values("simplest_walker", "rimless_wheel", "passive_biped",
                                           "actuated_biped", "compass_gait"));

TEST(Scene, FramesAreTheDenseOutputAtTheFrameTimes) {
  const double fps = 40;
  Walk w = Simulate("compass_gait", 2, 1.0 / fps);
  ASSERT_TRUE(w.r.ok());
  AnimationOptions view;
  view.fps = fps;
  const Scene scene = BuildScene(*w.model, *FindDrawing("compass_gait"), w.p, w.r, view);
  ASSERT_EQ(static_cast<long>(scene.frames.size()),
            static_cast<long>(std::floor(w.r.t_final * fps + 1e-9)) + 1);
  EXPECT_EQ(scene.strides, 2);
  EXPECT_NEAR(scene.stride_time, w.r.t_final / 2, 1e-12);
  int flashes = 0;
  for (size_t k = 0; k < scene.frames.size(); ++k) {
    const SceneFrame& f = scene.frames[k];
    EXPECT_NEAR(f.t, k / fps, 1e-12);
    flashes += f.flash;
    // The drawn stance foot lies on the drawn ground line.
    ASSERT_TRUE(f.has_stance_foot);
    const Eigen::Vector2d a(f.ground[0], f.ground[1]), b(f.ground[2], f.ground[3]),
        q(f.stance_foot[0], f.stance_foot[1]);
    const Eigen::Vector2d u = (b - a).normalized();
    EXPECT_LT(std::fabs(u.x() * (q - a).y() - u.y() * (q - a).x()), 1e-6) << "frame " << k;
  }
  EXPECT_GT(flashes, 0);
  EXPECT_EQ(scene.frames.front().stride, 0);
  // The last frame comes before the final touchdown (t_final is not a frame time).
  EXPECT_LT(scene.frames.back().t, w.r.t_final);
  EXPECT_EQ(scene.frames.back().stride, 1);
}

// A figure with every kind of part (a future model's springs and actuators): each becomes its shape.
Figure EveryPart(const double* y, const double*, const double*) {
  Figure f;
  const Eigen::Vector2d hip(0, 1 + 0.1 * y[0]);
  f.Add(FigurePartKind::kLink, Eigen::Vector2d(0, 0), hip);
  f.Add(FigurePartKind::kBody, hip, hip + Eigen::Vector2d(0.5, 0), 0.05);
  f.Add(FigurePartKind::kFoot, Eigen::Vector2d(0, 0.1), Eigen::Vector2d(0, 0), 0.1);
  f.Add(FigurePartKind::kSpring, Eigen::Vector2d(0.5, 0), hip + Eigen::Vector2d(0.5, 0), 0.05);
  f.Add(FigurePartKind::kActuator, Eigen::Vector2d(-0.5, 0), hip - Eigen::Vector2d(0.5, 0), 0.05);
  f.Stand(Eigen::Vector2d(0, 0), hip);
  return f;
}

TEST(Scene, DrawsEveryKindOfPart) {
  Walk w = Simulate("bouncing_ball", 1, 0.1);
  const ModelDrawing drawing{&EveryPart, nullptr};
  const Scene scene = BuildScene(*w.model, drawing, w.p, w.r, AnimationOptions{});
  const SceneFrame& f = scene.frames.front();
  int zigzags = 0, boxes = 0, arcs = 0, bars = 0;
  for (const SceneShape& s : f.shapes) {
    zigzags += s.kind == SceneShape::kPolyline && s.xy.size() == 2 * 17;
    boxes += s.kind == SceneShape::kPolygon && s.xy.size() == 8 && std::string(s.fill) != "#d9d9d9";
    arcs += s.kind == SceneShape::kPolyline && s.xy.size() == 2 * 19;
    bars += s.kind == SceneShape::kPolyline && s.xy.size() == 4 && s.width > 5;
  }
  EXPECT_EQ(zigzags, 1);
  EXPECT_EQ(boxes, 1);
  EXPECT_EQ(arcs, 1);
  EXPECT_EQ(bars, 1);
  std::vector<std::uint8_t> rgb;
  RasterizeFrame(scene, 0, &rgb);  // every shape rasterizes
  EXPECT_EQ(rgb.size(), static_cast<size_t>(scene.width) * scene.height * 3);
}

TEST(Scene, RejectsASimulationWithoutSamples) {
  Walk w = Simulate("compass_gait", 1, 0);
  EXPECT_THROW(BuildScene(*w.model, *FindDrawing("compass_gait"), w.p, w.r, AnimationOptions{}),
               InvalidArgument);
}

TEST(Scene, SvgHasOneTimedGroupPerFrame) {
  const double fps = 20;
  Walk w = Simulate("simplest_walker", 1, 1.0 / fps);
  AnimationOptions view;
  view.fps = fps;
  const Scene scene = BuildScene(*w.model, *FindDrawing("simplest_walker"), w.p, w.r, view);
  const std::string svg = SceneToSvg(scene);
  size_t groups = 0, animates = 0;
  for (size_t i = 0; (i = svg.find("<g class=\"frame\"", i)) != std::string::npos; ++i) ++groups;
  for (size_t i = 0; (i = svg.find("<animate ", i)) != std::string::npos; ++i) ++animates;
  EXPECT_EQ(groups, scene.frames.size());
  EXPECT_EQ(animates, scene.frames.size());
  EXPECT_NE(svg.find("data-frames=\"" + std::to_string(scene.frames.size()) + "\""),
            std::string::npos);
  EXPECT_EQ(svg.find("<script"), std::string::npos);  // SMIL only
}

TEST(Scene, RasterFramesDifferOverTimeAndShowTheFigure) {
  const double fps = 10;
  Walk w = Simulate("passive_biped", 1, 1.0 / fps);
  AnimationOptions view;
  view.fps = fps;
  view.width = 160;
  view.height = 90;
  const Scene scene = BuildScene(*w.model, *FindDrawing("passive_biped"), w.p, w.r, view);
  std::vector<std::uint8_t> a, b;
  RasterizeFrame(scene, 0, &a);
  RasterizeFrame(scene, static_cast<int>(scene.frames.size() / 2), &b);
  ASSERT_EQ(a.size(), 160u * 90u * 3u);
  long dark = 0, differ = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    dark += a[i] < 100;
    differ += a[i] != b[i];
  }
  EXPECT_GT(dark, 200);
  EXPECT_GT(differ, 200);
}

}  // namespace
}  // namespace hybridgait
