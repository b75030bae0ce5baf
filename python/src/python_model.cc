#include "python_model.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/model.h"

namespace py = pybind11;

namespace hybridgait::python {

// ---- the stored exception of one numerical call (GIL-protected, but for the flag) ----
// Each call from Python that may run Python models (PythonModelCall) has its own: the models an
// analysis makes during that call store their first exception there, and from then on return NaN
// without calling Python, so that this analysis stops at once while the others running at the
// same time (other Python threads) go on. A model made outside any call (e.g. the stride map of
// Model.stride_map, made once and used by later calls) stores into the process's own state,
// which every call re-raises from.
struct CallState {
  py::object type, value, trace;
  // Set once an exception is stored: the models return NaN without calling Python. Read without
  // the GIL.
  std::atomic<bool> failed{false};
  // False once the call is over: a model kept beyond its call (none is, today) then reports to
  // the process's state, so that its exception is not lost with the call's.
  std::atomic<bool> open{true};

  CallState() = default;
  CallState(const CallState&) = delete;
  CallState& operator=(const CallState&) = delete;
  // The last owner may be a model freed without the GIL, holding an exception never raised.
  ~CallState() {
    if (!type && !value && !trace) return;
    if (!Py_IsInitialized()) {  // the interpreter is gone: nothing to free
      type.release();
      value.release();
      trace.release();
      return;
    }
    const PyGILState_STATE gil = PyGILState_Ensure();
    type = py::object();
    value = py::object();
    trace = py::object();
    PyGILState_Release(gil);
  }

  void Store(py::error_already_set& e) {
    if (!type) {
      type = e.type();
      value = e.value();
      trace = e.trace();
    }
    failed.store(true, std::memory_order_relaxed);
  }
  void Clear() {
    type = py::object();
    value = py::object();
    trace = py::object();
    failed.store(false, std::memory_order_relaxed);
  }
  // Throws the stored exception (and clears it), if there is one.
  void Raise() {
    if (!type) return;
    failed.store(false, std::memory_order_relaxed);
    PyErr_Restore(type.release().ptr(), value.release().ptr(), trace.release().ptr());
    throw py::error_already_set();
  }
};

namespace {


// The process's state, for models made outside a call.
const std::shared_ptr<CallState>& ProcessState() {
  // Never destroyed: may outlive the interpreter.
  static auto* s = new std::shared_ptr<CallState>(std::make_shared<CallState>());
  return *s;
}
// The call this thread is in (null outside one); models made on this thread report to it.
thread_local std::shared_ptr<CallState> t_call;
int g_calls = 0;  // PythonModelCall objects alive (GIL-protected)

std::shared_ptr<CallState> StateForNewModel() { return t_call ? t_call : ProcessState(); }

// ---- the GIL around a callback ----
// A thread that Python did not start (a sweep's worker) gets a Python thread state on its first
// callback and keeps it until the thread ends, instead of one made and deleted around every
// callback (PyGILState_Ensure alone would do that).
struct AdoptedThread {
  PyThreadState* state = nullptr;
  bool checked = false;
  ~AdoptedThread() {
    if (state == nullptr || !Py_IsInitialized()) return;
    PyEval_RestoreThread(state);
    PyThreadState_Clear(state);
    PyThreadState_DeleteCurrent();
  }
};

void AdoptThread() {
  thread_local AdoptedThread adopted;
  if (adopted.checked) return;
  adopted.checked = true;
  if (PyGILState_GetThisThreadState() != nullptr) return;  // a Python thread
  PyGILState_Ensure();  // the thread's state, with a count that keeps it past each Release
  adopted.state = PyEval_SaveThread();
}

class Gil {
 public:
  Gil() {
    AdoptThread();
    state_ = PyGILState_Ensure();
  }
  ~Gil() { PyGILState_Release(state_); }
  Gil(const Gil&) = delete;
  Gil& operator=(const Gil&) = delete;

