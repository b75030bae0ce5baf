// hybridgait._hybridgait: the C++ half of the Python module `hybridgait` (pybind11).
//
// The module is bound to the library, not to the command line: each call fills the job layer's
// description (hybridgait/jobs/jobs.h, bifurcation_job.h, curve_job.h) from typed keyword
// arguments (numbers as numbers, names as lists, bounds as (name, lo, hi), choices by name, which
// the job layer's name tables parse), resolves it with ResolveXJob (every value checked once, with
// the command line's messages), runs it with RunXJob and writes its files with WriteXJobFiles.
// It returns the exit code the command line would give (0, or 3 for a numerical outcome), the
// `--json` document made from the result struct by XJobToJson (a result's to_dict()), and the
// result's vectors and matrices as NumPy arrays copied from the struct's Eigen values. study()
// runs the study layer's folder runner (hybridgait/study/study_folder.h). The Python package
// (python/hybridgait/_calls.py) checks the keyword arguments' types and builds the result
// objects (_results.py).
//
// Every numerical call releases the GIL. C++ exceptions become the Python exception types the
// package registers with _set_exception_types(): UnknownName -> hybridgait.UnknownNameError (a
// KeyError and ValueError), InvalidArgument -> hybridgait.InvalidArgumentError (a ValueError),
// any other hybridgait::Error -> hybridgait.Error.
#include <glog/logging.h>
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <ctime>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"
#include "hybridgait/core/log.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/plugin_loader.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/jobs/bifurcation_job.h"
#include "hybridgait/jobs/curve_job.h"
#include "hybridgait/jobs/job_fields.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/jobs/progress_lines.h"
#include "hybridgait/modelfile/model_file.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/results/cycle_json.h"
#include "hybridgait/results/simulation_json.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/sim/simulator.h"
#include "hybridgait/study/study_folder.h"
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

// An integer keyword of option `spec`; one beyond the range of long is refused as the command line
// refuses its digits ("too large").
long IntegerValue(const py::handle& value, const OptionSpec& spec) {
  const long x = PyLong_AsLong(value.ptr());
  if (x == -1 && PyErr_Occurred()) {
    PyErr_Clear();
    ParseOption(spec, py::cast<std::string>(py::str(value)));  // throws
    throw InvalidArgument("invalid value for " + spec.Flag() + ": not an integer");
  }
  return x;
}

// ---- typed keyword arguments from the Python layer (_calls.py checks their types) ----
// The few that are no job field: study()'s.
class Kwargs {
 public:
  explicit Kwargs(const py::dict& d) : d_(d) {}
  std::string Text(const char* key) const { return Given(key) ? py::cast<std::string>(d_[key]) : ""; }
  std::optional<long> Integer(const char* key, const OptionSpec& spec) const {
    if (!Given(key)) return std::nullopt;
    return IntegerValue(d_[key], spec);
  }
  bool Flag(const char* key) const { return Given(key) && py::cast<bool>(d_[key]); }

 private:
  bool Given(const char* key) const { return d_.contains(key) && !d_[key].is_none(); }
  const py::dict& d_;
};

// A number in its shortest round-trip digits, as Python's repr writes it ("0.01", "1e-05").
std::string ShortestText(double x) { return Json(x).dump(); }

// bounds: (name, lo, hi) triples, each judged as the command line judges --bounds NAME=LO:HI.
std::vector<ParameterBounds> Bounds(const py::object& triples) {
  std::vector<ParameterBounds> out;
  using Triples = std::vector<std::tuple<std::string, double, double>>;
  for (const auto& triple : py::cast<Triples>(triples)) {
    const std::string& name = std::get<0>(triple);
    const double lo = std::get<1>(triple), hi = std::get<2>(triple);
    const auto finite = [&name](double x, const char* end, const char* example) {
      Require(std::isfinite(x), [&] {
        return "invalid value '" + NumberForMessage(x) + "' for --bounds " + name + end +
               ": not finite; give a finite decimal number such as " + example;
      });
    };
    finite(lo, " (LO)", "0");
    finite(hi, " (HI)", "0.3");
    Require(lo < hi, [&] {
      // The example is an interval that passes: the two ends swapped, or one widened around LO.
      const double a = std::min(lo, hi);
      const double b = lo == hi ? a + std::max(0.1, 0.1 * std::abs(a)) : lo;
      return "invalid --bounds '" + name + "=" + ShortestText(lo) + ":" + ShortestText(hi) +
             "': LO must be below HI; give e.g. --bounds " + name + "=" + NumberForMessage(a) +
             ":" + NumberForMessage(b);
    });
    out.push_back({name, lo, hi});
  }
  return out;
}

