"""The models: every registered model's description (states, parameters with their ranges,
events, section, outputs) as :class:`Model`, its stride map and stride Jacobian, and the loading
of model files and plugins."""

from __future__ import annotations

import copy as _copy
import os as _os
import threading as _threading
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as _np

from . import _native
from ._errors import InvalidArgumentError, NumericalFailure, UnknownNameError
from ._kwargs import _job_args, _names, _number, _text
from ._results import _floats

if TYPE_CHECKING:  # for the annotations only (the modules import this one)
    from ._python_model import PythonModel
    from ._results import (BranchResult, CycleResult, FloquetResult, OptimizeResult,
                           SimulationResult)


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
            _models_cache = {d["name"]: d for d in _native.core.models()}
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
        from . import _calls

        return _calls.simulate(self.name, **kwargs)

    def find_cycle(self, **kwargs) -> "CycleResult":
        """:func:`hybridgait.find_cycle` of this model."""
        from . import _calls

        return _calls.find_cycle(self.name, **kwargs)

    def floquet(self, **kwargs) -> "FloquetResult":
        """:func:`hybridgait.floquet` of this model."""
        from . import _calls

        return _calls.floquet(self.name, **kwargs)

    def continue_branch(self, **kwargs) -> "BranchResult":
        """:func:`hybridgait.continue_branch` of this model."""
        from . import _calls

        return _calls.continue_branch(self.name, **kwargs)

    def optimize(self, **kwargs) -> "OptimizeResult":
        """:func:`hybridgait.optimize` of this model."""
        from . import _calls

        return _calls.optimize(self.name, **kwargs)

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
            # Typed through the stride map's field declarations (those of find-cycle).
            args = _job_args("stride_map", "stride_map",
                             {"free": free, "periodic": periodic, "strides": strides,
                              "rtol": rtol, "atol": atol, "t_max": t_max, "method": method})
            args["model"] = self.name
            m = _native.core.StrideMap(args)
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
    from ._python_model import PythonModel, _registered_name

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
    name = _native.core.load_model_file(_os.path.abspath(_text("path", path)))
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
    names = _native.core.load_plugin(_text("path", path))
    _model_docs(refresh=True)
    return names