 private:
  PyGILState_STATE state_;
};

// ---- the declaration ----
struct Definition {
  std::string name, description;
  Layout y, z, p;
  std::vector<EventSpec> events;
  SectionSpec section;
  std::vector<OutputSpec> outputs;
  std::vector<int> sum_outputs;  // indices in outputs() of the values stride_outputs returns
  std::string state_names, event_names;  // for messages
  py::object instance;
  // The user's callables; null where the model does not define them.
  py::object flow, guards, active, jump, complete, stride_outputs;
  py::object flow_jacobian, event_gradient, jump_jacobian, complete_jacobian;
  py::object invalid_argument, numerical_failure;  // hybridgait's exception types

  Definition() = default;
  Definition(const Definition&) = delete;
  Definition& operator=(const Definition&) = delete;
  ~Definition() {
    py::object* objects[] = {&instance, &flow, &guards, &active, &jump, &complete,
                             &stride_outputs, &flow_jacobian, &event_gradient, &jump_jacobian,
                             &complete_jacobian, &invalid_argument, &numerical_failure};
    if (!Py_IsInitialized()) {
      for (py::object* o : objects) o->release();  // the interpreter is gone: nothing to free
      return;
    }
    Gil gil;
    for (py::object* o : objects) *o = py::object();
  }
};

// A float64 array handed to user code as an argument, reused from call to call: refilled in
// place unless user code kept a reference to it (or another thread's call is using it), in which
// case a new one replaces it. GIL held. A copy rather than a view of the integrator's buffer: a
// view would dangle once the call returns if user code kept it, and copying ny doubles costs
// nothing next to the call into Python.
// Made empty (no Python object) so that a model can be made without the GIL.
class ArgArray {
 public:
  PyObject* Fill(const double* x, int n) {
    if (!a_ || a_.ref_count() != 1) {
      py::array_t<double> a(n);
      data_ = a.mutable_data();
      a_ = std::move(a);
    }
    if (n > 0) std::memcpy(data_, x, sizeof(double) * static_cast<size_t>(n));
    return a_.ptr();
  }
  void Release() {
    a_ = py::object();
    data_ = nullptr;
  }
  bool empty() const { return !a_; }

 private:
  py::object a_;
  double* data_ = nullptr;
};

using ReadArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string ShapeText(const py::handle& r) {
  if (r.is_none()) return "None";
  if (py::isinstance<py::array>(r)) {
    const auto a = py::reinterpret_borrow<py::array>(r);
    std::string s = "shape (";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }
  const ReadArray a = ReadArray::ensure(r);
  if (!a) return "a " + py::str(r.attr("__class__").attr("__name__")).cast<std::string>();
  return ShapeText(a);
}

// Fills `out` with NaN.
void Nan(double* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = std::numeric_limits<double>::quiet_NaN();
}

class PythonModel final : public HybridModel {
 public:
  explicit PythonModel(std::shared_ptr<const Definition> d)
      : HybridModel(d->name, d->description, d->y, d->z, d->p, d->events, d->section,
                    d->outputs),
        d_(std::move(d)),
        state_(StateForNewModel()) {}

  ~PythonModel() override {
    bool any = false;
    for (const ArgArray& a : args_) any = any || !a.empty();
    if (!any || !Py_IsInitialized()) return;
    Gil gil;
    for (ArgArray& a : args_) a.Release();
  }

  void FlowMap(double t, const double* y, const double* z, const double* p,
               double* dydt) const override {
    if (!Call([&] { Flow(t, y, z, p, dydt); })) Nan(dydt, ny());
  }

  void EventFunctions(double t, const double* y, const double* z, const double* p,
                      double* g) const override {
    if (!Call([&] { Guards(t, y, z, p, g); })) Nan(g, ne());
  }