// ---- job descriptions from keyword arguments, through the job layer's field declarations ----
// (hybridgait/jobs/job_fields.h) Every field offered to Python (kPythonField) is read from the
// keyword of its key when given (not None), typed as its declaration says; ranges are checked by
// ResolveXJob. A new job field thus needs no line here nor in the package (_calls.py reads the
// same declarations through job_fields()).
class KwargsFiller {
 public:
  explicit KwargsFiller(const py::dict& d) : d_(d) {}

  void operator()(const NumberField& f, std::optional<long>& x, OptionPlaces&) {
    if (Given(f.info)) x = IntegerValue(Value(f.info), f.spec);
  }
  void operator()(const NumberField& f, std::optional<double>& x, OptionPlaces&) {
    if (Given(f.info)) x = py::cast<double>(Value(f.info));
  }
  template <typename E>
  void operator()(const ChoiceField<E>& f, std::optional<E>& x) {
    if (Given(f.info)) x = f.table.Parse(py::cast<std::string>(Value(f.info)), f.info.key);
  }
  void operator()(const FlagField& f, bool& x) {
    if (Given(f.info)) x = py::cast<bool>(Value(f.info));
  }
  void operator()(const TextField& f, std::string& x) {
    if (Given(f.info)) x = py::cast<std::string>(Value(f.info));
  }
  void operator()(const TextField& f, std::optional<std::string>& x) {
    if (Given(f.info)) x = py::cast<std::string>(Value(f.info));
  }
  void operator()(const NamesField& f, std::vector<std::string>& x) {
    if (Given(f.info)) x = py::cast<std::vector<std::string>>(Value(f.info));
  }
  void operator()(const BoundsField& f, std::vector<ParameterBounds>& x) {
    if (Given(f.info)) x = Bounds(Value(f.info));
  }
  // The curve's start: the value of the second parameter, `with`.
  void operator()(const NearField& f, std::optional<CurveNear>& near, const std::string& with) {
    if (Given(f.info)) near = CurveNear{with, py::cast<double>(Value(f.info))};
  }
  void operator()(const GroupField&, ModelInputOptions& m) { VisitFields(m, *this); }
  void operator()(const GroupField&, IntegratorFlags& i) { VisitFields(i, *this); }
  void operator()(const ModelField& f, std::string& x) {
    if (Given(f.info)) x = py::cast<std::string>(Value(f.info));
  }
  // (name, value) pairs: set, init.
  void operator()(const AssignmentsField& f, std::vector<std::string>&,
                  std::vector<std::pair<std::string, double>>& values) {
    using Pairs = std::vector<std::pair<std::string, double>>;
    if (Given(f.info)) values = py::cast<Pairs>(Value(f.info));
  }

 private:
  bool Given(const FieldInfo& info) const {
    return info.On(kPythonField) && d_.contains(info.key) && !d_[info.key].is_none();
  }
  py::object Value(const FieldInfo& info) const { return d_[info.key]; }
  const py::dict& d_;
};

template <typename Job>
Job JobFromKwargs(const py::dict& d) {
  Job job;
  KwargsFiller filler(d);
  VisitFields(job, filler);
  return job;
}

// What job_fields() lists: every Python field's key and the kind of value it takes.
class FieldKinds {
 public:
  py::list fields;

