"""hybridgait: periodic gaits of legged systems modeled as hybrid dynamical systems.

The C++ library does the work (SUNDIALS CVODE with event location, Ceres for limit cycles, exact
Floquet multipliers, NLopt, pseudo-arclength continuation); Python steers. The functions take the
command line's flags as keyword arguments (``--set slope=0.02`` is ``set={"slope": 0.02}``,
``--t-max 5`` is ``t_max=5``, ``--from`` is ``from_``) and run the same code as the
``hybridgait`` command, so ``result.to_dict()`` is the document ``--json`` prints, number for
number. Results carry NumPy arrays and the names of their entries.

    >>> import hybridgait
    >>> cycle = hybridgait.find_cycle("simplest_walker", init={"theta": 0.2, "dtheta": -0.2})
    >>> cycle.state_names, cycle.state
    >>> abs(cycle.multipliers)

    >>> walker = hybridgait.model("simplest_walker")
    >>> walker.stride_map(cycle.state)          # one stride, as a NumPy array
    >>> walker.stride_jacobian(cycle.state)     # d x_next / d x

Errors: bad input (an unknown name, a NaN, an array of the wrong shape or dtype, an option out of
range) raises :class:`InvalidArgumentError` (a ``ValueError``) or :class:`UnknownNameError` (also
a ``KeyError``), with the command line's one-line message. A numerical outcome that is not a success
(the walker fell, no cycle found, the branch was lost) raises :class:`NumericalFailure`, whose
``status`` and ``message`` say why and whose ``result`` holds the partial result.

Every numerical call releases the GIL, so Python threads run side by side.

A model can be written in Python too: subclass :class:`PythonModel` (layout as class attributes,
flow, events and jump map as NumPy functions, Jacobians optional) and pass it to
:func:`register_model`; every function above then takes it by name or as the object.
"""

from __future__ import annotations

import copy as _copy
import json as _json
import numbers as _numbers
import os as _os
import threading as _threading
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as _np

__all__ = [
    "Error", "InvalidArgumentError", "UnknownNameError", "NumericalFailure",
    "Variable", "Event", "Section", "Output", "Model", "models", "model", "load_model", "load_plugin",
    "SimulationResult", "CycleResult", "FloquetResult", "BranchResult", "OptimizeResult",
    "StudyResult", "StrideResult", "BifurcationsResult",
    "simulate", "find_cycle", "floquet", "continue_branch", "bifurcations", "optimize", "study",
    "curve", "PythonModel", "register_model", "unregister_model",
]


# ---------------------------------------------------------------------------------------------
# Exceptions


class Error(Exception):
    """Base class of every exception hybridgait raises on purpose."""

    __str__ = BaseException.__str__  # KeyError would quote the message


class InvalidArgumentError(Error, ValueError):
    """Bad input: a malformed, NaN, infinite or out-of-range value, a wrong array shape or dtype, an
    invalid option. The message names the problem and the fix (the command line's exit status 2)."""


class UnknownNameError(InvalidArgumentError, KeyError):
    """An unknown model, state, parameter, output, event or method name; the message lists the
    known ones."""


class NumericalFailure(Error):
    """A numerical outcome that is not a success (the command line's exit status 3): the walker
    fell, no event before t_max, no cycle found, the branch was lost, the optimization failed.

    Attributes: ``status`` (e.g. ``"no_event_before_t_max"``, ``"max_iterations"``), ``message``
    (why), ``result`` (the result object with everything computed, or None).
    """

    def __init__(self, status: str, message: str, result: Any = None):
        super().__init__(f"{status}: {message}" if message else status)
        self.status = status
        self.message = message
        self.result = result


from . import _hybridgait as _core  # noqa: E402  (needs the exception types above)

_core._set_exception_types(Error, InvalidArgumentError, UnknownNameError)

_EXIT_NUMERICAL = 3


# ---------------------------------------------------------------------------------------------
# Keyword arguments -> the command line's option texts


def _number(flag: str, value: Any) -> str:
    """A real number as the text that parses back to the same double (repr is shortest round-trip);
    NaN and infinities go through, so that the strict parser rejects them with its message."""
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise InvalidArgumentError(
            f"invalid value {value!r} for {flag}: not a number; give a finite number such as 0.02")
    try:
        return repr(float(value))
    except OverflowError:
        raise InvalidArgumentError(
            f"invalid value {value!r} for {flag}: out of the range of double; give a finite number")


def _integer(flag: str, value: Any) -> str:
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise InvalidArgumentError(
            f"invalid value {value!r} for {flag}: not an integer; give an integer such as 1")
    return str(int(value))


def _assignments(flag: str, values: Optional[Mapping[str, Any]]) -> List[str]:
    if values is None:
        return []
    if not isinstance(values, Mapping):
        raise InvalidArgumentError(
            f"{flag} must be a dict of name: value, e.g. {{'slope': 0.02}}; got {type(values).__name__}")
    out = []
    for name, value in values.items():
        if not isinstance(name, str):
            raise InvalidArgumentError(f"{flag}: names must be strings; got {name!r}")
        out.append(f"{name}={_number(f'{flag} {name}', value)}")
    return out


def _names(flag: str, values: Union[None, str, Iterable[str]]) -> List[str]:
    if values is None:
        return []
    if isinstance(values, str):
        values = values.split(",")
    out = list(values)
    for v in out:
        if not isinstance(v, str):
            raise InvalidArgumentError(f"{flag} takes state or parameter names (strings); got {v!r}")
    return out


def _text(flag: str, value: Any) -> Optional[str]:
    if value is None:
        return None
    if not isinstance(value, (str, _os.PathLike)):
        raise InvalidArgumentError(f"{flag} must be a string; got {value!r}")
    return _os.fspath(value)


def _model_args(model: Union[str, "Model", "PythonModel"], set, init, raw_init) -> Dict[str, Any]:
    if isinstance(model, PythonModel):
        name = _registered_name(model)
    else:
        name = model.name if isinstance(model, Model) else model
    if not isinstance(name, str):
        raise InvalidArgumentError(f"model must be a model name (string) or a Model; got {name!r}")
    return {"model": name, "set": _assignments("--set", set), "init": _assignments("--init", init),
            "raw_init": bool(raw_init)}


