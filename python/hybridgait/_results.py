"""The result objects: attributes with the result struct's vectors and matrices as NumPy arrays
(copied from the C++ result, python/src/hybridgait_module.cc) and the names of their entries, and
``to_dict()``, the document the command line's ``--json`` prints for the same inputs (made from the
same struct by the job layer's XJobToJson). A study's results are read from the documents its jobs
wrote."""

from __future__ import annotations

import copy as _copy
import json as _json
import os as _os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as _np

def _floats(values: Iterable[Any]) -> _np.ndarray:
    """A float array from JSON numbers; null (a non-finite value) becomes NaN."""
    return _np.array([_np.nan if v is None else v for v in values], dtype=float)


def _float(v: Any) -> float:
    """A float from a JSON number; null (a non-finite value) becomes NaN."""
    return _np.nan if v is None else float(v)


def _named(d: Optional[Mapping[str, Any]],
           values: Optional[_np.ndarray] = None) -> Tuple[List[str], _np.ndarray]:
    """The names of a document's {name: value} and the values: ``values`` (the result struct's own
    array, from the C++ module) if given, else the document's numbers."""
    if not d:
        return [], _np.zeros(0)
    return list(d.keys()), (values if values is not None else _floats(d.values()))


def _complex(pairs: Iterable[Sequence[Any]]) -> _np.ndarray:
    return _np.array([complex(_np.nan if re is None else re, _np.nan if im is None else im)
                      for re, im in pairs], dtype=complex)


class _Result:
    """A result: attributes with NumPy arrays (the result struct's, from the C++ module), and
    to_dict(), the command line's --json document made from the same struct."""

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



class SimulationResult(_Result):
    """The result of :func:`simulate` (``to_dict()``: ``hybridgait simulate --json``).

    ``state_names``, ``initial_state``, ``final_state`` (arrays), ``discrete_state_names``,
    ``final_discrete_state``, ``strides``, ``t_final``, ``events`` (list of dicts),
    ``event_times``, ``event_names``, ``counters``; with ``output_interval``: ``t`` (sample
    times), ``trajectory`` (samples x states), ``discrete_trajectory``, ``columns`` (the CSV's).
    """

    def __init__(self, doc, arrays=None):
        super().__init__(doc)
        a = arrays or {}
        self.model: str = doc["model"]
        self.parameters: Dict[str, Any] = doc["parameters"]
        self.state_names, self.initial_state = _named(doc["initial_state"], a.get("initial_state"))
        self.discrete_state_names, self.initial_discrete_state = _named(
            doc["initial_discrete_state"], a.get("initial_discrete_state"))
        _, self.final_state = _named(doc["final_state"], a.get("final_state"))
        _, self.final_discrete_state = _named(doc["final_discrete_state"],
                                              a.get("final_discrete_state"))
        self.strides: int = doc["strides"]
        self.t_final: float = _np.nan if doc["t_final"] is None else doc["t_final"]
        self.events: List[Dict[str, Any]] = doc["events"]
        self.event_times: _np.ndarray = _floats(e["time"] for e in self.events)
        self.event_names: List[str] = [e["name"] for e in self.events]
        self.counters: Dict[str, int] = doc["counters"]
        samples = a.get("samples")
        self.columns: Optional[List[str]] = a.get("columns") if samples is not None else None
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
    ``nontrivial`` (the non-trivial ones), ``max_abs``, ``stable``, ``method``, ``monodromy``
    (the monodromy matrix on the section's coordinates, or None where it is not at hand)."""

    def __init__(self, doc, arrays=None):
        super().__init__(doc)
        a = arrays or {}
        self.method: str = doc["method"]
        self.flow_multiplier: str = doc["flow_multiplier"]
        self.multipliers: _np.ndarray = (
            a["multipliers"] if "multipliers" in a else _complex(doc["multipliers"]))
        self.monodromy: Optional[_np.ndarray] = a.get("monodromy")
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

    def __init__(self, doc, arrays=None):
        super().__init__(doc)
        a = arrays or {}
        self.model: str = doc["model"]
        self.parameters: Optional[Dict[str, Any]] = doc["parameters"]
        self.converged: bool = doc["converged"]
        self.residual: float = _np.nan if doc["residual"] is None else doc["residual"]
        self.iterations: int = doc["iterations"]
        self.shooting: str = doc.get("shooting", "single")
        self.segments: int = doc.get("segments", 1)
        self.unknowns: List[str] = list(doc["unknowns"]) if doc.get("unknowns") else []
        self.state_names, self.state = _named(doc["state"], a.get("state"))
        self.discrete_state_names, self.discrete_state = _named(doc["discrete_state"],
                                                                a.get("discrete_state"))
        self.stride_time: float = _np.nan if doc["stride_time"] is None else doc["stride_time"]
        self.speed: Optional[float] = doc["speed"]
        self.outputs: Dict[str, Any] = doc["outputs"]
        self.events: List[Dict[str, Any]] = doc["events"]
        self.floquet: Optional[FloquetResult] = (
            None if doc["floquet"] is None else FloquetResult(doc["floquet"], a.get("floquet")))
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
    dicts: type, located, values, interpolated, state, multipliers, iterations, index, bracket), ``start`` (the bifurcation on the branch in ``second``),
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

    def __init__(self, doc, arrays=None):
        super().__init__(doc)
        a = arrays or {}
        self.model: str = doc["model"]
        self.parameter: str = doc["parameter"]
        self.parameters: Dict[str, Any] = doc["parameters"]
        self.unknown_names: List[str] = list(doc["unknowns"])
        points = doc["points"]
        self.points: List[Dict[str, Any]] = points
        self.state_names: List[str] = list(points[0]["state"].keys()) if points else []
        self.output_names: List[str] = list(doc["outputs"])
        if "values" in a:  # the branch's own arrays (hybridgait_module.cc, BranchArrays)
            self.values: _np.ndarray = a["values"]
            self.states: _np.ndarray = a["states"]
            self.unknowns: _np.ndarray = a["unknowns"]
            self.outputs: _np.ndarray = a["outputs"]
            self.multipliers: _np.ndarray = a["multipliers"]
        else:  # a document read from a file (a study's)
            self.values = _floats(p["value"] for p in points)
            self.states = _np.array(
                [_floats(p["state"].values()) for p in points], dtype=float).reshape(
                    len(points), len(self.state_names))
            self.unknowns = _np.array(
                [_floats(p["unknowns"].values()) for p in points], dtype=float).reshape(
                    len(points), len(self.unknown_names))
            self.outputs = _np.array(
                [_floats(p["outputs"][name] for name in self.output_names) for p in points],
                dtype=float).reshape(len(points), len(self.output_names))
            k = max((len(p["multipliers"]) for p in points), default=0)
            self.multipliers = _np.full((len(points), k), _np.nan + 0j)
            for i, p in enumerate(points):
                m = _complex(p["multipliers"])
                self.multipliers[i, :len(m)] = m
        self.stride_time: _np.ndarray = _floats(p["stride_time"] for p in points)
        self.speed: _np.ndarray = _floats(p["speed"] for p in points)
        self.max_abs_multiplier: _np.ndarray = _floats(p["max_abs_multiplier"] for p in points)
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

    def __init__(self, doc, arrays=None):
        super().__init__(doc)
        a = arrays or {}
        self.model: str = doc["model"]
        self.objective: str = doc["objective"]
        self.algorithm: str = doc["algorithm"]
        self.start_objective = doc["start_objective"]
        self.final_objective = doc["final_objective"]
        self.parameters: Dict[str, Any] = doc["parameters"]
        self.varied, self.values = _named(doc["parameters"], a.get("values"))
        _, self.start_values = _named(doc["start_parameters"], a.get("start_values"))
        self.bounds: Dict[str, List[float]] = doc["bounds"]
        self.periodicity_residual = doc["periodicity_residual"]
        self.cycle: Optional[CycleResult] = (
            None if not doc.get("cycle") else CycleResult(doc["cycle"], a.get("cycle")))
        self.evaluations: int = doc["evaluations"]
        self.rejected: int = doc["rejected"]
        self.nlopt_result: int = doc["nlopt_result"]
        self.nlopt_result_name: str = doc["nlopt_result_name"]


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