  void operator()(const NumberField& f, const std::optional<long>&, const OptionPlaces&) {
    Add(f.info, "integer");
  }
  void operator()(const NumberField& f, const std::optional<double>&, const OptionPlaces&) {
    Add(f.info, "real");
  }
  template <typename E>
  void operator()(const ChoiceField<E>& f, const std::optional<E>&) { Add(f.info, "choice"); }
  void operator()(const FlagField& f, const bool&) { Add(f.info, "flag"); }
  void operator()(const TextField& f, const std::string&) { Add(f.info, "text"); }
  void operator()(const TextField& f, const std::optional<std::string>&) { Add(f.info, "text"); }
  void operator()(const NamesField& f, const std::vector<std::string>&) { Add(f.info, "names"); }
  void operator()(const BoundsField& f, const std::vector<ParameterBounds>&) {
    Add(f.info, "bounds");
  }
  void operator()(const NearField& f, const std::optional<CurveNear>&, const std::string&) {
    Add(f.info, "real");
  }
  void operator()(const GroupField&, const ModelInputOptions& m) { VisitFields(m, *this); }
  void operator()(const GroupField&, const IntegratorFlags& i) { VisitFields(i, *this); }
  void operator()(const ModelField& f, const std::string&) { Add(f.info, "model"); }
  void operator()(const AssignmentsField& f, const std::vector<std::string>&,
                  const std::vector<std::pair<std::string, double>>&) {
    Add(f.info, "assignments");
  }

 private:
  void Add(const FieldInfo& info, const char* kind) {
    if (info.On(kPythonField)) fields.append(py::make_tuple(info.key, kind));
  }
};

template <typename Job>
py::list FieldsOf() {
  const Job job;
  FieldKinds kinds;
  VisitFields(job, kinds);
  return kinds.fields;
}

// The Python fields of a job kind ("simulate", "find_cycle", "continue", "curve",
// "bifurcations", "optimize", and floquet()'s and the Model stride methods': "floquet",
// "stride_map"), in --help order: [(key, kind)], kind one of "integer", "real", "choice", "flag",
// "text", "names", "bounds", "model", "assignments".
py::list JobFields(const std::string& kind) {
  if (kind == "simulate") return FieldsOf<SimulateJob>();
  if (kind == "find_cycle") return FieldsOf<FindCycleJob>();
  if (kind == "continue") return FieldsOf<ContinueJob>();
  if (kind == "curve") return FieldsOf<CurveJob>();
  if (kind == "bifurcations") return FieldsOf<BifurcationsJob>();
  if (kind == "optimize") return FieldsOf<OptimizeJob>();
  if (kind == "floquet") return FieldsOf<FloquetJob>();
  if (kind == "stride_map") return FieldsOf<StrideMapJob>();
  throw InvalidArgument("no job kind '" + kind + "'");
}

constexpr int kExitSuccess = 0;
constexpr int kExitNumerical = 3;  // the command line's exit status of a numerical outcome
int ExitCode(bool succeeded) { return succeeded ? kExitSuccess : kExitNumerical; }

// ---- arrays ----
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

py::array_t<std::complex<double>> ToArray(const std::vector<FloquetMultiplier>& multipliers) {
  py::array_t<std::complex<double>> out(static_cast<py::ssize_t>(multipliers.size()));
  for (size_t i = 0; i < multipliers.size(); ++i) out.mutable_data()[i] = multipliers[i].value;
  return out;
}

// Points x multipliers (complex); NaN (+0i) where a point has fewer (or none).
py::array_t<std::complex<double>> MultiplierMatrix(const std::vector<BranchPoint>& points) {
  Eigen::Index k = 0;
  for (const BranchPoint& p : points) k = std::max(k, p.multipliers.size());
  const auto n = static_cast<py::ssize_t>(points.size());
  py::array_t<std::complex<double>> out({n, static_cast<py::ssize_t>(k)});
  auto v = out.mutable_unchecked<2>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::VectorXcd& mu = points[static_cast<size_t>(i)].multipliers;
    for (Eigen::Index j = 0; j < k; ++j) {
      v(i, j) = j < mu.size() ? mu[j] : std::complex<double>(nan, 0);
    }
  }
  return out;
}

py::dict FloquetArrays(const FloquetResult& f) {
  py::dict d;
  d["multipliers"] = ToArray(f.multipliers);
  if (f.monodromy.size() > 0) d["monodromy"] = ToArray(Eigen::MatrixXd(f.monodromy));
  return d;
}