  bool EventActive(int event, double t, const double* y, const double* z,
                   const double* p) const override {
    if (!d_->active) return true;
    bool active = false;
    Call([&] {
      const py::int_ e(event);
      const py::float_ tt(t);
      const py::object r = Invoke(d_->active, {e.ptr(), tt.ptr(), Y(y), Z(z), P(p)});
      const int b = PyObject_IsTrue(r.ptr());
      if (b < 0) throw py::error_already_set();
      active = b != 0;
    });
    return active;
  }

  bool JumpMap(int event, double t, const double* y_minus, const double* z_minus,
               const double* p, double* y_plus, double* z_plus) const override {
    bool ends = false;
    if (!Call([&] { ends = Jump(event, t, y_minus, z_minus, p, y_plus, z_plus); })) {
      Nan(y_plus, ny());
      Nan(z_plus, nz());
    }
    return ends;
  }

  void CompleteSection(const double* y_in, const double* z, const double* p,
                       double* y_out) const override {
    if (!d_->complete) {
      if (y_out != y_in) std::memmove(y_out, y_in, sizeof(double) * static_cast<size_t>(ny()));
      return;
    }
    if (!Call([&] { Complete(y_in, z, p, y_out); })) Nan(y_out, ny());
  }

  void FlowJacobian(double t, const double* y, const double* z, const double* p, double* dydt,
                    double* dfdy) const override {
    const bool ok = Call([&] {
      if (!d_->flow_jacobian) {
        Missing("flow_jacobian(t, y, z, p)", "d flow / d y");
      }
      Flow(t, y, z, p, dydt);
      const py::float_ tt(t);
      ReadMatrix(Invoke(d_->flow_jacobian, {tt.ptr(), Y(y), Z(z), P(p)}), dfdy,
                 "flow_jacobian(t, y, z, p)");
    });
    if (!ok) {
      Nan(dydt, ny());
      Nan(dfdy, ny() * ny());
    }
  }

  void EventGradient(int event, double t, const double* y, const double* z, const double* p,
                     double* g, double* dgdy) const override {
    const bool ok = Call([&] {
      std::vector<double>& gv = Scratch(0, ne());
      Guards(t, y, z, p, gv.data());
      *g = gv[static_cast<size_t>(event)];
      if (d_->event_gradient) {
        const py::int_ e(event);
        const py::float_ tt(t);
        Read(Invoke(d_->event_gradient, {e.ptr(), tt.ptr(), Y(y), Z(z), P(p)}), ny(), dgdy,
             "event_gradient(event, t, y, z, p)", "continuous state");
        Finite(dgdy, ny(), "event_gradient(event, t, y, z, p)", t);
        return;
      }
      // Differences of the guards (the simulator needs the gradient's sign where an event sits
      // on its guard at a restart; exact derivatives come from event_gradient).
      Differentiate(y, ne(), [&](const double* yh, double* out) { Guards(t, yh, z, p, out); },
                    [&](int j, const double* column) { dgdy[j] = column[event]; });
    });
    if (!ok) {
      *g = std::numeric_limits<double>::quiet_NaN();
      Nan(dgdy, ny());
    }
  }

  bool JumpJacobian(int event, double t, const double* y_minus, const double* z_minus,
                    const double* p, double* y_plus, double* z_plus,
                    double* dyplus_dyminus) const override {
    bool ends = false;
    const bool ok = Call([&] {
      if (!d_->jump_jacobian) {
        Missing("jump_jacobian(event, t, y_minus, z_minus, p)", "d y_plus / d y_minus");
      }
      ends = Jump(event, t, y_minus, z_minus, p, y_plus, z_plus);
      const py::int_ e(event);
      const py::float_ tt(t);
      ReadMatrix(Invoke(d_->jump_jacobian, {e.ptr(), tt.ptr(), Y(y_minus), Z(z_minus), P(p)}),
                 dyplus_dyminus, "jump_jacobian(event, t, y_minus, z_minus, p)");
    });
    if (!ok) {
      Nan(y_plus, ny());
      Nan(z_plus, nz());
      Nan(dyplus_dyminus, ny() * ny());
    }
    return ends;
  }