def _integrator_args(rtol, atol, t_max, method) -> Dict[str, Any]:
    return {"rtol": None if rtol is None else _number("--rtol", rtol),
            "atol": None if atol is None else _number("--atol", atol),
            "t_max": None if t_max is None else _number("--t-max", t_max),
            "method": _text("--method", method)}


def _finish(code: int, result: "_Result"):
    if code == _EXIT_NUMERICAL:
        raise NumericalFailure(result.status, result.message, result)
    return result


# ---------------------------------------------------------------------------------------------
# JSON helpers


def _floats(values: Iterable[Any]) -> _np.ndarray:
    """A float array from JSON numbers; null (a non-finite value) becomes NaN."""
    return _np.array([_np.nan if v is None else v for v in values], dtype=float)


def _float(v: Any) -> float:
    """A float from a JSON number; null (a non-finite value) becomes NaN."""
    return _np.nan if v is None else float(v)


def _named(d: Optional[Mapping[str, Any]]) -> Tuple[List[str], _np.ndarray]:
    if not d:
        return [], _np.zeros(0)
    return list(d.keys()), _floats(d.values())


def _complex(pairs: Iterable[Sequence[Any]]) -> _np.ndarray:
    return _np.array([complex(_np.nan if re is None else re, _np.nan if im is None else im)
                      for re, im in pairs], dtype=complex)


class _Result:
    """A result: attributes with NumPy arrays, and to_dict(), the command line's --json document."""

    def __init__(self, doc: Dict[str, Any]):
        self._doc = doc

    def to_dict(self) -> Dict[str, Any]:
        """The document the command line's ``--json`` prints for the same inputs (a deep copy)."""
        return _copy.deepcopy(self._doc)

    def to_json(self) -> str:
        """to_dict() as JSON text (indented by 2, as the command line prints it)."""
        return _json.dumps(self._doc, indent=2)

    @property
    def status(self) -> str:
        return self._doc.get("status", "")

    @property
    def message(self) -> str:
        return self._doc.get("message", "")

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self._doc.get('model', '')} status={self.status!r}>"


# ---------------------------------------------------------------------------------------------
# Models


class Variable:
    """A state or parameter: name, unit, default, description and range (lower/upper, open or
    closed; infinite ends are +-inf). ``in_bounds(v)`` checks a value against the range."""

    __slots__ = ("name", "unit", "default", "description", "lower", "upper", "lower_open",
                 "upper_open", "range")

    def __init__(self, d: Mapping[str, Any]):
        self.name: str = d["name"]
        self.unit: str = d["unit"]
        self.default: float = _np.nan if d["default"] is None else d["default"]
        self.description: str = d["description"]
        self.lower: float = d["lower"]
        self.upper: float = d["upper"]
        self.lower_open: bool = d["lower_open"]
        self.upper_open: bool = d["upper_open"]
        self.range: str = d.get("range", "any value")

    @property
    def bounds(self) -> Tuple[float, float]:
        return (self.lower, self.upper)

    def in_bounds(self, value: float) -> bool:
        lo_ok = value > self.lower if self.lower_open else value >= self.lower
        hi_ok = value < self.upper if self.upper_open else value <= self.upper
        return bool(lo_ok and hi_ok)

    def __repr__(self) -> str:
        return f"Variable({self.name!r}, unit={self.unit!r}, default={self.default!r}, range={self.range!r})"


class Event:
    """An event of the model: name, index, direction of the crossing, priority, description."""

    __slots__ = ("name", "index", "direction", "priority", "description")

    def __init__(self, d: Mapping[str, Any]):
        self.name: str = d["name"]
        self.index: int = d["index"]
        self.direction: str = d["direction"]
        self.priority: int = d["priority"]
        self.description: str = d["description"]

    def __repr__(self) -> str:
        return f"Event({self.name!r}, index={self.index}, direction={self.direction!r})"


class Section:
    """The Poincare section: free, periodic, dependent and fixed state names."""

    __slots__ = ("free", "periodic", "dependent", "fixed", "description")

    def __init__(self, d: Mapping[str, Any]):
        self.free: List[str] = list(d["free"])
        self.periodic: List[str] = list(d["periodic"])
        self.dependent: List[str] = list(d["dependent"])
        self.fixed: List[str] = list(d["fixed"])
        self.description: str = d["description"]

    def __repr__(self) -> str:
        return (f"Section(free={self.free}, periodic={self.periodic}, dependent={self.dependent}, "
                f"fixed={self.fixed})")


class Output:
    """A stride output (stride_time, step_length, speed, COT, ...); ``ratio`` is (numerator,
    denominator) for a ratio of summed outputs, else None."""

    __slots__ = ("name", "unit", "description", "ratio")

    def __init__(self, d: Mapping[str, Any]):
        self.name: str = d["name"]
        self.unit: str = d["unit"]
        self.description: str = d["description"]
        self.ratio: Optional[Tuple[str, str]] = tuple(d["ratio"]) if "ratio" in d else None

    def __repr__(self) -> str:
        return f"Output({self.name!r}, unit={self.unit!r})"


_BOUND_KEYS = ("lower", "upper", "lower_open", "upper_open")
_models_lock = _threading.Lock()
_models_cache: Optional[Dict[str, Dict[str, Any]]] = None


def _model_docs(refresh: bool = False) -> Dict[str, Dict[str, Any]]:
    """The registered models' documents, read once; again with ``refresh`` (a model registered
    since, e.g. by a study's plugins)."""
    global _models_cache
    with _models_lock:
        if _models_cache is None or refresh:
            _models_cache = {d["name"]: d for d in _core.models()}
        return _models_cache


def _forget_models() -> None:
    """Drops the cached model descriptions (a Python model was registered or removed)."""
    global _models_cache
    with _models_lock:
        _models_cache = None