py::dict CycleArrays(const CycleResult& c) {
  py::dict d;
  d["state"] = ToArray(c.state);
  d["discrete_state"] = ToArray(c.discrete_state);
  d["unknowns"] = ToArray(c.unknowns);
  d["floquet"] = c.floquet_computed ? py::object(FloquetArrays(c.floquet)) : py::none();
  return d;
}

// A branch's values (points), states (points x states), unknowns, outputs and multipliers.
py::dict BranchArrays(const Branch& b) {
  const auto n = static_cast<Eigen::Index>(b.points.size());
  const auto columns = [&](Eigen::Index cols, auto row) {
    Eigen::MatrixXd m =
        Eigen::MatrixXd::Constant(n, cols, std::numeric_limits<double>::quiet_NaN());
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::VectorXd& v = row(b.points[static_cast<size_t>(i)]);
      if (v.size() == cols) m.row(i) = v.transpose();  // else NaN, as the document's nulls
    }
    return ToArray(m);
  };
  Eigen::VectorXd values(n);
  for (Eigen::Index i = 0; i < n; ++i) values[i] = b.points[static_cast<size_t>(i)].parameter;
  py::dict d;
  d["values"] = ToArray(values);
  using Row = const Eigen::VectorXd&;
  d["states"] = columns(static_cast<Eigen::Index>(b.state_names.size()),
                        [](const BranchPoint& p) -> Row { return p.data.state; });
  d["unknowns"] = columns(static_cast<Eigen::Index>(b.unknown_names.size()),
                          [](const BranchPoint& p) -> Row { return p.x; });
  d["outputs"] = columns(static_cast<Eigen::Index>(b.output_names.size()),
                         [](const BranchPoint& p) -> Row { return p.data.outputs; });
  d["multipliers"] = MultiplierMatrix(b.points);
  return d;
}

// Runs `run` without the GIL (Ctrl-C stops it, LongCall) and returns its value.
template <typename Run>
auto WithoutGil(Run run) {
  LongCall call;
  auto r = run();
  call.End();
  return r;
}

py::tuple Simulate(const py::dict& d) {
  ResolvedSimulateJob resolved = ResolveSimulateJob(JobFromKwargs<SimulateJob>(d), Models());
  const std::vector<std::string> columns = SampleColumns(*resolved.in.model);
  const bool sampled = resolved.options.output_interval > 0;
  SamplesReport written;
  const SimulateJobResult r = WithoutGil([&] {
    SimulateJobResult result = RunSimulateJob(std::move(resolved));
    written = WriteSimulateJobFiles(result);
    return result;
  });
  py::dict arrays;
  arrays["initial_state"] = ToArray(r.job.in.y0);
  arrays["initial_discrete_state"] = ToArray(r.job.in.z0);
  arrays["final_state"] = ToArray(r.simulation.y_final);
  arrays["final_discrete_state"] = ToArray(r.simulation.z_final);
  arrays["samples"] =
      sampled ? py::object(ToArray(SampleMatrix(r.simulation.samples))) : py::none();
  arrays["columns"] = columns;
  return py::make_tuple(ExitCode(SimulateJobSucceeded(r)),
                        ToPython(SimulateJobToJson(r, written)), arrays);
}

py::tuple FindCycle(const py::dict& d) {
  ResolvedFindCycleJob resolved = ResolveFindCycleJob(JobFromKwargs<FindCycleJob>(d), Models());
  const FindCycleJobResult r = WithoutGil([&] { return RunFindCycleJob(std::move(resolved)); });
  return py::make_tuple(ExitCode(FindCycleJobSucceeded(r)), ToPython(FindCycleJobToJson(r)),
                        CycleArrays(r.cycle));
}

// Floquet multipliers at a given state (no search): the stride map of find-cycle's options,
// ComputeFloquet, FloquetToJson.
py::tuple Floquet(const py::dict& d) {
  const FloquetJob job = JobFromKwargs<FloquetJob>(d);
  const ModelInputs in = ResolveModelInputs(job.map.model, Models());
  const StrideMapOptions map_options = ResolveStrideMapJob(job.map);
  const FloquetOptions options = ResolveFloquetOptions(job);
  StrideMap map(*in.model, map_options);
  const FloquetResult f =
      WithoutGil([&] { return ComputeFloquet(map, in.y0, in.z0, in.p, options); });
  return py::make_tuple(ExitCode(f.ok()), ToPython(FloquetToJson(f)), FloquetArrays(f));
}

