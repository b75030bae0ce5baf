// hybridgait animate MODEL [--set NAME=VALUE]... [--init NAME=VALUE]... [--strides N]
//   [--from-cycle] [--fps F] [--rtol X] [--atol X] [--t-max X] [--method M] --out FILE
//
// Renders the gait as the model's stick figure (models/<name>/<name>_drawing.cc) walking down the
// slope, from the simulator's dense output at t = k / F: FILE.svg (animated SVG, SMIL), FILE.html
// (canvas player), FILE.gif or FILE.mp4 (through ffmpeg). --from-cycle first finds the limit cycle
// from the given state, as find-cycle does, and animates it.
#include <iostream>
#include <optional>

#include "builtin_models.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/modelfile/model_file.h"
#include "hybridgait/pictures/animation.h"
#include "hybridgait/sim/simulator.h"
#include "hybridgait/text/assignments.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait::cli::cmd_animate {
namespace {

struct Options {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::optional<long> strides;  // unset: 4
  std::optional<double> fps;     // unset: 30
  bool from_cycle = false;
  std::string out;
};

constexpr long kMaxFrames = 100000;
constexpr long kDefaultStrides = 4;
constexpr double kDefaultFps = 30;

int Run(const Options& o, const RunControl& control) {
  // Every input is checked before anything is computed or written.
  const ModelInputs in = ResolveModelInputs(o.model);
  const HybridModel& m = *in.model;
  const int strides =
      static_cast<int>(OptionValue(option::kAnimateStrides, o.strides, kDefaultStrides));
  AnimationOptions view;
  view.fps = OptionValue(option::kFps, o.fps, kDefaultFps);
  const AnimationFormat format = AnimationFormatOf(o.out);
  CheckWritablePath(o.out);
  RequireEncoder(format);
  const ModelDrawing* drawing = Models().Drawing(m.name());
  if (drawing == nullptr) drawing = modelfile::FileModelDrawing(m);  // a [drawing] section
  Require(drawing != nullptr, "model " + m.name() + " has no drawing yet; models with one: " +
                                  JoinNames(Models().DrawnNames()) +
                                  " (a built-in model's drawing goes in models/" + m.name() + "/" +
                                  m.name() + "_drawing.cc, see models/drawings.h; a plugin's is "
                                  "registered with its model, hybridgait/core/plugin.h; a model "
                                  "file's is its [drawing] section)");
  const SimulatorOptions sim = ResolveIntegratorFlags(o.integrator, SimulatorOptions{});
  if (control.check_only) return kExitSuccess;

  Eigen::VectorXd y0 = in.y0, z0 = in.z0, p = in.p;
  if (o.from_cycle) {
    CycleOptions co;
    co.stride_map.simulator = sim;
    co.compute_floquet = false;
    const CycleResult c = FindCycle(m, y0, z0, p, co);
    if (!c.converged()) {
      std::cerr << "hybridgait animate: no limit cycle found (" << ToString(c.status)
                << "): " << c.message << "; nothing written" << std::endl;
      return kExitNumerical;
    }
    y0 = c.state;
    z0 = c.discrete_state;
    p = c.parameters;
    std::cout << m.name() << ": limit cycle found, stride time " << FormatNumber(c.stride_time)
              << "\n";
  }
  // A first, unsampled run bounds the number of frames before any memory goes to them.
  {
    Simulator probe(m, sim);
    const SimulationResult r = probe.Simulate(y0, z0, p, strides);
    Require(r.t_final * view.fps < kMaxFrames,
            "the animation would have " + FormatNumber(r.t_final * view.fps) + " frames (" +
                FormatNumber(r.t_final) + " time units at --fps " + FormatNumber(view.fps) + "), more than " +
                std::to_string(kMaxFrames) + "; use fewer --strides or a lower --fps");
  }
  SimulationResult r;
  const Scene scene = SimulateScene(m, *drawing, y0, z0, p, strides, sim, view, &r);
  WriteScene(scene, format, o.out);
  std::cout << m.name() << ": " << scene.frames.size() << " frames (" << r.strides << " of "
            << strides << " strides, " << FormatNumber(scene.duration()) << " time units at "
            << FormatNumber(view.fps) << " fps) written to " << o.out << "\n";
  if (!r.ok()) {
    std::cout << "status " << ToString(r.status) << ": " << r.message << "\n";
    return kExitNumerical;
  }
  return kExitSuccess;
}

}  // namespace

void Register(CLI::App& parent, CommandList& commands) {
  const auto [app, o] = commands.Add(parent, "animate",
                                     "Render the gait as a stick figure walking down the slope: "
                                     ".svg, .html, .gif or .mp4",
                                     Run);
  AddModelInputOptions(app, &o->model);
  AddNumberOption(app, option::kAnimateStrides, &o->strides,
                  "default " + std::to_string(kDefaultStrides));
  app->add_flag("--from-cycle", o->from_cycle,
                "Find the limit cycle from the given state first (as find-cycle), then animate it");
  AddNumberOption(app, option::kFps, &o->fps, "default " + FormatNumber(kDefaultFps), "F");
  AddIntegratorFlags(app, &o->integrator);
  app->add_option("--out", o->out,
                  "Output file: .svg (animated SVG), .html (player page), .gif or .mp4 (ffmpeg)")
      ->type_name("FILE")
      ->required();
}

}  // namespace hybridgait::cli::cmd_animate