class Model:
    """A registered model (built-in, or written in Python and registered): its states, parameters (defaults, units, bounds), events, Poincare section
    and stride outputs, and its stride map.

    Attributes: ``name``, ``description``, ``states`` / ``discrete_states`` / ``parameters`` (lists
    of :class:`Variable`), ``state_names``, ``parameter_names``, ``events``, ``section``,
    ``outputs``, ``default_state``, ``default_discrete_state``, ``default_parameters`` (NumPy
    arrays). The numerical functions of the package are also methods (``m.find_cycle(...)``).
    """

    def __init__(self, name: str):
        docs = _model_docs()
        if name not in docs:
            docs = _model_docs(refresh=True)
        if name not in docs:
            raise UnknownNameError(
                f"unknown model '{name}'; known: {', '.join(sorted(docs))} "
                "(hybridgait.models() lists them)")
        d = docs[name]
        self._full = d
        self.name: str = d["name"]
        self.description: str = d["description"]
        self.states: List[Variable] = [Variable(v) for v in d["continuous_states"]]
        self.discrete_states: List[Variable] = [Variable(v) for v in d["discrete_states"]]
        self.parameters: List[Variable] = [Variable(v) for v in d["parameters"]]
        self.events: List[Event] = [Event(e) for e in d["events"]]
        self.section: Section = Section(d["section"])
        self.outputs: List[Output] = [Output(o) for o in d["outputs"]]
        self.state_names: List[str] = [v.name for v in self.states]
        self.discrete_state_names: List[str] = [v.name for v in self.discrete_states]
        self.parameter_names: List[str] = [v.name for v in self.parameters]
        self.output_names: List[str] = [o.name for o in self.outputs]
        self.default_state: _np.ndarray = _floats(d["default_state"].values())
        self.default_discrete_state: _np.ndarray = _floats(d["default_discrete_state"].values())
        self.default_parameters: _np.ndarray = _floats(d["default_parameters"].values())
        self._param_index = {n: i for i, n in enumerate(self.parameter_names)}
        self._state_index = {n: i for i, n in enumerate(self.state_names)}
        self._maps: Dict[Tuple, Any] = {}

    def __repr__(self) -> str:
        return f"<hybridgait.Model {self.name}: states {self.state_names}>"

    def to_dict(self) -> Dict[str, Any]:
        """The model's entry of ``hybridgait models --json``."""
        d = _copy.deepcopy(self._full)
        for key in ("continuous_states", "discrete_states", "parameters"):
            for entry in d[key]:
                for b in _BOUND_KEYS:
                    del entry[b]
        del d["default_parameters"]
        return d

    # --- the numerical functions as methods ---
    def simulate(self, **kwargs) -> "SimulationResult":
        """:func:`hybridgait.simulate` of this model."""
        return simulate(self.name, **kwargs)

    def find_cycle(self, **kwargs) -> "CycleResult":
        """:func:`hybridgait.find_cycle` of this model."""
        return find_cycle(self.name, **kwargs)

    def floquet(self, **kwargs) -> "FloquetResult":
        """:func:`hybridgait.floquet` of this model."""
        return floquet(self.name, **kwargs)

    def continue_branch(self, **kwargs) -> "BranchResult":
        """:func:`hybridgait.continue_branch` of this model."""
        return continue_branch(self.name, **kwargs)

    def optimize(self, **kwargs) -> "OptimizeResult":
        """:func:`hybridgait.optimize` of this model."""
        return optimize(self.name, **kwargs)

    # --- values and arrays ---
    def _vector(self, values: Any, what: str, names: List[str], defaults: _np.ndarray,
                index: Optional[Dict[str, int]] = None) -> _np.ndarray:
        if values is None:
            return defaults
        if isinstance(values, Mapping):
            out = defaults.copy()
            index = index if index is not None else {n: i for i, n in enumerate(names)}
            for name, value in values.items():
                if name not in index:
                    raise UnknownNameError(
                        f"unknown {what} '{name}' for model {self.name}; known: {', '.join(names)}")
                out[index[name]] = float(_number(f"{what} {name}", value))
            return out
        a = _np.asarray(values)
        if a.dtype.kind not in "fiu":
            raise InvalidArgumentError(
                f"{what} must be an array of real numbers (float64); got dtype {a.dtype}")
        if a.shape != (len(names),):
            raise InvalidArgumentError(
                f"{what} must have shape ({len(names)},) for model {self.name} "
                f"({', '.join(names)}); got shape {a.shape}")
        return _np.ascontiguousarray(a, dtype=_np.float64)

    def _map(self, strides, free, periodic, rtol, atol, t_max, method):
        key = (strides, tuple(free or ()), tuple(periodic or ()), rtol, atol, t_max, method)
        m = self._maps.get(key)
        if m is None:
            args = {"model": self.name, "free": _names("free", free),
                    "periodic": _names("periodic", periodic),
                    "strides": None if strides is None else _integer("--strides", strides)}
            args.update(_integrator_args(rtol, atol, t_max, method))
            m = _core.StrideMap(args)
            self._maps[key] = m
        return m

    def _inputs(self, x, params, z):
        y = self._vector(x, "x", self.state_names, self.default_state, self._state_index)
        p = self._vector(params, "params", self.parameter_names, self.default_parameters,
                         self._param_index)
        zz = None if z is None else self._vector(z, "z", self.discrete_state_names,
                                                 self.default_discrete_state)
        return y, zz, p

    def stride(self, x: Any = None, params: Any = None, *, z: Any = None,
               strides: Optional[int] = None, rtol: Optional[float] = None,
               atol: Optional[float] = None, t_max: Optional[float] = None,
               method: Optional[str] = None) -> "StrideResult":
        """One application of the stride map from continuous state ``x`` (all the model's states,
        an array of shape (ny,) or a dict of names; default: the model's default state), with
        ``params`` (an array of shape (np,) or a dict of names overriding the defaults) and discrete
        state ``z``. The dependent coordinates of ``x`` are completed on the section first.
        Returns a :class:`StrideResult`; a failed stride is its ``status``, never an exception."""
        y, zz, p = self._inputs(x, params, z)
        m = self._map(strides, None, None, rtol, atol, t_max, method)
        return StrideResult(self, *m.apply(y, zz, p))

    def stride_map(self, x: Any = None, params: Any = None, *, z: Any = None,
                   strides: Optional[int] = None, rtol: Optional[float] = None,
                   atol: Optional[float] = None, t_max: Optional[float] = None,
                   method: Optional[str] = None) -> _np.ndarray:
        """The stride (Poincare) map P: the continuous state just after the stride-ending event,
        x_next = P(x, params), as a NumPy array of shape (ny,) in ``state_names`` order. Arguments
        as :meth:`stride`. Raises NumericalFailure if the stride fails (the walker fell, ...)."""
        y, zz, p = self._inputs(x, params, z)
        m = self._map(strides, None, None, rtol, atol, t_max, method)
        status, message, y_end, _, _, _ = m.apply(y, zz, p)
        if y_end is None:
            raise NumericalFailure(status, message, StrideResult(self, status, message, None, None,
                                                                 None, None))
        return y_end

    def stride_jacobian(self, x: Any = None, params: Any = None, *, z: Any = None,
                        wrt: Optional[Sequence[str]] = None, exact: bool = False,
                        outputs: bool = False, strides: Optional[int] = None,
                        rtol: Optional[float] = None, atol: Optional[float] = None,
                        t_max: Optional[float] = None, method: Optional[str] = None):
        """The Jacobian of the stride map at ``x``: d x_next / d [wrt], shape (ny, len(wrt)), with
        ``wrt`` a list of state and parameter names (default: every continuous state). With
        ``exact``, from sensitivities and saltation matrices (CVODES, or with ``method="dopri5"``
        from the same integration as the stride); else central differences.
        With ``outputs=True`` returns (d x_next / d wrt, d outputs / d wrt), the second of shape
        (len(output_names), len(wrt)). Raises NumericalFailure if a stride fails."""
        y, zz, p = self._inputs(x, params, z)
        names = list(self.state_names) if wrt is None else _names("wrt", wrt)
        states, params_idx, order = [], [], []
        for n in names:
            if n in self._state_index:
                order.append(("s", len(states)))
                states.append(self._state_index[n])
            elif n in self._param_index:
                order.append(("p", len(params_idx)))
                params_idx.append(self._param_index[n])
            else:
                raise UnknownNameError(
                    f"unknown state or parameter '{n}' in wrt for model {self.name}; known: "
                    f"{', '.join(self.state_names + self.parameter_names)}")
        m = self._map(strides, None, None, rtol, atol, t_max, method)
        ok, message, dy, dout = m.jacobian(y, zz, p, states, params_idx, bool(exact))
        if not ok:
            raise NumericalFailure("jacobian_failed", message)
        cols = [k if kind == "s" else len(states) + k for kind, k in order]
        dy = dy[:, cols]
        return (dy, dout[:, cols]) if outputs else dy


