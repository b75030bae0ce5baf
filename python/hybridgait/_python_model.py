"""Models written in Python: the base class :class:`PythonModel` and :func:`register_model`.

A model is a subclass of :class:`PythonModel` that declares its layout as class attributes and
defines its hybrid dynamics as methods on NumPy arrays; :func:`register_model` puts it into the
process's model registry under its name, next to the built-in models, so that every analysis
takes it by name or as the object: simulate, find_cycle, floquet, continue_branch, optimize,
study (its sweeps and basins included) and :func:`hybridgait.model`'s stride map.

The C++ side (python/src/python_model.cc) calls the methods with the GIL held only around each
call; arrays passed in are valid during the call only (copy one to keep it).
"""

from __future__ import annotations

import math as _math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from ._errors import InvalidArgumentError
from ._models import Model, _forget_models, _models_lock
from ._native import core as _core

_INF = float("inf")
_DIRECTIONS = {"rising": 1, "falling": -1, "either": 0, 1: 1, -1: -1, 0: 0}


class PythonModel:
    """Base class of a model written in Python.

    Declare, as class attributes (tuples or dicts; see docs/model_authors_guide.md):

    - ``name`` (str, required: the name analyses know it by), ``description``;
    - ``states``: the continuous states, each ``(name, unit, default, description)`` or a dict with
      those keys and optional ``lower``, ``upper``, ``lower_open``, ``upper_open``;
    - ``discrete_states`` and ``parameters``: as ``states`` (parameters' bounds are their domain);
    - ``event_specs``: each a name, ``(name, direction)``, ``(name, direction, priority,
      description)`` or a dict; direction ``"rising"`` (default), ``"falling"`` or ``"either"``;
    - ``section``: dict with ``free``, ``periodic``, ``dependent``, ``fixed`` (lists of state
      names) and ``description``; by default every state is free and periodic;
    - ``outputs``: the stride outputs besides ``stride_time``: ``(name, unit, description)`` for a
      quantity summed over strides (computed by ``stride_outputs``), or a dict with ``ratio:
      (numerator, denominator)`` for a ratio of two summed ones (e.g. speed).

    Define, on NumPy float64 arrays ``y`` (continuous state), ``z`` (discrete), ``p`` (parameters):

    - ``flow(t, y, z, p)`` -> dy/dt, shape (ny,);
    - ``events(t, y, z, p)`` -> the guard values, shape (ne,); event i fires when its guard
      crosses zero in its direction while it is active;
    - ``jump(event, t, y_minus, z_minus, p)`` -> ``(y_plus, z_plus, ends_stride)``.

    Optional (leave them ``None`` to get the default):

    - ``active(event, t, y, z, p)`` -> bool (default: every event armed);
    - ``complete_section(y, z, p)`` -> y with the section's dependent coordinates recomputed
      (required if the section has dependent coordinates);
    - ``stride_outputs(y_start, z_start, y_minus, z_minus, y_end, z_end, p, duration)`` -> the
      summed outputs of one stride, shape (number of summed outputs,);
    - ``flow_jacobian(t, y, z, p)`` -> d flow / d y, shape (ny, ny) (row i: entry i);
      ``jump_jacobian(event, t, y_minus, z_minus, p)`` -> d y_plus / d y_minus;
      ``event_gradient(event, t, y, z, p)`` -> d g_event / d y, shape (ny,);
      ``complete_section_jacobian(y, z, p)`` -> d y_out / d y. Exact Floquet multipliers, exact
      stride Jacobians, optimize and ``method="bdf"`` need ``flow_jacobian`` and
      ``jump_jacobian`` (an error names what is missing); without ``event_gradient`` and
      ``complete_section_jacobian`` central differences stand in (relative error about 1e-11).

    An exception raised in any of them reaches the caller of the analysis as that exception,
    with its traceback; a NaN from ``flow`` or ``jump`` fails the stride as for a built-in model
    (:class:`hybridgait.NumericalFailure`; a simulation's status ``non_finite_state``), and a
    NaN from any other method raises NumericalFailure with status ``non_finite_state``.
    """

    name: str = ""
    description: str = ""
    states: Sequence[Any] = ()
    discrete_states: Sequence[Any] = ()
    parameters: Sequence[Any] = ()
    event_specs: Sequence[Any] = ()
    section: Optional[Mapping[str, Any]] = None
    outputs: Sequence[Any] = ()

    def flow(self, t, y, z, p):
        raise NotImplementedError

    def events(self, t, y, z, p):
        raise NotImplementedError

    def jump(self, event, t, y_minus, z_minus, p):
        raise NotImplementedError

    active = None
    complete_section = None
    stride_outputs = None
    flow_jacobian = None
    event_gradient = None
    jump_jacobian = None
    complete_section_jacobian = None

    def __repr__(self) -> str:
        return f"<hybridgait.PythonModel {self.name or type(self).__name__}>"