  void CompleteSectionJacobian(const double* y_in, const double* z, const double* p,
                               double* y_out, double* dyout_dyin) const override {
    const int n = ny();
    if (!d_->complete) {  // the identity
      if (y_out != y_in) std::memmove(y_out, y_in, sizeof(double) * static_cast<size_t>(n));
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) dyout_dyin[i + j * n] = i == j ? 1.0 : 0.0;
      }
      return;
    }
    const bool ok = Call([&] {
      std::vector<double>& y0 = Scratch(1, n);
      std::memcpy(y0.data(), y_in, sizeof(double) * static_cast<size_t>(n));
      Complete(y0.data(), z, p, y_out);
      if (d_->complete_jacobian) {
        ReadMatrix(Invoke(d_->complete_jacobian, {Y(y0.data()), Z(z), P(p)}), dyout_dyin,
                   "complete_section_jacobian(y, z, p)");
        return;
      }
      // Differences (documented: complete_section_jacobian makes it exact).
      Differentiate(y0.data(), n, [&](const double* yh, double* out) { Complete(yh, z, p, out); },
                    [&](int j, const double* column) {
                      for (int i = 0; i < n; ++i) dyout_dyin[i + j * n] = column[i];
                    });
    });
    if (!ok) {
      Nan(y_out, n);
      Nan(dyout_dyin, n * n);
    }
  }

  void StrideOutputs(const StrideEnds& s, double* values) const override {
    if (!d_->stride_outputs) return;
    const bool ok = Call([&] {
      const py::float_ duration(s.duration);
      const py::object r = Invoke(
          d_->stride_outputs,
          {Y(s.y_start), Z(s.z_start), Arg(3, s.y_minus, ny()), Arg(4, s.z_minus, nz()),
           Arg(5, s.y_end, ny()), Arg(6, s.z_end, nz()), P(s.p), duration.ptr()});
      const char* what =
          "stride_outputs(y_start, z_start, y_minus, z_minus, y_end, z_end, p, duration)";
      const int n = static_cast<int>(d_->sum_outputs.size());
      const ReadArray a = ReadArray::ensure(r);
      if (!a || a.ndim() != 1 || a.shape(0) != n) ShapeError(r, what, n, "summed stride output");
      for (int i = 0; i < n; ++i) values[d_->sum_outputs[static_cast<size_t>(i)]] = a.data()[i];
      Finite(a.data(), n, what, s.duration);
    });
    if (!ok) {
      for (int k : d_->sum_outputs) values[k] = std::numeric_limits<double>::quiet_NaN();
    }
  }

 private:
  // Relative step of the fourth-order central differences: the fifth root of the machine
  // epsilon, which balances truncation (h^4) against round-off (eps / h).
  static constexpr double kStep = 7.4009597974140505e-04;

  // d f / d y at y (ny states) for f with m values, column by column: emit(j, column) receives
  // d f / d y_j from the fourth-order central difference, (8 (f(y + h) - f(y - h)) - (f(y + 2h)
  // - f(y - 2h))) / (12 h), relative error about 1e-12 for a smooth f. GIL held.
  template <typename F, typename Emit>
  void Differentiate(const double* y, int m, F&& f, Emit&& emit) const {
    std::vector<double>& yh = Scratch(4, ny());
    std::vector<double>& v = Scratch(5, 5 * m);
    double* const column = v.data() + 4 * m;
    std::memcpy(yh.data(), y, sizeof(double) * static_cast<size_t>(ny()));
    for (int j = 0; j < ny(); ++j) {
      const auto k = static_cast<size_t>(j);
      const double h = kStep * std::max(1.0, std::abs(y[j]));
      const double steps[4] = {h, -h, 2 * h, -2 * h};
      for (int s = 0; s < 4; ++s) {
        yh[k] = y[j] + steps[s];
        f(yh.data(), v.data() + s * m);
      }
      yh[k] = y[j];
      for (int i = 0; i < m; ++i) {
        column[i] = (8 * (v[static_cast<size_t>(i)] - v[static_cast<size_t>(m + i)]) -
                     (v[static_cast<size_t>(2 * m + i)] - v[static_cast<size_t>(3 * m + i)])) /
                    (12 * h);
      }
      emit(j, column);
    }
  }