class StrideResult:
    """One stride: ``status`` ("completed" or why not), ``message``, ``x_next`` (state after the
    stride-ending event, None if it failed), ``z_next``, ``stride_time``, ``outputs`` (dict of the
    model's stride outputs), ``ok``."""

    def __init__(self, model: Model, status, message, y_end, z_end, stride_time, outputs):
        self.status: str = status
        self.message: str = message
        self.x_next: Optional[_np.ndarray] = y_end
        self.z_next: Optional[_np.ndarray] = z_end
        self.stride_time: Optional[float] = stride_time
        self.outputs: Dict[str, float] = (
            {} if outputs is None else dict(zip(model.output_names, outputs.tolist())))

    @property
    def ok(self) -> bool:
        return self.status == "completed"

    def __repr__(self) -> str:
        return f"<StrideResult status={self.status!r} stride_time={self.stride_time!r}>"


def models() -> List[Model]:
    """Every model (sorted by name): the built-in ones, those of loaded plugins and the Python
    models of :func:`register_model`, as :class:`Model` objects."""
    return [Model(name) for name in sorted(_model_docs(refresh=True))]


def model(name: Union[str, "PythonModel"]) -> Model:
    """The model ``name`` (built in, from a loaded plugin, or a :class:`PythonModel`, registered if
    it is not yet); raises UnknownNameError listing the known ones."""
    if isinstance(name, PythonModel):
        name = _registered_name(name)
    if not isinstance(name, str):
        raise InvalidArgumentError(f"model name must be a string; got {name!r}")
    return Model(name)


def load_model(path: Union[str, "_os.PathLike[str]"]) -> Model:
    """Reads the model file at ``path`` (TOML, docs/model_authors_guide.md "Model files") and
    registers its model under the name the file declares (``[model] name``, by default the file's
    stem), so that every function takes it by that name as it takes the path; returns it as a
    :class:`Model`. Loading the same file again replaces the model with the file's text now. A bad
    file raises :class:`InvalidArgumentError` with its one line ``FILE:LINE: key 'x': problem;
    fix``, and so does a name already taken by a built-in model, a plugin or another file."""
    name = _core.load_model_file(_os.path.abspath(_text("path", path)))
    _model_docs(refresh=True)
    return Model(name)


def load_plugin(path: Union[str, "_os.PathLike[str]"]) -> List[str]:
    """Loads the models of a compiled plugin (a shared library built with the CMake function
    ``hybridgait_add_model`` against this installation, docs/model_authors_guide.md) and returns
    their names; from then on every function takes them by name. Loading a file again does
    nothing. A missing file, a file that is not a plugin, a plugin built against another hybridgait
    version or a model name already taken raises :class:`InvalidArgumentError`. The plugins of
    the environment variable ``HYBRIDGAIT_PLUGIN_PATH`` (colon-separated files and directories)
    are loaded when the package is imported."""
    names = _core.load_plugin(_text("path", path))
    _model_docs(refresh=True)
    return names


_core.load_plugin_path()


# ---------------------------------------------------------------------------------------------
# Results