# ---------------------------------------------------------------------------------------------
# The declaration, checked and normalized for the C++ side


def _fail(model: PythonModel, what: str) -> None:
    raise InvalidArgumentError(f"Python model '{model.name or type(model).__name__}': {what}")


def _real(model, where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(value)  # NumPy scalars
        except (TypeError, ValueError):
            _fail(model, f"{where} must be a number; got {value!r}")
    return float(value)


def _variable(model, where: str, entry: Any) -> Dict[str, Any]:
    keys = ("name", "unit", "default", "description")
    if isinstance(entry, Mapping):
        unknown = set(entry) - set(keys) - {"lower", "upper", "lower_open", "upper_open"}
        if unknown:
            _fail(model, f"{where} has unknown keys {sorted(unknown)}; known: name, unit, default, "
                  "description, lower, upper, lower_open, upper_open")
        d = dict(entry)
    elif isinstance(entry, (tuple, list)) and 1 <= len(entry) <= 4:
        d = dict(zip(keys, entry))
    else:
        _fail(model, f"{where} must be (name, unit, default, description) or a dict; got {entry!r}")
    name = d.get("name")
    if not isinstance(name, str) or not name:
        _fail(model, f"{where} needs a name (a non-empty string); got {name!r}")
    out = {"name": name, "unit": str(d.get("unit", "1")),
           "default": _real(model, f"{where} ({name}) default", d.get("default", 0.0)),
           "description": str(d.get("description", "")),
           "lower": _real(model, f"{where} ({name}) lower", d.get("lower", -_INF)),
           "upper": _real(model, f"{where} ({name}) upper", d.get("upper", _INF)),
           "lower_open": bool(d.get("lower_open", False)),
           "upper_open": bool(d.get("upper_open", False))}
    if not _math.isfinite(out["default"]):
        _fail(model, f"{where} ({name}) default must be finite; got {out['default']!r}")
    return out


def _layout(model, attr: str) -> List[Dict[str, Any]]:
    entries = getattr(model, attr)
    if isinstance(entries, (str, Mapping)) or not isinstance(entries, Sequence):
        _fail(model, f"{attr} must be a list of entries; got {entries!r}")
    return [_variable(model, f"{attr}[{i}]", e) for i, e in enumerate(entries)]


def _event(model, i: int, entry: Any) -> Dict[str, Any]:
    where = f"event_specs[{i}]"
    keys = ("name", "direction", "priority", "description")
    if isinstance(entry, str):
        d = {"name": entry}
    elif isinstance(entry, Mapping):
        d = dict(entry)
    elif isinstance(entry, (tuple, list)) and 1 <= len(entry) <= 4:
        d = dict(zip(keys, entry))
    else:
        _fail(model, f"{where} must be a name, (name, direction, priority, description) or a "
              f"dict; got {entry!r}")
    name = d.get("name")
    if not isinstance(name, str) or not name:
        _fail(model, f"{where} needs a name (a non-empty string); got {name!r}")
    direction = d.get("direction", "rising")
    if (isinstance(direction, bool) or not isinstance(direction, (str, int))
            or direction not in _DIRECTIONS):
        _fail(model, f"{where} ({name}): direction must be 'rising', 'falling' or 'either'; got "
              f"{direction!r}")
    priority = d.get("priority", 0)
    if isinstance(priority, bool) or not isinstance(priority, int):
        _fail(model, f"{where} ({name}): priority must be an integer; got {priority!r}")
    return {"name": name, "direction": _DIRECTIONS[direction], "priority": priority,
            "description": str(d.get("description", ""))}


def _section(model, state_names: List[str]) -> Dict[str, Any]:
    s = model.section
    if s is None:
        s = {}
    if not isinstance(s, Mapping):
        _fail(model, f"section must be a dict with free, periodic, dependent, fixed; got {s!r}")
    unknown = set(s) - {"free", "periodic", "dependent", "fixed", "description"}
    if unknown:
        _fail(model, f"section has unknown keys {sorted(unknown)}; known: free, periodic, "
              "dependent, fixed, description")
    out: Dict[str, Any] = {}
    for key in ("dependent", "fixed", "free", "periodic"):
        names = s.get(key)
        if names is None:
            names = ([] if key in ("dependent", "fixed") else
                     [n for n in state_names if n not in out["dependent"] + out["fixed"]])
        if isinstance(names, str) or not all(isinstance(n, str) for n in names):
            _fail(model, f"section['{key}'] must be a list of state names; got {names!r}")
        out[key] = list(names)
    out["description"] = str(s.get("description", ""))
    return out


def _output(model, i: int, entry: Any) -> Dict[str, Any]:
    where = f"outputs[{i}]"
    if isinstance(entry, Mapping):
        d = dict(entry)
    elif isinstance(entry, (tuple, list)) and 1 <= len(entry) <= 3:
        d = dict(zip(("name", "unit", "description"), entry))
    else:
        _fail(model, f"{where} must be (name, unit, description) or a dict; got {entry!r}")
    name = d.get("name")
    if not isinstance(name, str) or not name:
        _fail(model, f"{where} needs a name (a non-empty string); got {name!r}")
    ratio = d.get("ratio")
    if ratio is not None:
        if (isinstance(ratio, str) or len(ratio) != 2
                or not all(isinstance(n, str) for n in ratio)):
            _fail(model, f"{where} ({name}): ratio must be (numerator, denominator), two output "
                  f"names; got {ratio!r}")
        ratio = list(ratio)
    return {"name": name, "unit": str(d.get("unit", "1")),
            "description": str(d.get("description", "")), "ratio": ratio,
            "positive_denominator": bool(d.get("positive_denominator", False))}


def _spec(model: PythonModel) -> Dict[str, Any]:
    if not isinstance(model.name, str) or not model.name:
        _fail(model, "name must be a non-empty string (the name analyses know the model by)")
    for method in ("flow", "events", "jump"):
        if getattr(type(model), method) is getattr(PythonModel, method):
            _fail(model, f"define {method}() (see help(hybridgait.PythonModel))")
    states = _layout(model, "states")
    spec: Dict[str, Any] = {
        "name": model.name, "description": str(model.description),
        "states": states, "discrete_states": _layout(model, "discrete_states"),
        "parameters": _layout(model, "parameters"),
        "events": [_event(model, i, e) for i, e in enumerate(model.event_specs)],
        "section": _section(model, [v["name"] for v in states]),
        "outputs": [_output(model, i, e) for i, e in enumerate(model.outputs)],
        "flow": model.flow, "events_fn": model.events, "jump": model.jump}
    for optional in ("active", "complete_section", "stride_outputs", "flow_jacobian",
                     "event_gradient", "jump_jacobian", "complete_section_jacobian"):
        f = getattr(model, optional)
        if f is not None and not callable(f):
            _fail(model, f"{optional} must be a method or None; got {f!r}")
        spec[optional] = f
    if not spec["events"]:
        _fail(model, "declares no events in event_specs; a hybrid model needs at least one")
    return spec


# ---------------------------------------------------------------------------------------------
# The registry

_registered: Dict[str, PythonModel] = {}


def register_model(model: Union[PythonModel, type]) -> Model:
    """Put the Python model ``model`` (a :class:`PythonModel` instance, or a subclass, which is
    instantiated without arguments) into the process's model registry under ``model.name``;
    returns its :class:`hybridgait.Model`. Registering a name again replaces the earlier Python
    model; a built-in model's name is refused (InvalidArgumentError)."""
    if isinstance(model, type) and issubclass(model, PythonModel):
        model = model()
    if not isinstance(model, PythonModel):
        raise InvalidArgumentError(
            f"register_model takes a hybridgait.PythonModel subclass or instance; got {model!r}")
    spec = _spec(model)
    with _models_lock:
        _core._register_python_model(model, spec)
        _registered[model.name] = model
    _forget_models()
    return Model(model.name)


def unregister_model(model: Union[str, PythonModel]) -> None:
    """Remove a Python model registered by :func:`register_model` (by name or object)."""
    name = model.name if isinstance(model, PythonModel) else model
    if not isinstance(name, str):
        raise InvalidArgumentError(
            f"unregister_model takes a model name or a PythonModel; got {model!r}")
    with _models_lock:
        _core._unregister_python_model(name)
        _registered.pop(name, None)
    _forget_models()


def _registered_name(model: PythonModel) -> str:
    """The name of ``model``, registered first unless it is already (as this very object)."""
    if _registered.get(model.name) is not model:
        register_model(model)
    return model.name
