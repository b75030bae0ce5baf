// A model's picture: the stick figure of a state, as a small function of (y, z, p) that each model
// supplies in its own folder (models/<name>/<name>_drawing.cc), registered by name in
// models/drawings.cc. `hybridgait animate` and the study report draw gaits from it.
//
// Coordinates are the model's drawing frame: x along the ground, positive downhill, y along the
// ground's normal (up), in the model's length unit. The ground is the line y = 0 of that frame,
// inclined by Figure::slope for display. The frame may move at an event (a walker's stance foot
// changes): ModelDrawing::frame_shift says where the new frame's origin lies in the old one.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

namespace hybridgait {

// What a part of a figure is; the renderers draw each kind in its own style.
enum class FigurePartKind {
  kLink,      // a rigid link: a line from a to b
  kBody,      // the main body: a thick bar from a to b of half-width `size`, or a disc (a == b)
  kFoot,      // a foot: point foot at a (size 0), or a round foot of centre a and radius `size`,
              // drawn as its sole arc around the rim point b (a == b: the whole disc)
  kSpring,    // a spring: a zigzag from a to b of half-width `size`
  kActuator,  // an actuator: a box from a to b of half-width `size`
};

struct FigurePart {
  FigurePartKind kind = FigurePartKind::kLink;
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double size = 0;
};

struct Figure {
  std::vector<FigurePart> parts;  // drawn in order
  double slope = 0;               // ground inclination [rad], positive downhill
  // The point where the stance foot touches the ground (on y = 0), if the figure stands on one.
  bool has_stance_foot = false;
  Eigen::Vector2d stance_foot = Eigen::Vector2d::Zero();
  // The point the camera follows (the hip or main body).
  Eigen::Vector2d focus = Eigen::Vector2d::Zero();

  // The figure stands on `foot` (on y = 0); the camera follows `focus`.
  void Stand(const Eigen::Vector2d& foot, const Eigen::Vector2d& camera_focus) {
    has_stance_foot = true;
    stance_foot = foot;
    focus = camera_focus;
  }
  void Add(FigurePartKind kind, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
           double size = 0) {
    parts.push_back({kind, a, b, size});
  }
};

// How to draw one model. `draw` is required; `frame_shift` may be null. Functions (a built-in's
// plain function, or a model file's drawing that carries its own evaluation).
struct ModelDrawing {
  // The figure of state (y, z) with parameters p, in the drawing frame.
  std::function<Figure(const double* y, const double* z, const double* p)> draw;
  // The new frame's origin in the old frame after event `event` (state just before it). Null: the
  // frame moves by (StrideLength(y_minus), 0) at a stride-ending event and stays put otherwise.
  std::function<Eigen::Vector2d(int event, const double* y_minus, const double* z_minus, const double* p)>
      frame_shift;
};

}  // namespace hybridgait