class SimulationResult(_Result):
    """The result of :func:`simulate` (``to_dict()``: ``hybridgait simulate --json``).

    ``state_names``, ``initial_state``, ``final_state`` (arrays), ``discrete_state_names``,
    ``final_discrete_state``, ``strides``, ``t_final``, ``events`` (list of dicts),
    ``event_times``, ``event_names``, ``counters``; with ``output_interval``: ``t`` (sample
    times), ``trajectory`` (samples x states), ``discrete_trajectory``, ``columns`` (the CSV's).
    """

    def __init__(self, doc, samples=None, columns=None):
        super().__init__(doc)
        self.model: str = doc["model"]
        self.parameters: Dict[str, Any] = doc["parameters"]
        self.state_names, self.initial_state = _named(doc["initial_state"])
        self.discrete_state_names, self.initial_discrete_state = _named(
            doc["initial_discrete_state"])
        _, self.final_state = _named(doc["final_state"])
        _, self.final_discrete_state = _named(doc["final_discrete_state"])
        self.strides: int = doc["strides"]
        self.t_final: float = _np.nan if doc["t_final"] is None else doc["t_final"]
        self.events: List[Dict[str, Any]] = doc["events"]
        self.event_times: _np.ndarray = _floats(e["time"] for e in self.events)
        self.event_names: List[str] = [e["name"] for e in self.events]
        self.counters: Dict[str, int] = doc["counters"]
        self.columns: Optional[List[str]] = columns if samples is not None else None
        ny = len(self.state_names)
        if samples is not None:
            self.t: Optional[_np.ndarray] = samples[:, 0]
            self.trajectory: Optional[_np.ndarray] = samples[:, 1:1 + ny]
            self.discrete_trajectory: Optional[_np.ndarray] = samples[:, 1 + ny:]
            self.samples: Optional[_np.ndarray] = samples
        else:
            self.t = self.trajectory = self.discrete_trajectory = self.samples = None

    @property
    def ok(self) -> bool:
        return self.status == "completed"


class FloquetResult(_Result):
    """Floquet multipliers (``to_dict()``: the ``floquet`` object of ``find-cycle --json``):
    ``multipliers`` (complex array, non-trivial first by decreasing modulus), ``kinds``,
    ``nontrivial`` (the non-trivial ones), ``max_abs``, ``stable``, ``method``."""

    def __init__(self, doc):
        super().__init__(doc)
        self.method: str = doc["method"]
        self.flow_multiplier: str = doc["flow_multiplier"]
        self.multipliers: _np.ndarray = _complex(doc["multipliers"])
        self.kinds: List[str] = list(doc["kinds"])
        self.nontrivial: _np.ndarray = self.multipliers[
            _np.array([k == "non_trivial" for k in self.kinds], dtype=bool)]
        self.max_abs: float = _np.nan if doc["max_abs"] is None else doc["max_abs"]
        self.stable: bool = doc["stable"]

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class CycleResult(_Result):
    """The result of :func:`find_cycle` (``to_dict()``: ``hybridgait find-cycle --json``).

    ``converged``, ``state_names``, ``state`` (the periodic state), ``discrete_state``,
    ``parameters`` (dict), ``stride_time``, ``speed``, ``outputs`` (dict), ``residual``,
    ``iterations``, ``shooting`` ("single" or "multiple"), ``segments``, ``unknowns`` (names),
    ``floquet`` (:class:`FloquetResult` or None),
    ``multipliers`` (complex array or None), ``stable``, ``events``.
    """

    def __init__(self, doc):
        super().__init__(doc)
        self.model: str = doc["model"]
        self.parameters: Optional[Dict[str, Any]] = doc["parameters"]
        self.converged: bool = doc["converged"]
        self.residual: float = _np.nan if doc["residual"] is None else doc["residual"]
        self.iterations: int = doc["iterations"]
        self.shooting: str = doc.get("shooting", "single")
        self.segments: int = doc.get("segments", 1)
        self.unknowns: List[str] = list(doc["unknowns"]) if doc.get("unknowns") else []
        self.state_names, self.state = _named(doc["state"])
        self.discrete_state_names, self.discrete_state = _named(doc["discrete_state"])
        self.stride_time: float = _np.nan if doc["stride_time"] is None else doc["stride_time"]
        self.speed: Optional[float] = doc["speed"]
        self.outputs: Dict[str, Any] = doc["outputs"]
        self.events: List[Dict[str, Any]] = doc["events"]
        self.floquet: Optional[FloquetResult] = (
            None if doc["floquet"] is None else FloquetResult(doc["floquet"]))
        self.multipliers: Optional[_np.ndarray] = (
            None if self.floquet is None else self.floquet.multipliers)
        self.stable: Optional[bool] = None if self.floquet is None else self.floquet.stable

    @property
    def init(self) -> Dict[str, float]:
        """The periodic state as a dict, for ``init=`` of another call."""
        return dict(zip(self.state_names, self.state.tolist()))


class CurveResult(_Result):
    """The result of :func:`curve` (``to_dict()``: ``hybridgait curve --json``).

    ``type``, ``parameter``, ``second`` (the two parameters' names), ``values`` (points x 2: the
    continued and the second parameter), ``state_names``, ``states`` (points x states),
    ``multipliers`` (list of complex arrays, one per point), ``normal_form``, ``codim2`` (list of
    dicts: type, values, index, bracket), ``start`` (the bifurcation on the branch in ``second``),
    ``counters``.
    """

    def __init__(self, doc):
        super().__init__(doc)
        self.model: str = doc["model"]
        self.type: str = doc["type"]
        self.parameter: str = doc["parameter"]
        self.second: str = doc["second"]
        points = doc["points"]
        self.points: List[Dict[str, Any]] = points
        self.values: _np.ndarray = _np.array(
            [[_float(p["values"][self.parameter]), _float(p["values"][self.second])]
             for p in points], dtype=float).reshape(len(points), 2)
        self.state_names: List[str] = list(points[0]["state"].keys()) if points else []
        self.states: _np.ndarray = _np.array(
            [_floats(p["state"].values()) for p in points], dtype=float).reshape(
                len(points), len(self.state_names))
        self.multipliers: List[_np.ndarray] = [
            _np.array([complex(_float(m[0]), _float(m[1])) for m in p["multipliers"]])
            for p in points]
        self.normal_form: _np.ndarray = _floats(p["normal_form"] for p in points)
        self.codim2: List[Dict[str, Any]] = doc["codim2"]
        self.start: Dict[str, Any] = doc["start"]
        self.counters: Dict[str, Any] = doc["counters"]


