// hybridgait._hybridgait: the C++ half of the Python module `hybridgait` (pybind11).
//
// The numerical calls run through exactly the code of the command line: the Python layer
// (python/hybridgait/__init__.py) turns keyword arguments into the subcommand's option texts
// (numbers in shortest round-trip form, so they parse back to the same double), this file fills the
// subcommand's Options (apps/hybridgait/commands.h) and runs it with RunControl::document set, and
// the document comes back as Python objects. So a result's to_dict() is the `--json` document of
// the same command line, number for number. `simulate` is the exception: it also returns the
// trajectory, so it calls the Simulator itself with the same option resolution as `hybridgait
// simulate` (tests/python checks that both give the same document).
//
// Every numerical call releases the GIL. C++ exceptions become the Python exception types the
// package registers with _set_exception_types(): UnknownName -> hybridgait.UnknownNameError (a
// KeyError and ValueError), InvalidArgument -> hybridgait.InvalidArgumentError (a ValueError),
// any other hybridgait::Error -> hybridgait.Error.
#include <glog/logging.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <sstream>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "builtin_models.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"
#include "hybridgait/core/log.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/plugin_loader.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/modelfile/model_file.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/results/cycle_json.h"
#include "hybridgait/results/simulation_json.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/sim/simulator.h"
#include "hybridgait/text/assignments.h"
#include "hybridgait/text/json.h"
#include "python_model.h"

namespace py = pybind11;

namespace hybridgait::python {
namespace {

// ---- exceptions ----
struct ExceptionTypes {
  py::object error, invalid_argument, unknown_name;
};
ExceptionTypes& Types() {
  static ExceptionTypes* types = new ExceptionTypes();  // never destroyed: outlives the interpreter
  return *types;
}

void SetExceptionTypes(py::object error, py::object invalid_argument, py::object unknown_name) {
  Types() = {std::move(error), std::move(invalid_argument), std::move(unknown_name)};
}

void Raise(const py::object& type, const char* what) {
  if (type) {
    PyErr_SetString(type.ptr(), what);
  } else {
    PyErr_SetString(PyExc_ValueError, what);
  }
}

// ---- Ctrl-C during a long call ----
// Python's own SIGINT handler only sets a flag that the interpreter reads between bytecodes, so a
// call into C++ would run to its end. While a long call runs (from the main thread, where Python
// handles signals) SIGINT and SIGTERM request an interrupt instead (core/interrupt.h): the work
// stops within a stride, no file is written, and the call raises KeyboardInterrupt.
unsigned long g_main_thread = 0;  // PyThread_get_thread_ident() of the importing (main) thread

class LongCall {
 public:
  LongCall() {
    if (PyThread_get_thread_ident() == g_main_thread) interrupts_.emplace(/*second_ends_process=*/false);
    release_.emplace();
  }
  // The GIL back (and the previous handlers), then KeyboardInterrupt if an interrupt came.
  void End() {
    release_.reset();
    const bool interrupted = interrupts_.has_value() && InterruptRequested();
    interrupts_.reset();
    if (interrupted) {
      SetInterruptSignal(0);
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
  }

 private:
  std::optional<InterruptScope> interrupts_;
  std::optional<py::gil_scoped_release> release_;
};

// ---- Json <-> Python ----
py::object ToPython(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return py::none();
    case Json::value_t::boolean: return py::bool_(j.get<bool>());
    case Json::value_t::number_integer: return py::int_(j.get<long long>());
    case Json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case Json::value_t::number_float: return py::float_(j.get<double>());
    case Json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list out;
      for (const Json& e : j) out.append(ToPython(e));
      return std::move(out);
    }
    case Json::value_t::object: {
      py::dict out;
      for (const auto& [key, value] : j.items()) out[py::str(key)] = ToPython(value);
      return std::move(out);
    }
    default: return py::none();  // binary / discarded: never in hybridgait's documents
  }
}

// ---- option texts from the Python layer: {name: str | list[str] | bool} ----
class Args {
 public:
  explicit Args(const py::dict& d) : d_(d) {}
  std::string Text(const char* key, std::string fallback = "") const {
    if (!d_.contains(key) || d_[key].is_none()) return fallback;
    return py::cast<std::string>(d_[key]);
  }
  std::vector<std::string> List(const char* key) const {
    if (!d_.contains(key) || d_[key].is_none()) return {};
    return py::cast<std::vector<std::string>>(d_[key]);
  }
  // A schema option (hybridgait/core/option_schema.h) given as text: parsed and range-checked
  // as the command line does; unset if absent or empty.
  std::optional<double> Real(const char* key, const OptionSpec& spec) const {
    const std::string t = Text(key);
    if (t.empty()) return std::nullopt;
    return ParseOption(spec, t);
  }
  std::optional<long> Integer(const char* key, const OptionSpec& spec) const {
    const std::string t = Text(key);
    if (t.empty()) return std::nullopt;
    return static_cast<long>(ParseOption(spec, t));
  }
  // The text if given (an empty one too); unset if absent or None.
  std::optional<std::string> OptionalText(const char* key) const {
    if (!d_.contains(key) || d_[key].is_none()) return std::nullopt;
    return py::cast<std::string>(d_[key]);
  }
  // A name of `table` (hybridgait/core/name_table.h); unset if absent or None. Any other text,
  // the empty one included, that is not a name is UnknownName "unknown WHAT 'X' for KEY; known:
  // ...".
  template <typename E>
  std::optional<E> Choice(const char* key, const NameTable<E>& table) const {
    const std::optional<std::string> t = OptionalText(key);
    if (!t) return std::nullopt;
    return table.Parse(*t, key);
  }
  bool Flag(const char* key) const {
    return d_.contains(key) && !d_[key].is_none() && py::cast<bool>(d_[key]);
  }