# A study job's kind -> the result class of its JSON document (the subcommand's --json).
class OptimalGaitsResult(_Result):
    """An optimal_gaits study job's result (its JSON file): ``param`` (the swept parameter, or
    ``"max_multiplier"``), ``objective``, ``varied`` (names), ``values`` (the swept values, an
    array), ``optimal`` (each value's final objective, NaN where its optimization failed),
    ``succeeded`` (the values optimized), ``warm_starts`` (the index each value started from, -1
    for the job's start) and ``points``: each value's :class:`OptimizeResult`.
    """

    def __init__(self, doc):
        super().__init__(doc)
        self.model: str = doc["model"]
        self.param: str = doc["param"]
        self.objective: str = doc["objective"]
        self.varied: List[str] = doc["varied"]
        self.succeeded: int = doc["succeeded"]
        points = doc["points"]
        self.values = _floats(p["value"] for p in points)
        self.optimal = _floats(p["final_objective"] if p["status"] in ("optimized", "not_improved")
                               else None for p in points)
        self.warm_starts: List[int] = [-1 if p["warm_start"] is None else p["warm_start"]
                                       for p in points]
        self.points: List[OptimizeResult] = [OptimizeResult(dict(p, model=doc["model"]))
                                             for p in points]


_STUDY_RESULT_KINDS = {"simulate": SimulationResult, "find_cycle": CycleResult,
                       "continue": BranchResult, "optimize": OptimizeResult,
                       "bifurcation_diagram": BifurcationsResult,
                       "bifurcation_curve": CurveResult, "optimal_gaits": OptimalGaitsResult}


class StudyResult(_Result):
    """The result of :func:`study` (``to_dict()``: ``hybridgait study --json``, the summary).

    ``name``, ``out`` (the results folder), ``jobs`` (list of dicts), and ``results``: each job's
    result object (:class:`SimulationResult`, :class:`CycleResult`, :class:`BranchResult`) read
    from its JSON file, by job name (:class:`OptimizeResult` of an optimize job,
    :class:`BifurcationsResult` of a bifurcation_diagram job, :class:`CurveResult` of a
    bifurcation_curve job, :class:`OptimalGaitsResult` of an optimal_gaits job; a grid job's document as a dict in ``documents``).
    """

    def __init__(self, doc):
        super().__init__(doc)
        self.name: str = doc["study"]
        self.out: str = doc["out"]
        self.jobs: List[Dict[str, Any]] = doc["jobs"]
        self.results: Dict[str, _Result] = {}
        self.documents: Dict[str, Dict[str, Any]] = {}
        for job in self.jobs:
            f = job.get("files", {}).get("json")
            if not f:
                continue
            with open(_os.path.join(self.out, f)) as fh:
                d = _json.load(fh)
            kind = _STUDY_RESULT_KINDS.get(job["kind"])
            if kind is not None:
                self.results[job["name"]] = kind(d)
            else:
                self.documents[job["name"]] = d

    def __repr__(self) -> str:
        return f"<StudyResult {self.name} status={self.status!r} jobs={len(self.jobs)}>"