class BranchResult(_Result):
    """The result of :func:`continue_branch` (``to_dict()``: ``hybridgait continue --json``).

    ``parameter`` (its name), ``values`` (the parameter at every point), ``state_names``,
    ``states`` (points x states), ``unknown_names``, ``unknowns``, ``output_names`` (the model's
    stride outputs), ``outputs`` (points x outputs), ``stride_time``, ``speed``, ``multipliers`` (points x multipliers, complex), ``max_abs_multiplier``, ``stable`` (list of
    bool or None), ``bifurcations`` (list of dicts), ``counters``.
    """

    def __init__(self, doc):
        super().__init__(doc)
        self.model: str = doc["model"]
        self.parameter: str = doc["parameter"]
        self.parameters: Dict[str, Any] = doc["parameters"]
        self.unknown_names: List[str] = list(doc["unknowns"])
        points = doc["points"]
        self.points: List[Dict[str, Any]] = points
        self.values: _np.ndarray = _floats(p["value"] for p in points)
        self.state_names: List[str] = list(points[0]["state"].keys()) if points else []
        self.states: _np.ndarray = _np.array(
            [_floats(p["state"].values()) for p in points], dtype=float).reshape(
                len(points), len(self.state_names))
        self.unknowns: _np.ndarray = _np.array(
            [_floats(p["unknowns"].values()) for p in points], dtype=float).reshape(
                len(points), len(self.unknown_names))
        self.output_names: List[str] = list(doc["outputs"])
        self.outputs: _np.ndarray = _np.array(
            [_floats(p["outputs"][name] for name in self.output_names) for p in points],
            dtype=float).reshape(len(points), len(self.output_names))
        self.stride_time: _np.ndarray = _floats(p["stride_time"] for p in points)
        self.speed: _np.ndarray = _floats(p["speed"] for p in points)
        self.max_abs_multiplier: _np.ndarray = _floats(p["max_abs_multiplier"] for p in points)
        k = max((len(p["multipliers"]) for p in points), default=0)
        mu = _np.full((len(points), k), _np.nan + 0j)
        for i, p in enumerate(points):
            m = _complex(p["multipliers"])
            mu[i, :len(m)] = m
        self.multipliers: _np.ndarray = mu
        self.stable: List[Optional[bool]] = [p["stable"] for p in points]
        self.bifurcations: List[Dict[str, Any]] = doc["bifurcations"]
        self.counters: Dict[str, int] = doc["counters"]


class OptimizeResult(_Result):
    """The result of :func:`optimize` (``to_dict()``: ``hybridgait optimize --json``).

    ``objective`` (its name), ``start_objective``, ``final_objective``, ``varied`` (names),
    ``values`` / ``start_values`` (arrays), ``parameters`` (dict of final values), ``bounds``,
    ``periodicity_residual``, ``cycle`` (:class:`CycleResult` of the final gait), ``evaluations``,
    ``rejected``, ``nlopt_result``, ``nlopt_result_name``.
    """

    def __init__(self, doc):
        super().__init__(doc)
        self.model: str = doc["model"]
        self.objective: str = doc["objective"]
        self.algorithm: str = doc["algorithm"]
        self.start_objective = doc["start_objective"]
        self.final_objective = doc["final_objective"]
        self.parameters: Dict[str, Any] = doc["parameters"]
        self.varied, self.values = _named(doc["parameters"])
        _, self.start_values = _named(doc["start_parameters"])
        self.bounds: Dict[str, List[float]] = doc["bounds"]
        self.periodicity_residual = doc["periodicity_residual"]
        self.cycle: Optional[CycleResult] = (
            None if not doc.get("cycle") else CycleResult(doc["cycle"]))
        self.evaluations: int = doc["evaluations"]
        self.rejected: int = doc["rejected"]
        self.nlopt_result: int = doc["nlopt_result"]
        self.nlopt_result_name: str = doc["nlopt_result_name"]


class StudyResult(_Result):
    """The result of :func:`study` (``to_dict()``: ``hybridgait study --json``, the summary).

    ``name``, ``out`` (the results folder), ``jobs`` (list of dicts), and ``results``: each job's
    result object (:class:`SimulationResult`, :class:`CycleResult`, :class:`BranchResult`) read
    from its JSON file, by job name.
    """

    _KINDS = {"simulate": SimulationResult, "find_cycle": CycleResult, "continue": BranchResult}

    def __init__(self, doc):
        super().__init__(doc)
        self.name: str = doc["study"]
        self.out: str = doc["out"]
        self.jobs: List[Dict[str, Any]] = doc["jobs"]
        self.results: Dict[str, _Result] = {}
        for job in self.jobs:
            f = job.get("files", {}).get("json")
            if f and job["kind"] in self._KINDS:
                with open(_os.path.join(self.out, f)) as fh:
                    self.results[job["name"]] = self._KINDS[job["kind"]](_json.load(fh))

    def __repr__(self) -> str:
        return f"<StudyResult {self.name} status={self.status!r} jobs={len(self.jobs)}>"


# ---------------------------------------------------------------------------------------------
# The numerical functions


def simulate(model: Union[str, Model], *, set: Optional[Mapping[str, float]] = None,
             init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
             strides: Optional[int] = None, max_events: Optional[int] = None,
             output_interval: Optional[float] = None, rtol: Optional[float] = None,
             atol: Optional[float] = None, t_max: Optional[float] = None,
             method: Optional[str] = None) -> SimulationResult:
    """Simulate ``strides`` strides from the model's default (or ``init``) state, as ``hybridgait
    simulate``. With ``output_interval`` (as ``--output-interval``), the result also has the
    trajectory sampled every ``output_interval`` and on both sides of every event (the rows of
    ``--out``). Raises NumericalFailure (with the result) unless the status is ``completed``."""
    args = _model_args(model, set, init, raw_init)
    args.update(_integrator_args(rtol, atol, t_max, method))
    args["strides"] = None if strides is None else _integer("--strides", strides)
    args["max_events"] = None if max_events is None else _integer("--max-events", max_events)
    args["output_interval"] = (None if output_interval is None
                               else _number("--output-interval", output_interval))
    code, doc, samples, columns = _core.simulate(args)
    return _finish(code, SimulationResult(doc, samples, columns))


