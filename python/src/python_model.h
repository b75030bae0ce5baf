// Models written in Python (hybridgait.PythonModel subclasses) as HybridModels.
//
// RegisterPythonModel puts a Python model into the process's model registry (BuiltinModels(),
// models/builtin_models.h) under its name, so every analysis that takes a model name runs it: the
// command line's code behind simulate, find_cycle, floquet, continue_branch, optimize and study
// (sweeps and basins on threads included).
//
// The model's callbacks run with the GIL, taken only around each call into Python (the numerical
// calls release it). An exception raised by user code, or a wrong shape it returns, is stored in
// the numerical call the model was made in (PythonModelCall), and from then on the models of that
// call return NaN without calling Python, so that its integration stops at once (the simulator
// reports a non-finite state) while other calls running at the same time on other Python threads
// go on; RunWithPythonModels re-raises the stored exception, with its traceback, once the
// numerical call is back with the GIL.
// A NaN returned by the flow or the jump map fails the stride as the simulator's non-finite-state
// check would for any model; a NaN from any other callback (guards, section, stride outputs,
// Jacobians) is stored as hybridgait.NumericalFailure("non_finite_state", ...).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <utility>

namespace hybridgait::python {

// Registers the Python model `instance` (a hybridgait.PythonModel) from `spec`, the declaration
// hybridgait.register_model made of it (python/hybridgait/_python_model.py).
// Replaces a Python model of the same name; refuses a built-in's name (InvalidArgument).
void RegisterPythonModel(const pybind11::object& instance, const pybind11::dict& spec);
// Removes the Python model `name`; false if there is none.
bool UnregisterPythonModel(const std::string& name);
// Removes every Python model (at interpreter exit, while Python objects can still be released).
void UnregisterAllPythonModels();

struct CallState;  // the exception stored by the models of one call

// One numerical call from Python that may run Python models; made and destroyed with the GIL, on
// the thread that makes the call's models (they report to it). The first of several overlapping
// calls clears an exception left from before by a model made outside any call.
class PythonModelCall {
 public:
  PythonModelCall();
  ~PythonModelCall();
  PythonModelCall(const PythonModelCall&) = delete;
  PythonModelCall& operator=(const PythonModelCall&) = delete;
  // Throws pybind11::error_already_set with the stored exception, if a Python model of this
  // call (or one made outside any call) raised one.
  void RaiseStored();

 private:
  std::shared_ptr<CallState> state_;
  std::shared_ptr<CallState> outer_;  // the call this one runs inside, if any
};

// Runs `run` (which releases the GIL for its numerical work) and re-raises an exception stored by
// a Python model during it, which takes precedence over what `run` returned or threw.
template <typename Run>
auto RunWithPythonModels(Run&& run) -> decltype(run()) {
  PythonModelCall call;
  try {
    auto result = run();
    call.RaiseStored();
    return result;
  } catch (pybind11::error_already_set&) {
    throw;
  } catch (...) {
    call.RaiseStored();
    throw;
  }
}

// The module's functions for Python models: _register_python_model, _unregister_python_model.
void BindPythonModels(pybind11::module_& m);

}  // namespace hybridgait::python