 private:
  const py::dict& d_;
};

cli::ModelInputOptions ModelInput(const Args& a) {
  cli::ModelInputOptions m;
  m.model = a.Text("model");
  m.set = a.List("set");
  m.init = a.List("init");
  m.raw_init = a.Flag("raw_init");
  return m;
}

cli::IntegratorFlags Integrator(const Args& a) {
  cli::IntegratorFlags f;
  f.rtol = a.Real("rtol", option::kRtol);
  f.atol = a.Real("atol", option::kAtol);
  f.t_max = a.Real("t_max", option::kTMax);
  f.method = a.Choice("method", kIntegratorMethods);
  return f;
}

// Runs `run` without the GIL and returns (exit code, document).
template <typename Run>
py::tuple RunDocument(Run run) {
  Json doc;
  int code = 0;
  {
    LongCall call;
    cli::RunControl control;
    control.document = &doc;
    code = run(control);
    call.End();
  }
  return py::make_tuple(code, ToPython(doc));
}

py::tuple FindCycle(const py::dict& d) {
  const Args a(d);
  cli::cmd_find_cycle::Options o;
  o.model = ModelInput(a);
  o.integrator = Integrator(a);
  o.free = a.List("free");
  o.periodic = a.List("periodic");
  o.floquet = a.Choice("floquet", kFloquetChoices);
  o.fixed_period = a.Flag("fixed_period");
  o.strides = a.Integer("strides", option::kCycleStrides);
  o.shooting = a.Choice("shooting", kShootings);
  o.segments = a.Integer("segments", option::kSegments);
  o.max_iterations = a.Integer("max_iterations", option::kMaxIterations);
  o.residual_tolerance = a.Real("residual_tolerance", option::kResidualTolerance);
  return RunDocument([&](const cli::RunControl& c) { return cli::cmd_find_cycle::Run(o, c); });
}

py::tuple Continue(const py::dict& d) {
  const Args a(d);
  cli::cmd_continue::Options o;
  o.model = ModelInput(a);
  o.integrator = Integrator(a);
  o.param = a.Text("param");
  o.to = a.Real("to", option::kTo);
  o.from = a.Real("from", option::kFrom);
  o.step = a.Real("step", option::kStep);
  o.max_step = a.Real("max_step", option::kMaxStep);
  o.max_points = a.Integer("max_points", option::kMaxPoints);
  o.out = a.Text("out");
  o.plot = a.Text("plot");
  o.plot_y = a.Text("plot_y");
  o.save = a.Text("save");
  o.resume = a.Text("resume");
  return RunDocument([&](const cli::RunControl& c) { return cli::cmd_continue::Run(o, c); });
}

py::tuple Curve(const py::dict& d) {
  const Args a(d);
  cli::cmd_curve::Options o;
  o.model = ModelInput(a);
  o.integrator = Integrator(a);
  o.type = a.Choice("type", kCurveTypes);
  o.param = a.Text("param");
  o.to = a.Real("to", option::kTo);
  o.with = a.Text("with");
  o.near = a.Text("near");
  o.step = a.Real("step", option::kStep);
  o.max_step = a.Real("max_step", option::kMaxStep);
  o.max_points = a.Integer("max_points", option::kMaxPoints);
  o.out = a.Text("out");
  o.plot = a.Text("plot");
  return RunDocument([&](const cli::RunControl& c) { return cli::cmd_curve::Run(o, c); });
}

py::tuple Bifurcations(const py::dict& d) {
  const Args a(d);
  cli::cmd_bifurcations::Options o;
  o.branch.model = ModelInput(a);
  o.branch.integrator = Integrator(a);
  o.branch.param = a.Text("param");
  o.branch.to = a.Real("to", option::kTo);
  o.branch.from = a.Real("from", option::kFrom);
  o.branch.step = a.Real("step", option::kStep);
  o.branch.max_step = a.Real("max_step", option::kMaxStep);
  o.branch.max_points = a.Integer("max_points", option::kMaxPoints);
  o.max_period = a.Integer("max_period", option::kTreeMaxPeriod);
  o.max_depth = a.Integer("max_depth", option::kMaxDepth);
  o.switch_at = a.Real("switch_at", option::kSwitchAt);
  o.out = a.Text("out");
  o.plot = a.Text("plot");
  o.plot_y = a.Text("plot_y");
  o.save = a.Text("save");
  return RunDocument([&](const cli::RunControl& c) { return cli::cmd_bifurcations::Run(o, c); });
}

py::tuple Optimize(const py::dict& d) {
  const Args a(d);
  cli::cmd_optimize::Options o;
  o.model = ModelInput(a);
  o.integrator = Integrator(a);
  o.objective = a.OptionalText("objective");
  o.vary = a.List("vary");
  for (const std::string& b : a.List("bounds")) o.bounds.push_back(cli::cmd_optimize::ParseBounds(b));
  o.algorithm = a.Choice("algorithm", kOptimizeAlgorithms);
  o.max_evals = a.Integer("max_evals", option::kMaxEvals);
  o.floquet = a.Choice("floquet", kFloquetChoices);
  o.periodicity = a.Choice("periodicity", kPeriodicityFormulations);
  o.check_gradients = a.Flag("check_gradients");
  o.starts = a.Integer("starts", option::kStarts);
  o.seed = a.Integer("seed", option::kSeed);
  o.threads = a.Integer("threads", option::kThreads);
  o.max_multiplier = a.Real("max_multiplier", option::kMaxMultiplier);
  o.quiet = a.Flag("quiet");
  return RunDocument([&](const cli::RunControl& c) { return cli::cmd_optimize::Run(o, c); });
}

py::tuple Study(const py::dict& d) {
  const Args a(d);
  cli::cmd_study::Options o;
  o.file = a.Text("file");
  o.out = a.Text("out");
  o.threads = a.Integer("threads", option::kThreads);
  o.quiet = a.Flag("quiet");
  o.resume = a.Flag("resume");
  return RunDocument([&](const cli::RunControl& c) { return cli::cmd_study::Run(o, c); });
}

// `hybridgait simulate` with the trajectory: the subcommand's own option resolution
// (cmd_simulate::ResolveOptions: its defaults and limits), then the Simulator and
// SimulationToJson. Returns (exit code, document, samples or None, sample column names).

py::tuple Simulate(const py::dict& d) {
  const Args a(d);
  const cli::ModelInputs in = cli::ResolveModelInputs(ModelInput(a));
  const HybridModel& m = *in.model;
  cli::cmd_simulate::Options so;  // the subcommand's own resolution of the options
  so.integrator = Integrator(a);
  so.strides = a.Integer("strides", option::kSimulateStrides);
  so.max_events = a.Integer("max_events", option::kMaxEvents);
  so.output_interval = a.Real("output_interval", option::kOutputInterval);
  int strides = 1;
  const SimulatorOptions options = cli::cmd_simulate::ResolveOptions(so, false, &strides);
  const std::vector<std::string> columns = SampleColumns(m);

  Json doc;
  Eigen::MatrixXd samples;
  bool ok = false;
  {
    LongCall call;
    Simulator simulator(m, options);
    const SimulationResult r = simulator.Simulate(in.y0, in.z0, in.p, strides);
    doc = SimulationToJson(m, in.p, in.y0, in.z0, strides, r);
    if (options.output_interval > 0) samples = SampleMatrix(r.samples);
    ok = r.ok();
    call.End();
  }
  py::object trajectory = py::none();
  if (options.output_interval > 0) {
    py::array_t<double> t({samples.rows(), samples.cols()});
    auto v = t.mutable_unchecked<2>();
    for (Eigen::Index i = 0; i < samples.rows(); ++i) {
      for (Eigen::Index j = 0; j < samples.cols(); ++j) v(i, j) = samples(i, j);
    }
    trajectory = std::move(t);
  }
  return py::make_tuple(ok ? 0 : static_cast<int>(cli::kExitNumerical), ToPython(doc), trajectory,
                        columns);
}

// Floquet multipliers at a given state (no search): the stride map of find-cycle's options,
// ComputeFloquet, FloquetToJson. Returns (exit code, document).
py::tuple Floquet(const py::dict& d) {
  const Args a(d);
  const cli::ModelInputs in = cli::ResolveModelInputs(ModelInput(a));
  const HybridModel& m = *in.model;
  StrideMapOptions map_options;
  map_options.simulator = cli::ResolveIntegratorFlags(Integrator(a), SimulatorOptions{});
  const std::vector<std::string> free = a.List("free"), periodic = a.List("periodic");
  if (!free.empty()) map_options.free_states = free;
  if (!periodic.empty()) map_options.periodic_states = periodic;
  if (const auto strides = a.Integer("strides", option::kCycleStrides)) {
    map_options.strides = static_cast<int>(*strides);
  }
  FloquetOptions options;
  if (const auto method = a.Choice("floquet", kFloquetMethods)) options.method = *method;
  if (a.Flag("fixed_period")) options.flow_multiplier = FlowMultiplier::kFixedPeriod;
  StrideMap map(m, map_options);
  Json doc;
  bool ok = false;
  {
    LongCall call;
    const FloquetResult f = ComputeFloquet(map, in.y0, in.z0, in.p, options);
    doc = FloquetToJson(f);
    ok = f.ok();
    call.End();
  }
  return py::make_tuple(ok ? 0 : static_cast<int>(cli::kExitNumerical), ToPython(doc));
}

// Every built-in model as `hybridgait models --json` describes it, with each layout entry's range
// also as numbers ("lower", "upper", "lower_open", "upper_open"; infinite ends as +-inf).
void AddBounds(const Layout& layout, Json* entries) {
  for (int i = 0; i < layout.size(); ++i) {
    const Variable& v = layout[i];
    Json& e = (*entries)[static_cast<size_t>(i)];
    e["lower"] = v.lower;
    e["upper"] = v.upper;
    e["lower_open"] = v.lower_open;
    e["upper_open"] = v.upper_open;
  }
}

py::list ModelDocuments() {
  py::list out;
  for (const std::string& name : Models().Names()) {
    const std::unique_ptr<HybridModel> m = Models().Create(name);
    Json j = ModelToJson(*m);
    AddBounds(m->continuous_states(), &j["continuous_states"]);
    AddBounds(m->discrete_states(), &j["discrete_states"]);
    AddBounds(m->parameters(), &j["parameters"]);
    j["default_parameters"] = NamedValues(m->parameters(), m->DefaultParameters());
    out.append(ToPython(j));
  }
  return out;
}

// A plugin's models into the process's registry (hybridgait/core/plugin_loader.h): their names.
std::vector<std::string> LoadPluginModels(const std::string& path) {
  return LoadPlugin(path, &Models()).models;
}

// A model file's model into the process's registry under the name the file declares, so that
// every call takes it by that name; loading the same file again replaces it (with the file's
// text now). The text is read once: each model the registry makes parses it again.
std::string LoadModelFileModel(const std::string& path) {
  const std::string name = modelfile::LoadModelFile(path)->name();  // the file's errors, if any
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  Require(static_cast<bool>(in), path + ":1: key '': cannot read the model file again; check it");
  Models().Replace(name, [path, t = text.str()] { return modelfile::ParseModelFile(t, path); },
                   "model file '" + path + "'");
  return name;
}

// HYBRIDGAIT_PLUGIN_PATH's plugins, as the command line loads them: the names of their models.
std::vector<std::string> LoadPluginPathModels() {
  std::vector<std::string> names;
  for (const LoadedPlugin& plugin : LoadPluginPath(&Models())) {
    names.insert(names.end(), plugin.models.begin(), plugin.models.end());
  }
  return names;
}

// ---- arrays ----
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Eigen::VectorXd Vector(const Array& a, const char* what, Eigen::Index size) {
  Require(a.ndim() == 1 && a.shape(0) == size,
          std::string(what) + " must be a 1-D array of " + std::to_string(size) +
              " values; got shape (" +
              [&] {
                std::string s;
                for (py::ssize_t k = 0; k < a.ndim(); ++k) {
                  s += (k ? ", " : "") + std::to_string(a.shape(k));
                }
                return s + (a.ndim() == 1 ? "," : "");
              }() +
              ")");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), size);
}

