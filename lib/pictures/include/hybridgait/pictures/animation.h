// Animations of a gait: a model's picture (hybridgait/core/drawing.h) at the frame times of a
// simulation, walking down its slope with the camera following the figure, as an animated SVG
// (SMIL, no script), a self-contained HTML page with a canvas player, or raw RGB frames for ffmpeg.
//
// Frames are the simulator's samples at t = k / fps (SimulatorOptions::output_interval = 1 / fps:
// the integrator's dense output), never a re-integration. Every format draws the same screen shapes
// (Scene), so what a test reads from one holds for the others.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/drawing.h"
#include "hybridgait/core/model.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: animate's strides and frame rate (OptionSpec:
// hybridgait/core/option_schema.h; the command line, the study reader and IsValid check them).
inline constexpr OptionSpec kAnimateStrides{"strides", OptionType::kInteger, 1, 10000, false, "4",
                                            "a number of strides", "Strides to animate"};
inline constexpr OptionSpec kFps{"fps", OptionType::kReal, 0, 1000, true, "30", "a frame rate",
                                 "Frames per model time unit"};
}  // namespace option

// One drawn shape in screen pixels (x right, y down).
struct SceneShape {
  enum Kind { kPolyline, kPolygon, kCircle } kind = kPolyline;
  std::vector<double> xy;  // points x0, y0, x1, y1, ...; a circle's centre
  double radius = 0;       // circles
  double width = 1;        // stroke width; 0: no stroke
  const char* stroke = "#000";
  const char* fill = "none";
};

// One frame: the shapes, the time, and the drawn positions a reader can check.
struct SceneFrame {
  double t = 0;     // model time
  int stride = 0;   // strides completed at t
  bool flash = false;  // an event happened within the flash time before t
  std::vector<SceneShape> shapes;
  // Drawn position [px] of the stance foot's contact point (has_stance_foot), and the drawn ground
  // line's ends.
  bool has_stance_foot = false;
  double stance_foot[2] = {0, 0};
  double ground[4] = {0, 0, 0, 0};
};

struct Scene {
  std::string model;
  double fps = 30;
  int width = 640, height = 360;
  int strides = 0;          // strides completed by the simulation
  double stride_time = 0;   // mean stride time (0 if no stride was completed)
  std::vector<SceneFrame> frames;  // frame k at t = k / fps
  double duration() const { return static_cast<double>(frames.size()) / fps; }
};

struct AnimationOptions {
  double fps = 30;
  int width = 640;
  int height = 360;
  double flash_time = 0.12;  // [model time] an event is marked this long
};

// The scene of simulation `r` of `model` with parameters p, sampled at 1 / options.fps
// (r.options.output_interval must be 1 / fps). Throws InvalidArgument if r has no samples or the
// drawing produced a non-finite point.
Scene BuildScene(const HybridModel& model, const ModelDrawing& drawing,
                 const Eigen::Ref<const Eigen::VectorXd>& p, const SimulationResult& r,
                 const AnimationOptions& options);

// Animated SVG (SMIL): one group per frame, shown for 1 / fps, looping. Root attributes
// data-frames, data-fps, data-duration, data-strides, data-stride-time.
std::string SceneToSvg(const Scene& scene);

// One HTML page: the frames as JSON and a canvas player (play, pause, speed, scrub). `#t=SECONDS`
// in the URL opens it paused at that time. The drawn geometry of the shown frame is in
// <output id="drawn"> as JSON {"frame", "t", "stance_foot": [x, y] | null, "ground": [x0, y0, x1, y1]}.
std::string SceneToHtml(const Scene& scene);

// The SVG's markup without the XML prolog, for inlining in an HTML page (the study report).
std::string SceneToInlineSvg(const Scene& scene);

// Frame k rasterized as width x height RGB bytes (anti-aliased), with time and stride in digits.
void RasterizeFrame(const Scene& scene, int k, std::vector<std::uint8_t>* rgb);

// Simulates `strides` strides from (y0, z0) with `simulator` options sampled at 1 / fps into *r
// and returns its scene (InvalidArgument as BuildScene). A simulation that stops early (the walker
// fell) still gives the scene of what happened; r->status says why.
Scene SimulateScene(const HybridModel& model, const ModelDrawing& drawing,
                    const Eigen::Ref<const Eigen::VectorXd>& y0,
                    const Eigen::Ref<const Eigen::VectorXd>& z0,
                    const Eigen::Ref<const Eigen::VectorXd>& p, int strides,
                    SimulatorOptions simulator, const AnimationOptions& options,
                    SimulationResult* r);

enum class AnimationFormat { kSvg, kHtml, kGif, kMp4 };

// The format of `path` from its extension (.svg, .html, .gif, .mp4, in any case). Throws
// InvalidArgument naming the extension and the known ones.
AnimationFormat AnimationFormatOf(const std::string& path);

// The ffmpeg executable on PATH; empty if there is none.
std::string FindFfmpeg();

// Throws InvalidArgument naming the missing program and its Debian package if `format` needs
// ffmpeg (.gif, .mp4) and it is not installed.
void RequireEncoder(AnimationFormat format);

// Writes the scene to `path` in `format`, atomically (.gif and .mp4 encoded by ffmpeg from the
// RasterizeFrame frames, into a scratch directory first). Throws hybridgait::Error if the encoder
// fails, InvalidArgument / Error as WriteFileAtomically.
void WriteScene(const Scene& scene, AnimationFormat format, const std::string& path);

}  // namespace hybridgait