  // Runs `body` with the GIL; false if a Python model failed before (body does not run) or if
  // body raised (the exception is stored).
  template <typename Body>
  bool Call(Body&& body) const {
    CallState& state =
        state_->open.load(std::memory_order_relaxed) ? *state_ : *ProcessState();
    if (state.failed.load(std::memory_order_relaxed)) return false;
    Gil gil;
    try {
      body();
      return true;
    } catch (py::error_already_set& e) {
      state.Store(e);
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
      py::error_already_set err;
      state.Store(err);
    }
    return false;
  }

  static py::object Invoke(const py::object& f, std::initializer_list<PyObject*> args) {
    PyObject* r = PyObject_Vectorcall(f.ptr(), args.begin(), args.size(), nullptr);
    if (r == nullptr) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(r);
  }

  PyObject* Arg(int slot, const double* x, int n) const {
    return args_[static_cast<size_t>(slot)].Fill(x, n);
  }
  PyObject* Y(const double* y) const { return Arg(0, y, ny()); }
  PyObject* Z(const double* z) const { return Arg(1, z, nz()); }
  PyObject* P(const double* p) const { return Arg(2, p, np()); }

  // Per-thread scratch vectors (grown once, then reused): a model serves several threads.
  static std::vector<double>& Scratch(int slot, int n) {
    thread_local std::vector<double> scratch[6];
    std::vector<double>& v = scratch[slot];
    if (static_cast<int>(v.size()) < n) v.resize(static_cast<size_t>(n));
    return v;
  }

  [[noreturn]] void Raise(const py::object& type, const std::string& message) const {
    PyErr_SetString(type.ptr(), message.c_str());
    throw py::error_already_set();
  }

  [[noreturn]] void ShapeError(const py::handle& r, const char* what, int n,
                               const char* per) const {
    std::string names = per;
    if (std::strcmp(per, "continuous state") == 0) names += " (" + d_->state_names + ")";
    if (std::strcmp(per, "event") == 0) names += " (" + d_->event_names + ")";
    Raise(d_->invalid_argument, "model '" + d_->name + "': " + what + " returned " +
                                    ShapeText(r) + "; expected a float array of shape (" +
                                    std::to_string(n) + ",), one value per " + names);
  }

  [[noreturn]] void Missing(const char* what, const char* matrix) const {
    Raise(d_->invalid_argument,
          "model '" + d_->name + "' defines no " + what + ", which exact derivatives need "
          "(floquet='exact', exact stride Jacobians, optimize, method='bdf'): define it (the " +
          matrix + " matrix, shape (ny, ny)) or use floquet='fd' and method 'adams' or 'dopri5'");
  }

