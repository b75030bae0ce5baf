// BuildScene: a model's figures at the frame times of a simulation, in screen pixels.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hybridgait/core/errors.h"
#include "hybridgait/pictures/animation.h"

namespace hybridgait {
namespace {

constexpr const char* kInk = "#222";
constexpr const char* kGroundFill = "#d9d9d9";
constexpr const char* kFlash = "#c00";

// The display frame: the drawing frame (x along the ground) turned so that the ground descends to
// the right by `slope`, y up.
Eigen::Vector2d Display(const Eigen::Vector2d& v, double slope) {
  const double c = std::cos(slope), s = std::sin(slope);
  return Eigen::Vector2d(c * v.x() + s * v.y(), -s * v.x() + c * v.y());
}

struct Camera {
  double slope = 0;
  double scale = 100;           // px per model length
  Eigen::Vector2d centre;       // display point at the screen's anchor
  double anchor_x = 0, anchor_y = 0;  // px
  Eigen::Vector2d operator()(const Eigen::Vector2d& drawing_point) const {
    const Eigen::Vector2d d = Display(drawing_point, slope) - centre;
    return Eigen::Vector2d(anchor_x + scale * d.x(), anchor_y - scale * d.y());
  }
};

SceneShape Polyline(std::vector<double> xy, double width, const char* stroke) {
  SceneShape s;
  s.kind = SceneShape::kPolyline;
  s.xy = std::move(xy);
  s.width = width;
  s.stroke = stroke;
  return s;
}

SceneShape Circle(const Eigen::Vector2d& c, double r, double width, const char* stroke,
                  const char* fill) {
  SceneShape s;
  s.kind = SceneShape::kCircle;
  s.xy = {c.x(), c.y()};
  s.radius = r;
  s.width = width;
  s.stroke = stroke;
  s.fill = fill;
  return s;
}

// d turned by a quarter, of unit length (zero for d = 0).
Eigen::Vector2d UnitNormal(const Eigen::Vector2d& d) {
  return d.norm() > 0 ? Eigen::Vector2d(-d.y(), d.x()) / d.norm() : Eigen::Vector2d(0, 0);
}

// The screen shapes of one part; `cam` maps drawing-frame points to pixels.
void AddPart(const FigurePart& part, const Camera& cam, const Eigen::Vector2d& offset,
             std::vector<SceneShape>* out) {
  const Eigen::Vector2d a = cam(part.a + offset), b = cam(part.b + offset);
  const double size = part.size * cam.scale;
  // Springs and actuators: along d, half-width w across it (at least 4 px, to stay visible).
  const Eigen::Vector2d d = b - a, n = UnitNormal(d);
  const double w = std::max(size, 4.0);
  switch (part.kind) {
    case FigurePartKind::kLink:
      out->push_back(Polyline({a.x(), a.y(), b.x(), b.y()}, 3, kInk));
      break;
    case FigurePartKind::kBody:
      if ((a - b).norm() < 1e-9) {
        out->push_back(Circle(a, std::max(size, 3.0), 1.5, kInk, "#555"));
      } else {
        out->push_back(Polyline({a.x(), a.y(), b.x(), b.y()}, std::max(2 * size, 4.0), "#555"));
      }
      break;
    case FigurePartKind::kFoot:
      if (size < 1.0) {
        out->push_back(Circle(a, 3.5, 1.5, kInk, kInk));
      } else {
        // A rolling foot with its sole point b: the sole arc either side of b, and spokes from
        // the centre to its ends (the foot's outline); without b, the whole disc.
        const Eigen::Vector2d r = b - a;
        if (r.norm() < 1e-9) {
          out->push_back(Circle(a, size, 2, kInk, "none"));
          break;
        }
        const double base = std::atan2(r.y(), r.x()), half = 0.7;
        std::vector<double> xy{a.x(), a.y()};
        constexpr int kArc = 16;
        for (int k = 0; k <= kArc; ++k) {
          const double angle = base - half + 2 * half * k / kArc;
          xy.insert(xy.end(), {a.x() + r.norm() * std::cos(angle), a.y() + r.norm() * std::sin(angle)});
        }
        xy.insert(xy.end(), {a.x(), a.y()});
        out->push_back(Polyline(std::move(xy), 2, kInk));
      }
      break;
    case FigurePartKind::kSpring: {
      std::vector<double> xy{a.x(), a.y()};
      constexpr int kTurns = 8;
      for (int k = 1; k < 2 * kTurns; ++k) {
        const Eigen::Vector2d q = a + d * (static_cast<double>(k) / (2 * kTurns)) +
                                  n * (k % 2 == 1 ? w : -w);
        xy.insert(xy.end(), {q.x(), q.y()});
      }
      xy.insert(xy.end(), {b.x(), b.y()});
      out->push_back(Polyline(std::move(xy), 1.5, kInk));
      break;
    }
    case FigurePartKind::kActuator: {
      SceneShape box;
      box.kind = SceneShape::kPolygon;
      const Eigen::Vector2d c0 = a + n * w, c1 = b + n * w, c2 = b - n * w, c3 = a - n * w;
      box.xy = {c0.x(), c0.y(), c1.x(), c1.y(), c2.x(), c2.y(), c3.x(), c3.y()};
      box.width = 1.5;
      box.stroke = kInk;
      box.fill = "#9ab";
      out->push_back(box);
      break;
    }
  }
}

bool FiniteFigure(const Figure& f) {
  for (const FigurePart& p : f.parts) {
    if (!p.a.allFinite() || !p.b.allFinite() || !std::isfinite(p.size)) return false;
  }
  return f.focus.allFinite() && f.stance_foot.allFinite() && std::isfinite(f.slope);
}

}  // namespace

Scene BuildScene(const HybridModel& model, const ModelDrawing& drawing,
                 const Eigen::Ref<const Eigen::VectorXd>& p, const SimulationResult& r,
                 const AnimationOptions& options) {
  Require(drawing.draw != nullptr, "model " + model.name() + " has no drawing function");
  Require(options.fps > 0 && std::isfinite(options.fps), "the frame rate must be positive");
  const double dt = 1.0 / options.fps;
  Scene scene;
  scene.model = model.name();
  scene.fps = options.fps;
  scene.width = options.width;
  scene.height = options.height;
  scene.strides = r.strides;
  if (r.strides > 0) scene.stride_time = r.StrideEndTime(r.strides - 1) / r.strides;

  // The frames: samples at t = k dt (the simulator also records both sides of each event; those
  // are not frame times). Each with the drawing frame's offset: the sum of the shifts of the events
  // before it.
  struct Pending {
    double t;
    int stride;
    Eigen::VectorXd y, z;
    Eigen::Vector2d offset;
    double since_event;
  };
  std::vector<Pending> frames;
  int step_output = -1;
  for (int i = 0; i < model.num_outputs(); ++i) {
    if (model.outputs()[static_cast<size_t>(i)].name == "step_length") step_output = i;
  }
  Eigen::VectorXd outputs;
  // The start of the current stride (the initial state, then the state after each stride end).
  Eigen::VectorXd start_y = r.samples.size() > 0 ? Eigen::VectorXd(r.samples.y(0)) : Eigen::VectorXd(),
                  start_z = r.samples.size() > 0 ? Eigen::VectorXd(r.samples.z(0)) : Eigen::VectorXd();
  double start_t = r.samples.size() > 0 ? r.samples.t(0) : 0.0;
  Eigen::Vector2d offset(0, 0);
  int next_event = 0, strides = 0;
  double last_event = -std::numeric_limits<double>::infinity();
  long k = 0;
  for (int i = 0; i < r.samples.size(); ++i) {
    const double t = r.samples.t(i);
    while (next_event < r.events.size() && r.events[next_event].time <= t) {
      const EventRecord& e = r.events[next_event];
      const Eigen::VectorXd ym = r.events.y_minus(next_event), zm = r.events.z_minus(next_event);
      if (drawing.frame_shift != nullptr) {
        offset += drawing.frame_shift(e.event, ym.data(), zm.data(), p.data());
      } else if (e.ends_stride) {
        // The walker's step length output of the stride that ends here.
        if (step_output >= 0) {
          const Eigen::VectorXd yp = r.events.y_plus(next_event), zp = r.events.z_plus(next_event);
          const StrideEnds ends{start_y.data(), start_z.data(), ym.data(), zm.data(), yp.data(),
                                zp.data(), p.data(), e.time - start_t};
          outputs.setZero(model.num_outputs());
          model.StrideOutputs(ends, outputs.data());
          offset.x() += outputs[step_output];
        }
      }
      if (e.ends_stride) {
        ++strides;
        start_y = r.events.y_plus(next_event);
        start_z = r.events.z_plus(next_event);
        start_t = e.time;
      }
      last_event = e.time;
      ++next_event;
    }
    const double frame_time = static_cast<double>(k) * dt;
    if (std::fabs(t - frame_time) <= 1e-9 * std::max(1.0, frame_time)) {
      frames.push_back({t, strides, r.samples.y(i), r.samples.z(i), offset, t - last_event});
      ++k;
    }
  }
  Require(!frames.empty(), "the simulation of " + model.name() + " recorded no frames");

  // The figures, and a scale that fits the largest one: its height above the ground and its reach
  // either side of the focus.
  std::vector<Figure> figures;
  double height = 1e-3, reach = 1e-3;
  for (const Pending& f : frames) {
    figures.push_back(drawing.draw(f.y.data(), f.z.data(), p.data()));
    const Figure& fig = figures.back();
    Require(FiniteFigure(fig), "the drawing of " + model.name() + " has a non-finite point at t = " +
                                   std::to_string(f.t));
    for (const FigurePart& part : fig.parts) {
      for (const Eigen::Vector2d& q : {part.a, part.b}) {
        height = std::max(height, q.y() + part.size);
        reach = std::max(reach, std::fabs(q.x() - fig.focus.x()) + part.size);
      }
    }
  }
  Camera cam;
  cam.slope = figures.front().slope;
  cam.scale = std::min(0.7 * options.height / height, 0.42 * options.width / reach);
  cam.anchor_x = 0.5 * options.width;
  cam.anchor_y = 0.85 * options.height;

  // Ground ticks about every half figure height, over the screen's width.
  const double spacing = 0.5 * std::pow(10.0, std::round(std::log10(height)));
  const double half = 0.5 * std::hypot(options.width, options.height) / cam.scale + spacing;
  for (size_t i = 0; i < frames.size(); ++i) {
    const Pending& f = frames[i];
    const Figure& fig = figures[i];
    SceneFrame out;
    out.t = f.t;
    out.stride = f.stride;
    out.flash = f.since_event >= 0 && f.since_event < options.flash_time;
    // The camera follows the ground point under the focus, so the ground stays put on screen and
    // scrolls.
    const Eigen::Vector2d under = f.offset + Eigen::Vector2d(fig.focus.x(), 0);
    cam.centre = Display(under, cam.slope);
    // Ground: a band below the line y = 0 across the screen, ticks every `spacing` along it.
    const Eigen::Vector2d g0 = cam(under - Eigen::Vector2d(half, 0)),
                          g1 = cam(under + Eigen::Vector2d(half, 0)),
                          g2 = cam(under + Eigen::Vector2d(half, -half)),
                          g3 = cam(under + Eigen::Vector2d(-half, -half));
    SceneShape band;
    band.kind = SceneShape::kPolygon;
    band.xy = {g0.x(), g0.y(), g1.x(), g1.y(), g2.x(), g2.y(), g3.x(), g3.y()};
    band.width = 0;
    band.fill = kGroundFill;
    out.shapes.push_back(band);
    const double first = std::ceil((under.x() - half) / spacing) * spacing;
    for (double x = first; x < under.x() + half; x += spacing) {
      const Eigen::Vector2d a = cam(Eigen::Vector2d(x, 0)),
                            b = cam(Eigen::Vector2d(x - 0.4 * spacing, -0.4 * spacing));
      out.shapes.push_back(Polyline({a.x(), a.y(), b.x(), b.y()}, 1, "#888"));
    }
    out.shapes.push_back(Polyline({g0.x(), g0.y(), g1.x(), g1.y()}, 2, kInk));
    out.ground[0] = g0.x();
    out.ground[1] = g0.y();
    out.ground[2] = g1.x();
    out.ground[3] = g1.y();
    for (const FigurePart& part : fig.parts) AddPart(part, cam, f.offset, &out.shapes);
    const Eigen::Vector2d contact =
        cam((fig.has_stance_foot ? fig.stance_foot : Eigen::Vector2d(fig.focus.x(), 0)) + f.offset);
    if (fig.has_stance_foot) {
      out.has_stance_foot = true;
      out.stance_foot[0] = contact.x();
      out.stance_foot[1] = contact.y();
    }
    if (out.flash) out.shapes.push_back(Circle(contact, 12, 3, kFlash, "none"));
    scene.frames.push_back(std::move(out));
  }
  return scene;
}

}  // namespace hybridgait