py::tuple Continue(const py::dict& d) {
  ResolvedContinueJob resolved = ResolveContinueJob(JobFromKwargs<ContinueJob>(d), Models());
  const ContinueJobResult r = WithoutGil([&] {
    ContinueJobResult result = RunContinueJob(std::move(resolved));
    WriteContinueJobFiles(result);
    return result;
  });
  return py::make_tuple(ExitCode(ContinueJobSucceeded(r)), ToPython(ContinueJobToJson(r)),
                        BranchArrays(r.document.branch));
}

py::tuple Curve(const py::dict& d) {
  ResolvedCurveJob resolved = ResolveCurveJob(JobFromKwargs<CurveJob>(d), Models());
  const CurveJobResult r = WithoutGil([&] {
    CurveJobResult result = RunCurveJob(std::move(resolved));
    WriteCurveJobFiles(result);
    return result;
  });
  return py::make_tuple(ExitCode(CurveJobSucceeded(r)), ToPython(CurveJobToJson(r)), py::dict());
}

py::tuple Bifurcations(const py::dict& d) {
  ResolvedBifurcationsJob resolved =
      ResolveBifurcationsJob(JobFromKwargs<BifurcationsJob>(d), Models());
  const BifurcationsJobResult r = WithoutGil([&] {
    BifurcationsJobResult result = RunBifurcationsJob(std::move(resolved));
    WriteBifurcationsJobFiles(result);
    return result;
  });
  return py::make_tuple(ExitCode(BifurcationsJobSucceeded(r)),
                        ToPython(BifurcationsJobToJson(r)), py::dict());
}

// `quiet` (not a job field): no progress lines on stderr.
py::tuple Optimize(const py::dict& d) {
  ResolvedOptimizeJob resolved = ResolveOptimizeJob(JobFromKwargs<OptimizeJob>(d), Models());
  const bool quiet = d.contains("quiet") && py::cast<bool>(d["quiet"]);
  const OptimizeCallback progress =
      quiet ? OptimizeCallback{} : OptimizeProgressLines(resolved.options.objective);
  const OptimizeJobResult r =
      WithoutGil([&] { return RunOptimizeJob(std::move(resolved), progress); });
  py::dict arrays;
  arrays["values"] = ToArray(r.optimize.final_values);
  arrays["start_values"] = ToArray(r.optimize.start_values);
  arrays["cycle"] = CycleArrays(r.optimize.cycle);
  return py::make_tuple(ExitCode(OptimizeJobSucceeded(r)), ToPython(OptimizeJobToJson(r)),
                        arrays);
}

py::tuple Study(const py::dict& d) {
  const Kwargs a(d);
  StudyFolderOptions o;
  o.out = a.Text("out");
  o.threads = a.Integer("threads", option::kThreads);
  o.quiet = a.Flag("quiet");
  o.resume = a.Flag("resume");
  const std::string file = a.Text("file");
  const StudyFolderResult r = WithoutGil([&] { return RunStudyFolder(file, &Models(), o); });
  return py::make_tuple(ExitCode(r.outcome.status == StudyStatus::kOk),
                        ToPython(r.outcome.summary), py::dict());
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

// The stride map of one model with fixed options, for stride-by-stride work from Python (a
// user's Newton iteration, optimizer or analysis). Calls from several threads are serialized on
// the object's mutex (each Python thread may also make its own map).
class PyStrideMap {
 public:
  explicit PyStrideMap(const py::dict& d) {
    const StrideMapJob job = JobFromKwargs<StrideMapJob>(d);
    model_ = Models().Create(job.model.model);
    map_ = std::make_unique<StrideMap>(*model_, ResolveStrideMapJob(job));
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
  m.def("job_fields", &JobFields,
        "The Python keyword arguments of a job kind: [(key, kind)] (hybridgait/jobs/job_fields.h)");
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