  // A non-finite value from user code outside the flow and the jump map (which the simulator
  // checks itself): a numerical failure.
  void Finite(const double* v, int n, const char* what, double t) const {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(v[i])) {
        char at[48] = "";
        if (!std::isnan(t)) std::snprintf(at, sizeof(at), " near t = %.9g", t);
        const py::object e = d_->numerical_failure(
            "non_finite_state", "model '" + d_->name + "': " + what +
                                    " returned a non-finite value (entry " + std::to_string(i) +
                                    ")" + at);
        PyErr_SetObject(d_->numerical_failure.ptr(), e.ptr());
        throw py::error_already_set();
      }
    }
  }

  void Read(const py::object& r, int n, double* out, const char* what, const char* per) const {
    const ReadArray a = ReadArray::ensure(r);
    if (!a || a.ndim() != 1 || a.shape(0) != n) ShapeError(r, what, n, per);
    if (n > 0) std::memcpy(out, a.data(), sizeof(double) * static_cast<size_t>(n));
  }

  // An (ny, ny) matrix (row i: derivatives of entry i) into column-major `out`.
  void ReadMatrix(const py::object& r, double* out, const char* what) const {
    const int n = ny();
    const ReadArray a = ReadArray::ensure(r);
    if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != n) {
      Raise(d_->invalid_argument, "model '" + d_->name + "': " + what + " returned " +
                                      ShapeText(r) + "; expected a float array of shape (" +
                                      std::to_string(n) + ", " + std::to_string(n) +
                                      "): row i holds the derivatives of entry i by each "
                                      "continuous state (" + d_->state_names + ")");
    }
    const double* v = a.data();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) out[i + j * n] = v[i * n + j];
    }
    Finite(out, n * n, what, std::numeric_limits<double>::quiet_NaN());
  }

  // ---- the callbacks, GIL held; they throw py::error_already_set ----
  void Flow(double t, const double* y, const double* z, const double* p, double* dydt) const {
    const py::float_ tt(t);
    Read(Invoke(d_->flow, {tt.ptr(), Y(y), Z(z), P(p)}), ny(), dydt, "flow(t, y, z, p)",
         "continuous state");
  }

  void Guards(double t, const double* y, const double* z, const double* p, double* g) const {
    const py::float_ tt(t);
    Read(Invoke(d_->guards, {tt.ptr(), Y(y), Z(z), P(p)}), ne(), g, "events(t, y, z, p)",
         "event");
    Finite(g, ne(), "events(t, y, z, p)", t);
  }

  bool Jump(int event, double t, const double* y_minus, const double* z_minus, const double* p,
            double* y_plus, double* z_plus) const {
    const char* what = "jump(event, t, y_minus, z_minus, p)";
    const py::int_ e(event);
    const py::float_ tt(t);
    const py::object r = Invoke(d_->jump, {e.ptr(), tt.ptr(), Y(y_minus), Z(z_minus), P(p)});
    if (!py::isinstance<py::tuple>(r) || py::len(r) != 3) {
      Raise(d_->invalid_argument, "model '" + d_->name + "': " + what + " returned " +
                                      ShapeText(r) +
                                      "; expected a tuple (y_plus, z_plus, ends_stride)");
    }
    const auto tuple = py::reinterpret_borrow<py::tuple>(r);
    const auto item = [&](size_t k) { return py::object(tuple[k]); };
    Read(item(0), ny(), y_plus, "jump(event, t, y_minus, z_minus, p) (its y_plus)",
         "continuous state");
    const py::object zp = item(1);
    if (!(zp.is_none() && nz() == 0)) {
      Read(zp, nz(), z_plus, "jump(event, t, y_minus, z_minus, p) (its z_plus)",
           "discrete state");
    }
    const int b = PyObject_IsTrue(item(2).ptr());
    if (b < 0) throw py::error_already_set();
    return b != 0;
  }

  void Complete(const double* y_in, const double* z, const double* p, double* y_out) const {
    const char* what = "complete_section(y, z, p)";
    Read(Invoke(d_->complete, {Y(y_in), Z(z), P(p)}), ny(), y_out, what, "continuous state");
    Finite(y_out, ny(), what, std::numeric_limits<double>::quiet_NaN());
  }

  std::shared_ptr<const Definition> d_;
  std::shared_ptr<CallState> state_;  // where this model's first exception goes
  mutable ArgArray args_[7];  // y, z, p, and the stride's y_minus, z_minus, y_end, z_end
};

// ---- registration ----
std::set<std::string>& Registered() {  // names of the Python models registered (GIL-protected)
  static auto* names = new std::set<std::string>();
  return *names;
}

