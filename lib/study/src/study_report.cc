#include "hybridgait/study/study_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/modelfile/model_file.h"
#include "hybridgait/pictures/animation.h"
#include "hybridgait/sim/simulator.h"
#include "hybridgait/pictures/report.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {
namespace {

// As the command line's tables print numbers (%.10g; never a NaN as if it were a number).
std::string FormatNumber(double x) {
  if (!std::isfinite(x)) return "non-finite";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

constexpr int kAnimationStrides = 3;
constexpr double kAnimationFps = 25;

// The text of dir/name; empty if it cannot be read.
std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return in ? s.str() : std::string();
}

// An SVG file's markup without its XML prolog, for inlining.
std::string InlineSvg(const std::string& svg) {
  const size_t start = svg.find("<svg");
  return start == std::string::npos ? std::string() : svg.substr(start);
}

std::string Value(const Json& doc, const char* key) {
  if (!doc.contains(key) || doc[key].is_null()) return "";
  const Json& v = doc[key];
  if (v.is_number()) return FormatNumber(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

void AddNumber(ReportJob* job, const std::string& label, const std::string& value) {
  if (!value.empty()) job->numbers.emplace_back(label, value);
}

// The values in doc[key] ({"name": value}) written into v by the layout's names; false if any is
// missing or not a number.
bool ReadNamed(const Json& doc, const char* key, const Layout& layout, Eigen::VectorXd* v) {
  if (!doc.contains(key) || !doc[key].is_object()) return false;
  *v = layout.Defaults();
  for (int i = 0; i < layout.size(); ++i) {
    const std::string& name = layout[i].name;
    if (!doc[key].contains(name) || !doc[key][name].is_number()) return false;
    (*v)[i] = doc[key][name].get<double>();
  }
  return true;
}

// The animated SVG of the cycle in a find_cycle document; empty (and why in the log) if there is
// no drawing or the cycle cannot be read back.
std::string CycleAnimation(const HybridModel& model, const Json& doc,
                           const SimulatorOptions& simulator, const ModelRegistry& models) {
  const ModelDrawing* drawing = models.Drawing(model.name());
  if (drawing == nullptr) drawing = modelfile::FileModelDrawing(model);  // a [drawing] section
  Eigen::VectorXd y, z, p;
  if (drawing == nullptr || !ReadNamed(doc, "state", model.continuous_states(), &y) ||
      !ReadNamed(doc, "discrete_state", model.discrete_states(), &z) ||
      !ReadNamed(doc, "parameters", model.parameters(), &p)) {
    Logger().info("study report: no animation of the {} cycle", model.name());
    return "";
  }
  AnimationOptions view;
  view.fps = kAnimationFps;
  view.width = 480;
  view.height = 270;
  try {
    SimulationResult r;
    return SceneToInlineSvg(
        SimulateScene(model, *drawing, y, z, p, kAnimationStrides, simulator, view, &r));
  } catch (const Error& e) {  // a drawing that cannot be made costs the picture, not the report
    Logger().warn("study report: no animation of the {} cycle: {}", model.name(), e.what());
    return "";
  }
}

}  // namespace

void WriteStudyReport(const Study& study, const std::string& dir, const Json& summary,
                      const SimulatorOptions& simulator, const ModelRegistry& models) {
  const auto model = models.Create(study.model);
  Report report;
  report.title = "Study " + study.name;
  report.description = study.description;
  report.status = Value(summary, "status");
  report.settings.emplace_back("study file", study.file);
  report.settings.emplace_back("model", study.model + ": " + model->description());
  for (const auto& [name, value] : study.set) {
    report.settings.emplace_back("set " + name, FormatNumber(value));
  }
  for (const auto& [name, value] : study.init) {
    report.settings.emplace_back("init " + name, FormatNumber(value));
  }
  report.settings.emplace_back("integrator",
                               std::string(ToString(simulator.method)) + ", rtol " +
                                   FormatNumber(simulator.rtol) + ", atol " +
                                   FormatNumber(simulator.atol) + ", t_max " +
                                   FormatNumber(simulator.t_max));
  for (const Json& entry : summary["jobs"]) {
    ReportJob job;
    job.name = Value(entry, "name");
    job.kind = Value(entry, "kind");
    job.status = Value(entry, "status");
    job.result_status = Value(entry, "result_status");
    job.message = Value(entry, "message");
    Json doc;
    for (const auto& [kind, file] : entry["files"].items()) {
      const std::string name = file.get<std::string>();
      job.files.push_back(name);
      if (kind == "json") doc = Json::parse(ReadText(dir + "/" + name), nullptr, false);
      if (kind == "svg") {
        const std::string caption =
            job.kind == "sweep"   ? "Sweep " + job.name + ": the largest multiplier modulus over the grid"
            : job.kind == "basin" ? "Basin of attraction " + job.name + " of the cycle (circle)"
            : job.kind == "orbit_diagram"
                ? "Orbit diagram " + job.name + ": the section states after the transient"
            : job.kind == "bifurcation_diagram"
                ? "Bifurcation diagram " + job.name + ": every branch (stable solid, unstable "
                  "dashed) with its bifurcations"
            : job.kind == "bifurcation_curve"
                ? "Bifurcation curve " + job.name + " in the parameter plane (solid where the "
                  "gait's other multipliers are inside the unit circle), its start on the "
                  "one-parameter branch and its codimension-two points"
                : "Branch of " + job.name + ": the gait along the parameter "
                  "(stable solid, unstable dashed) and its largest multiplier";
        job.figures.push_back({caption, InlineSvg(ReadText(dir + "/" + name))});
      }
    }
    if (doc.is_object()) {
      if (job.kind == "simulate") {
        AddNumber(&job, "strides", Value(doc, "strides"));
        AddNumber(&job, "t_final", Value(doc, "t_final"));
      } else if (job.kind == "find_cycle") {
        AddNumber(&job, "stride time", Value(doc, "stride_time"));
        AddNumber(&job, "speed", Value(doc, "speed"));
        if (doc.contains("floquet") && doc["floquet"].is_object()) {
          AddNumber(&job, "max |mu|", Value(doc["floquet"], "max_abs"));
          AddNumber(&job, "stable", Value(doc["floquet"], "stable"));
        }
        if (job.status == "ok") {
          job.figures.push_back({"The limit cycle of " + job.name + ", " +
                                     std::to_string(kAnimationStrides) +
                                     " strides at real time (animated SVG)",
                                 CycleAnimation(*model, doc, simulator, models)});
        }
      } else if (job.kind == "optimize") {
        const std::string objective = Value(doc, "objective");
        AddNumber(&job, objective + " at the start", Value(doc, "start_objective"));
        AddNumber(&job, objective + " optimized", Value(doc, "final_objective"));
        AddNumber(&job, "evaluations", Value(doc, "evaluations"));
      } else if (job.kind == "sweep") {
        AddNumber(&job, "points", Value(doc, "points_total"));
        AddNumber(&job, "converged", Value(doc, "converged"));
        AddNumber(&job, "stable", Value(doc, "stable"));
      } else if (job.kind == "basin") {
        AddNumber(&job, "return fraction", Value(doc, "return_fraction"));
      } else if (job.kind == "bifurcation_diagram") {
        if (doc.contains("branches") && doc["branches"].is_array()) {
          AddNumber(&job, "branches", std::to_string(doc["branches"].size()));
          for (const Json& b : doc["branches"]) {
            if (!b.contains("bifurcations") || !b["bifurcations"].is_array()) continue;
            for (const Json& f : b["bifurcations"]) {
              AddNumber(&job, "P" + Value(b, "period") + " " + Value(f, "type") + " at",
                        Value(f, "value"));
            }
          }
        }
      } else if (job.kind == "bifurcation_curve") {
        if (doc.contains("points") && doc["points"].is_array()) {
          AddNumber(&job, "points", std::to_string(doc["points"].size()));
        }
        if (doc.contains("start") && doc["start"].contains("values")) {
          AddNumber(&job, "start " + Value(doc, "second"),
                    Value(doc["start"]["values"], Value(doc, "second").c_str()));
        }
        if (doc.contains("codim2") && doc["codim2"].is_array()) {
          for (const Json& p : doc["codim2"]) {
            if (!p.contains("values")) continue;
            AddNumber(&job, Value(p, "type") + " at " + Value(doc, "parameter"),
                      Value(p["values"], Value(doc, "parameter").c_str()));
          }
        }
      } else if (job.kind == "continue") {
        if (doc.contains("points") && doc["points"].is_array()) {
          AddNumber(&job, "points", std::to_string(doc["points"].size()));
        }
        if (doc.contains("bifurcations") && doc["bifurcations"].is_array()) {
          for (const Json& b : doc["bifurcations"]) {
            AddNumber(&job, Value(b, "type") + " at", Value(b, "value"));
          }
        }
      }
    }
    report.jobs.push_back(std::move(job));
  }
  WriteFileAtomically(dir + "/index.html", ReportHtml(report));
}

}  // namespace hybridgait