def find_cycle(model: Union[str, Model], *, set: Optional[Mapping[str, float]] = None,
               init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
               free: Optional[Sequence[str]] = None, periodic: Optional[Sequence[str]] = None,
               floquet: Optional[str] = None, fixed_period: bool = False,
               strides: Optional[int] = None, shooting: Optional[str] = None,
               segments: Optional[int] = None,
               max_iterations: Optional[int] = None, residual_tolerance: Optional[float] = None,
               rtol: Optional[float] = None, atol: Optional[float] = None,
               t_max: Optional[float] = None, method: Optional[str] = None) -> CycleResult:
    """Find a limit cycle from the default (or ``init``) guess, with its Floquet multipliers
    (``floquet``: "fd", "exact" or "none"), as ``hybridgait find-cycle`` (``shooting``: "single"
    or "multiple", with ``segments`` segments of whole strides). Raises NumericalFailure
    (with the result) if no cycle is found or the multipliers failed."""
    args = _model_args(model, set, init, raw_init)
    args.update(_integrator_args(rtol, atol, t_max, method))
    args.update({
        "free": _names("--free", free), "periodic": _names("--periodic", periodic),
        "floquet": _text("--floquet", floquet), "fixed_period": bool(fixed_period),
        "strides": None if strides is None else _integer("--strides", strides),
        "shooting": _text("--shooting", shooting),
        "segments": None if segments is None else _integer("--segments", segments),
        "max_iterations": None if max_iterations is None else _integer("--max-iterations",
                                                                       max_iterations),
        "residual_tolerance": None if residual_tolerance is None else _number(
            "--residual-tolerance", residual_tolerance)})
    code, doc = _core.find_cycle(args)
    result = CycleResult(doc)
    if code == _EXIT_NUMERICAL and result.converged and result.floquet is not None:
        # a cycle, but its multipliers failed: the Floquet status says why
        raise NumericalFailure("floquet_" + result.floquet.status, result.floquet.message, result)
    return _finish(code, result)


def floquet(model: Union[str, Model], *, set: Optional[Mapping[str, float]] = None,
            init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
            floquet: Optional[str] = None, fixed_period: bool = False,
            free: Optional[Sequence[str]] = None, periodic: Optional[Sequence[str]] = None,
            strides: Optional[int] = None, rtol: Optional[float] = None,
            atol: Optional[float] = None, t_max: Optional[float] = None,
            method: Optional[str] = None) -> FloquetResult:
    """Floquet multipliers of the stride map at the given state (normally a limit cycle's, e.g.
    ``init=cycle.init, raw_init=True``), without a search; ``floquet`` "fd" (the default) or
    "exact" and ``method`` the integrator, as in find_cycle. ``to_dict()`` is the ``floquet``
    object of ``find-cycle --json``. Raises NumericalFailure if a stride fails."""
    args = _model_args(model, set, init, raw_init)
    args.update(_integrator_args(rtol, atol, t_max, method))
    args.update({"free": _names("--free", free), "periodic": _names("--periodic", periodic),
                 "strides": None if strides is None else _integer("--strides", strides),
                 "fixed_period": bool(fixed_period), "floquet": _text("--floquet", floquet)})
    code, doc = _core.floquet(args)
    return _finish(code, FloquetResult(doc))


def continue_branch(model: Union[str, Model], *, param: str, to: float,
                    set: Optional[Mapping[str, float]] = None,
                    init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
                    from_: Optional[float] = None, step: Optional[float] = None,
                    max_step: Optional[float] = None, max_points: Optional[int] = None,
                    out: Optional[str] = None, plot: Optional[str] = None,
                    plot_y: Optional[str] = None, save: Optional[str] = None,
                    resume: Optional[str] = None, rtol: Optional[float] = None,
                    atol: Optional[float] = None, t_max: Optional[float] = None,
                    method: Optional[str] = None) -> BranchResult:
    """Follow a gait as parameter ``param`` goes to ``to`` (pseudo-arclength continuation with
    folds, period doublings and Neimark-Sacker points located), as ``hybridgait continue``
    (``from_`` is ``--from``; ``out``, ``plot``, ``save`` write the CSV, SVG and JSON files).
    Raises NumericalFailure (with the branch) unless the status is ``reached_end``."""
    args = _model_args(model, set, init, raw_init)
    args.update(_integrator_args(rtol, atol, t_max, method))
    args.update({
        "param": _text("--param", param), "to": _number("--to", to),
        "from": None if from_ is None else _number("--from", from_),
        "step": None if step is None else _number("--step", step),
        "max_step": None if max_step is None else _number("--max-step", max_step),
        "max_points": None if max_points is None else _integer("--max-points", max_points),
        "out": _text("--out", out), "plot": _text("--plot", plot),
        "plot_y": _text("--plot-y", plot_y), "save": _text("--save", save),
        "resume": _text("--resume", resume)})
    code, doc = _core.continue_branch(args)
    return _finish(code, BranchResult(doc))


def curve(model: Union[str, Model], *, type: str, param: str, to: float, with_: str,
          near: Optional[float] = None, set: Optional[Mapping[str, float]] = None,
          init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
          step: Optional[float] = None, max_step: Optional[float] = None,
          max_points: Optional[int] = None, out: Optional[str] = None,
          plot: Optional[str] = None, rtol: Optional[float] = None, atol: Optional[float] = None,
          t_max: Optional[float] = None, method: Optional[str] = None) -> "CurveResult":
    """Follow a gait's ``type`` bifurcation (``"fold"``, ``"period_doubling"``,
    ``"neimark_sacker"``) in two parameters, as ``hybridgait curve``: located on the branch in
    ``with_`` (``--with``; the one nearest ``near`` if given), then followed as ``param`` goes to
    ``to``. Raises NumericalFailure (with the curve) unless the status is ``reached_end``."""
    args = _model_args(model, set, init, raw_init)
    args.update(_integrator_args(rtol, atol, t_max, method))
    second = _text("--with", with_)
    args.update({
        "type": _text("--type", type), "param": _text("--param", param),
        "to": _number("--to", to), "with": second,
        "near": None if near is None else f"{second}={_number('--near', near)}",
        "step": None if step is None else _number("--step", step),
        "max_step": None if max_step is None else _number("--max-step", max_step),
        "max_points": None if max_points is None else _integer("--max-points", max_points),
        "out": _text("--out", out), "plot": _text("--plot", plot)})
    code, doc = _core.curve(args)
    return _finish(code, CurveResult(doc))