Variable ToVariable(const py::handle& h) {
  const py::dict d = py::reinterpret_borrow<py::dict>(h);
  Variable v;
  v.name = d["name"].cast<std::string>();
  v.unit = d["unit"].cast<std::string>();
  v.default_value = d["default"].cast<double>();
  v.description = d["description"].cast<std::string>();
  v.lower = d["lower"].cast<double>();
  v.upper = d["upper"].cast<double>();
  v.lower_open = d["lower_open"].cast<bool>();
  v.upper_open = d["upper_open"].cast<bool>();
  return v;
}

Layout ToLayout(const char* kind, const py::handle& list) {
  std::vector<Variable> vars;
  for (const py::handle& h : list) vars.push_back(ToVariable(h));
  return Layout(kind, std::move(vars));
}

py::object Callable(const py::dict& spec, const char* key) {
  if (!spec.contains(key) || spec[key].is_none()) return py::object();
  return spec[key];
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

void RegisterPythonModel(const py::object& instance, const py::dict& spec) {
  auto d = std::make_shared<Definition>();
  d->name = spec["name"].cast<std::string>();
  d->description = spec["description"].cast<std::string>();
  d->y = ToLayout("continuous state", spec["states"]);
  d->z = ToLayout("discrete state", spec["discrete_states"]);
  d->p = ToLayout("parameter", spec["parameters"]);
  for (const py::handle& h : spec["events"]) {
    const py::dict e = py::reinterpret_borrow<py::dict>(h);
    d->events.push_back({e["name"].cast<std::string>(),
                         static_cast<Direction>(e["direction"].cast<int>()),
                         e["priority"].cast<int>(), e["description"].cast<std::string>()});
  }
  const auto s = spec["section"].cast<py::dict>();
  d->section.free = s["free"].cast<std::vector<std::string>>();
  d->section.periodic = s["periodic"].cast<std::vector<std::string>>();
  d->section.dependent = s["dependent"].cast<std::vector<std::string>>();
  d->section.fixed = s["fixed"].cast<std::vector<std::string>>();
  d->section.description = s["description"].cast<std::string>();
  int k = 1;  // outputs()[0] is stride_time
  for (const py::handle& h : spec["outputs"]) {
    const py::dict o = py::reinterpret_borrow<py::dict>(h);
    OutputSpec out;
    out.name = o["name"].cast<std::string>();
    out.unit = o["unit"].cast<std::string>();
    out.description = o["description"].cast<std::string>();
    if (!o["ratio"].is_none()) {
      const auto ratio = o["ratio"].cast<std::vector<std::string>>();
      out.combine = OutputSpec::Combine::kRatio;
      out.numerator = ratio.at(0);
      out.denominator = ratio.at(1);
      out.positive_denominator = o["positive_denominator"].cast<bool>();
    } else {
      d->sum_outputs.push_back(k);
    }
    d->outputs.push_back(std::move(out));
    ++k;
  }
  d->state_names = Join(d->y.Names());
  std::vector<std::string> events;
  for (const EventSpec& e : d->events) events.push_back(e.name);
  d->event_names = Join(events);
  d->instance = instance;
  d->flow = Callable(spec, "flow");
  d->guards = Callable(spec, "events_fn");
  d->active = Callable(spec, "active");
  d->jump = Callable(spec, "jump");
  d->complete = Callable(spec, "complete_section");
  d->stride_outputs = Callable(spec, "stride_outputs");
  d->flow_jacobian = Callable(spec, "flow_jacobian");
  d->event_gradient = Callable(spec, "event_gradient");
  d->jump_jacobian = Callable(spec, "jump_jacobian");
  d->complete_jacobian = Callable(spec, "complete_section_jacobian");
  const py::module_ hg = py::module_::import("hybridgait");
  d->invalid_argument = hg.attr("InvalidArgumentError");
  d->numerical_failure = hg.attr("NumericalFailure");

  const std::string owner = "Python model '" + d->name + "'";
  Require(static_cast<bool>(d->flow) && static_cast<bool>(d->guards) && static_cast<bool>(d->jump),
          owner + " must define flow, events and jump");
  Require(!d->y.empty(), owner + " declares no continuous states; list them in `states`");
  Require(d->section.dependent.empty() || static_cast<bool>(d->complete),
          owner + " declares dependent coordinates (" + Join(d->section.dependent) +
              ") but no complete_section(y, z, p) to compute them");
  Require(d->sum_outputs.empty() || static_cast<bool>(d->stride_outputs),
          owner + " declares stride outputs but no stride_outputs(...) to compute them");
  Require(!d->complete_jacobian || static_cast<bool>(d->complete),
          owner + " defines complete_section_jacobian but no complete_section");
  { const PythonModel check(d); }  // the library's checks of the declaration, here and now

  const std::shared_ptr<const Definition> shared = d;
  RegisterRuntimeModel(d->name, [shared] { return std::make_unique<PythonModel>(shared); });
  Registered().insert(d->name);
}

bool UnregisterPythonModel(const std::string& name) {
  Require(Registered().count(name) > 0,
          "'" + name + "' is not a Python model registered by hybridgait.register_model");
  Registered().erase(name);
  return UnregisterRuntimeModel(name);
}

void UnregisterAllPythonModels() {
  for (const std::string& name : Registered()) UnregisterRuntimeModel(name);
  Registered().clear();
  ProcessState()->Clear();
}

PythonModelCall::PythonModelCall() : state_(std::make_shared<CallState>()), outer_(t_call) {
  if (g_calls++ == 0) ProcessState()->Clear();
  t_call = state_;
}

PythonModelCall::~PythonModelCall() {
  state_->open.store(false, std::memory_order_relaxed);
  t_call = outer_;
  --g_calls;
}

void PythonModelCall::RaiseStored() {
  state_->Raise();
  ProcessState()->Raise();
}

// CPU seconds per right-hand side of model `name` (FlowMap, called `n` times at (t, y, z, p) with
// the GIL released, as the integrators call it), for tests/python/bench_python_model.py.
double TimeFlow(const std::string& name, double t, const std::vector<double>& y,
                const std::vector<double>& z, const std::vector<double>& p, int n) {
  const std::unique_ptr<HybridModel> model = Models().Create(name);
  Require(static_cast<int>(y.size()) == model->ny() && static_cast<int>(z.size()) == model->nz() &&
              static_cast<int>(p.size()) == model->np(),
          "_time_flow: y, z, p must have the model's sizes");
  Require(n >= 1, "_time_flow: n must be at least 1");
  std::vector<double> dydt(y.size());
  std::clock_t elapsed;
  {
    py::gil_scoped_release release;
    const std::clock_t start = std::clock();
    for (int k = 0; k < n; ++k) model->FlowMap(t, y.data(), z.data(), p.data(), dydt.data());
    elapsed = std::clock() - start;
  }
  return static_cast<double>(elapsed) / CLOCKS_PER_SEC / n;
}

void BindPythonModels(py::module_& m) {
  m.def("_time_flow", [](const std::string& name, double t, const std::vector<double>& y,
                         const std::vector<double>& z, const std::vector<double>& p, int n) {
    return RunWithPythonModels([&] { return TimeFlow(name, t, y, z, p, n); });
  });
  m.def("_register_python_model", &RegisterPythonModel);
  m.def("_unregister_python_model", &UnregisterPythonModel);
  m.def("_python_model_names", [] {
    return std::vector<std::string>(Registered().begin(), Registered().end());
  });
  // Before the interpreter finalizes: the registry (a static of the library) must not outlive
  // the Python objects its factories hold.
  py::module_::import("atexit").attr("register")(py::cpp_function(&UnregisterAllPythonModels));
}

}  // namespace hybridgait::python