py::array_t<double> ToArray(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

py::array_t<double> ToArray(const Eigen::MatrixXd& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  auto v = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) v(i, j) = m(i, j);
  }
  return out;
}

// The stride map of one model with fixed options, for stride-by-stride work from Python (a
// user's Newton iteration, optimizer or analysis). Calls from several threads are serialized on
// the object's mutex (each Python thread may also make its own map).
class PyStrideMap {
 public:
  explicit PyStrideMap(const py::dict& d) {
    const Args a(d);
    cli::ModelInputOptions input;
    input.model = a.Text("model");
    model_ = Models().Create(input.model);
    StrideMapOptions o;
    o.simulator = cli::ResolveIntegratorFlags(Integrator(a), SimulatorOptions{});
    const std::vector<std::string> free = a.List("free"), periodic = a.List("periodic");
    if (!free.empty()) o.free_states = free;
    if (!periodic.empty()) o.periodic_states = periodic;
    if (const auto strides = a.Integer("strides", option::kCycleStrides)) {
      o.strides = static_cast<int>(*strides);
    }
    map_ = std::make_unique<StrideMap>(*model_, o);
    z_default_ = model_->DefaultDiscreteState();
  }

  // (status, message, y_end, z_end, stride_time, outputs); y_end etc. are None if the stride failed.
  py::tuple Apply(const Array& y, const std::optional<Array>& z, const Array& p) {
    const Eigen::VectorXd yy = Vector(y, "x", model_->ny());
    const Eigen::VectorXd zz = z ? Vector(*z, "z", model_->nz()) : z_default_;
    const Eigen::VectorXd pp = Vector(p, "params", model_->np());
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      Check(yy, zz, pp);
      map_->Apply(yy, zz, pp, &result_);
      status_ = result_.status;
      if (result_.ok()) {
        y_end_ = result_.y_end;
        z_end_ = result_.z_end;
        outputs_ = result_.outputs;
        stride_time_ = result_.stride_time;
      }
      message_ = result_.message;
    }
    if (status_ != SimulationStatus::kCompleted) {
      return py::make_tuple(ToString(status_), message_, py::none(), py::none(), py::none(),
                            py::none());
    }
    return py::make_tuple(ToString(status_), message_, ToArray(y_end_), ToArray(z_end_),
                          stride_time_, ToArray(outputs_));
  }

  // (ok, message, d y_end / d [y(states); p(params)], d outputs / d [...]).
  py::tuple Jacobian(const Array& y, const std::optional<Array>& z, const Array& p,
                     const std::vector<int>& states, const std::vector<int>& params, bool exact) {
    const Eigen::VectorXd yy = Vector(y, "x", model_->ny());
    const Eigen::VectorXd zz = z ? Vector(*z, "z", model_->nz()) : z_default_;
    const Eigen::VectorXd pp = Vector(p, "params", model_->np());
    for (int s : states) Require(s >= 0 && s < model_->ny(), "state index out of range");
    for (int k : params) Require(k >= 0 && k < model_->np(), "parameter index out of range");
    StrideJacobianResult j;
    std::string message;
    bool ok = false;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      Check(yy, zz, pp);
      std::unique_ptr<StrideJacobian>& jac = exact ? exact_ : fd_;
      if (!jac) jac = std::make_unique<StrideJacobian>(*map_, exact);
      // Exact: the stride and its derivatives from one integration where the method allows
      // (dopri5), else the stride, then its sensitivities.
      if (exact) {
        jac->ApplyAndCompute(yy, zz, pp, states, params, &result_, &j);
      } else {
        map_->Apply(yy, zz, pp, &result_);
      }
      if (!result_.ok()) {
        message = "the stride from x failed (" + std::string(ToString(result_.status)) +
                  "): " + result_.message;
      } else {
        if (!exact) jac->Compute(yy, zz, pp, result_, states, params, &j);
        ok = j.ok;
        message = j.message;
      }
    }
    if (!ok) return py::make_tuple(false, message, py::none(), py::none());
    return py::make_tuple(true, message, ToArray(j.dyend), ToArray(j.doutputs));
  }

  // CPU seconds per Apply() of `n` applications timed inside C++ (std::clock: this process's CPU
  // time, which a shared machine disturbs less than wall time), for measuring the
  // binding's overhead against the C++ call in the same process (tests/python/bench_stride.py).
  double TimeApply(const Array& y, const std::optional<Array>& z, const Array& p, int n) {
    const Eigen::VectorXd yy = Vector(y, "x", model_->ny());
    const Eigen::VectorXd zz = z ? Vector(*z, "z", model_->nz()) : z_default_;
    const Eigen::VectorXd pp = Vector(p, "params", model_->np());
    Require(n >= 1, "n must be at least 1");
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    Check(yy, zz, pp);
    const std::clock_t start = std::clock();
    for (int k = 0; k < n; ++k) map_->Apply(yy, zz, pp, &result_);
    return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC / n;
  }

  std::vector<std::string> UnknownNames() const { return map_->UnknownNames(); }
  std::vector<int> Free() const { return map_->free_states(); }
  std::vector<int> Periodic() const { return map_->periodic_states(); }
  std::vector<int> Dependent() const { return map_->dependent_states(); }
  std::vector<int> Section() const { return map_->section_states(); }

 private:
  void Check(const Eigen::VectorXd& y, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const {
    Require(AllFinite(y), "x contains a NaN or infinite value; give finite numbers");
    Require(AllFinite(z), "z contains a NaN or infinite value; give finite numbers");
    Require(AllFinite(p), "params contains a NaN or infinite value; give finite numbers");
    model_->CheckParameters(p.data());
  }

  std::unique_ptr<HybridModel> model_;
  std::unique_ptr<StrideMap> map_;
  std::unique_ptr<StrideJacobian> fd_, exact_;
  Eigen::VectorXd z_default_;
  std::mutex mutex_;
  StrideResult result_;
  SimulationStatus status_ = SimulationStatus::kCompleted;
  std::string message_;
  Eigen::VectorXd y_end_, z_end_, outputs_;
  double stride_time_ = 0;
};