class BifurcationsResult(_Result):
    """The result of :func:`bifurcations` (``to_dict()``: ``hybridgait bifurcations --json``).

    ``parameter``, ``parameters``, ``strides`` and ``branches``: one :class:`BranchResult` per
    branch of the tree, each with ``id``, ``parent`` (None for the first), ``period``, ``depth``
    and ``born_at`` (``{"type", "value", "index"}`` or None) besides the branch's own attributes;
    its ``bifurcations`` carry ``criticality``, ``normal_form_coefficient`` and ``children``.
    """

    def __init__(self, doc):
        super().__init__(doc)
        self.model: str = doc["model"]
        self.parameter: str = doc["parameter"]
        self.parameters: Dict[str, Any] = doc["parameters"]
        self.strides: int = doc["strides"]
        self.branches: List[BranchResult] = []
        for b in doc["branches"]:
            d = dict(b)
            for key in ("model", "parameter", "parameters", "unknowns", "outputs"):
                d[key] = doc[key]
            r = BranchResult(d)
            r.id, r.parent, r.period = b["id"], b["parent"], b["period"]
            r.depth, r.born_at = b["depth"], b["born_at"]
            self.branches.append(r)


def bifurcations(model: Union[str, Model], *, param: str, to: float,
                 set: Optional[Mapping[str, float]] = None,
                 init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
                 from_: Optional[float] = None, max_period: Optional[int] = None,
                 max_depth: Optional[int] = None, switch_at: Optional[float] = None,
                 step: Optional[float] = None, max_step: Optional[float] = None,
                 max_points: Optional[int] = None, out: Optional[str] = None,
                 plot: Optional[str] = None, plot_y: Optional[str] = None,
                 save: Optional[str] = None, rtol: Optional[float] = None,
                 atol: Optional[float] = None, t_max: Optional[float] = None,
                 method: Optional[str] = None) -> BifurcationsResult:
    """The bifurcation diagram in ``param`` up to ``to``, as ``hybridgait bifurcations``: the gait
    continued, switched at every period doubling and branch point (up to ``max_period`` and
    ``max_depth``), every new branch continued. Raises NumericalFailure (with the tree) if the
    first branch does not reach ``to`` or a switch finds no new branch."""
    args = _model_args(model, set, init, raw_init)
    args.update(_integrator_args(rtol, atol, t_max, method))
    args.update({
        "param": _text("--param", param), "to": _number("--to", to),
        "from": None if from_ is None else _number("--from", from_),
        "max_period": None if max_period is None else _integer("--max-period", max_period),
        "max_depth": None if max_depth is None else _integer("--max-depth", max_depth),
        "switch_at": None if switch_at is None else _number("--switch-at", switch_at),
        "step": None if step is None else _number("--step", step),
        "max_step": None if max_step is None else _number("--max-step", max_step),
        "max_points": None if max_points is None else _integer("--max-points", max_points),
        "out": _text("--out", out), "plot": _text("--plot", plot),
        "plot_y": _text("--plot-y", plot_y), "save": _text("--save", save)})
    code, doc = _core.bifurcations(args)
    return _finish(code, BifurcationsResult(doc))


def optimize(model: Union[str, Model], *, vary: Sequence[str], objective: Optional[str] = None,
             bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
             algorithm: Optional[str] = None, max_evals: Optional[int] = None,
             floquet: Optional[str] = None, max_multiplier: Optional[float] = None,
             quiet: bool = True, set: Optional[Mapping[str, float]] = None,
             init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
             rtol: Optional[float] = None, atol: Optional[float] = None,
             t_max: Optional[float] = None, method: Optional[str] = None) -> OptimizeResult:
    """Minimize stride output ``objective`` over the parameters ``vary`` while the gait stays a
    limit cycle (NLopt), as ``hybridgait optimize``; ``bounds`` maps a varied parameter to (lo,
    hi); ``objective="max_abs_multiplier"`` minimizes the largest Floquet multiplier modulus and
    ``max_multiplier`` bounds it (with ``algorithm="cobyla"``). ``quiet=False`` prints the command line's progress lines on stderr. Raises
    NumericalFailure (with the result) unless the status is ``optimized``."""
    args = _model_args(model, set, init, raw_init)
    args.update(_integrator_args(rtol, atol, t_max, method))
    b = []
    if bounds is not None:
        if not isinstance(bounds, Mapping):
            raise InvalidArgumentError("bounds must be a dict of name: (lo, hi)")
        for name, pair in bounds.items():
            try:
                lo, hi = pair
            except (TypeError, ValueError):
                raise InvalidArgumentError(
                    f"bounds of {name!r} must be a pair (lo, hi); got {pair!r}") from None
            b.append(f"{name}={_number('--bounds ' + name + ' (LO)', lo)}:"
                     f"{_number('--bounds ' + name + ' (HI)', hi)}")
    args.update({"vary": _names("--vary", vary), "objective": _text("--objective", objective),
                 "bounds": b, "algorithm": _text("--algorithm", algorithm),
                 "max_evals": None if max_evals is None else _integer("--max-evals", max_evals),
                 "floquet": _text("--floquet", floquet), "quiet": bool(quiet),
                 "max_multiplier": None if max_multiplier is None
                 else _number("--max-multiplier", max_multiplier)})
    code, doc = _core.optimize(args)
    return _finish(code, OptimizeResult(doc))


def study(file: str, *, out: Optional[str] = None, threads: Optional[int] = None,
          quiet: bool = True, resume: bool = False) -> StudyResult:
    """Run a study file (TOML) as ``hybridgait study FILE --out DIR``: its jobs in order, every
    result into the folder ``out`` (default ``study-NAME`` in the working directory); grid jobs on
    ``threads`` worker threads (``--threads``; default all cores). ``quiet=False`` prints the grid
    jobs' progress lines on stderr (``-q`` is the default here, as in ``optimize()``);
    ``resume=True`` continues the grid jobs of an earlier run into the same ``out`` from their
    checkpoints (``--resume``). Raises NumericalFailure (with the result) if a job failed."""
    code, doc = _core.study({"file": _text("file", file), "out": _text("--out", out),
                             "threads": None if threads is None else _integer("--threads", threads),
                             "quiet": bool(quiet), "resume": bool(resume)})
    return _finish(code, StudyResult(doc))


# ---------------------------------------------------------------------------------------------
# Models written in Python

from ._python_model import PythonModel, register_model, unregister_model  # noqa: E402
from ._python_model import _registered_name  # noqa: E402