// A module function that may run Python models (python_model.h): an exception raised in one is
// re-raised here, after the numerical call.
template <py::tuple (*kRun)(const py::dict&)>
py::tuple Guarded(const py::dict& d) {
  return RunWithPythonModels([&] { return kRun(d); });
}

void SetUpLogging() {
  // As the command line does: hybridgait's warnings on stderr, Ceres's glog silent but for fatal
  // errors (every outcome is in the result's status and message), no glog files.
  Logger().set_level(spdlog::level::warn);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("hybridgait");
}

}  // namespace
}  // namespace hybridgait::python

PYBIND11_MODULE(_hybridgait, m) {
  using namespace hybridgait::python;
  m.doc() = "C++ core of the hybridgait package (use `import hybridgait`)";
  SetUpLogging();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hybridgait::Interrupted&) {  // a file not written after Ctrl-C
      hybridgait::SetInterruptSignal(0);
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const hybridgait::UnknownName& e) {
      Raise(Types().unknown_name, e.what());
    } catch (const hybridgait::InvalidArgument& e) {
      Raise(Types().invalid_argument, e.what());
    } catch (const hybridgait::Error& e) {
      Raise(Types().error, e.what());
    }
  });
  g_main_thread = PyThread_get_thread_ident();
  m.def("_set_exception_types", &SetExceptionTypes);
  m.def("models", &ModelDocuments,
        "Every registered model (built in, from a plugin or written in Python), as `hybridgait "
        "models --json` describes it");
  m.def("load_plugin", &LoadPluginModels, "Loads a plugin's models; returns their names");
  m.def("load_model_file", &LoadModelFileModel,
        "Registers a model file's model under its declared name; returns the name");
  m.def("load_plugin_path", &LoadPluginPathModels,
        "Loads HYBRIDGAIT_PLUGIN_PATH's plugins; returns their models' names");
  m.def("simulate", &Guarded<&Simulate>);
  m.def("find_cycle", &Guarded<&FindCycle>);
  m.def("floquet", &Guarded<&Floquet>);
  m.def("continue_branch", &Guarded<&Continue>);
  m.def("optimize", &Guarded<&Optimize>);
  m.def("curve", &Guarded<&Curve>);
  m.def("bifurcations", &Guarded<&Bifurcations>);
  m.def("study", &Guarded<&Study>);
  BindPythonModels(m);
  py::class_<PyStrideMap>(m, "StrideMap")
      .def(py::init<const py::dict&>())
      .def("apply",
           [](PyStrideMap& s, const Array& y, const std::optional<Array>& z, const Array& p) {
             return RunWithPythonModels([&] { return s.Apply(y, z, p); });
           })
      .def("jacobian",
           [](PyStrideMap& s, const Array& y, const std::optional<Array>& z, const Array& p,
              const std::vector<int>& states, const std::vector<int>& params, bool exact) {
             return RunWithPythonModels(
                 [&] { return s.Jacobian(y, z, p, states, params, exact); });
           })
      .def("time_apply",
           [](PyStrideMap& s, const Array& y, const std::optional<Array>& z, const Array& p,
              int n) { return RunWithPythonModels([&] { return s.TimeApply(y, z, p, n); }); })
      .def_property_readonly("unknown_names", &PyStrideMap::UnknownNames)
      .def_property_readonly("free_states", &PyStrideMap::Free)
      .def_property_readonly("periodic_states", &PyStrideMap::Periodic)
      .def_property_readonly("dependent_states", &PyStrideMap::Dependent)
      .def_property_readonly("section_states", &PyStrideMap::Section);
}
