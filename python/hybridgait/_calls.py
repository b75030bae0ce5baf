"""The numerical calls: simulate, find_cycle, floquet, continue_branch, curve, bifurcations,
optimize and study. Each takes the command line's flags as keyword arguments, checks their types
(_kwargs.py), and hands them to the C++ module, which runs the library's job (hybridgait/jobs/
jobs.h: resolved, checked once, run, its files written) and returns the exit code, the ``--json``
document and the result's arrays; a numerical outcome that is not a success raises
:class:`NumericalFailure` with the result."""

from __future__ import annotations

from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

from . import _models, _native
from ._errors import InvalidArgumentError, NumericalFailure
from ._kwargs import _integer, _job_args, _optional, _text
from ._results import (BifurcationsResult, BranchResult, CurveResult, CycleResult,
                       FloquetResult, OptimizeResult, SimulationResult, StudyResult, _Result)


def _model_name(model: Union[str, "_models.Model", Any]) -> str:
    from ._python_model import PythonModel, _registered_name

    if isinstance(model, PythonModel):
        name = _registered_name(model)
    else:
        name = model.name if isinstance(model, _models.Model) else model
    if not isinstance(name, str):
        raise InvalidArgumentError(f"model must be a model name (string) or a Model; got {name!r}")
    return name


def _call_args(kind: str, call: str, given: Mapping[str, Any]) -> Dict[str, Any]:
    """A job call's keyword arguments (``locals()`` of the call: ``model``, its named keywords and
    ``options``, the job's further fields) as the C++ module's typed values, through the job
    layer's field declarations (_kwargs._job_args)."""
    kw = dict(given)
    model = kw.pop("model")
    kw.update(kw.pop("options"))
    args = _job_args(kind, call, kw)
    args["model"] = _model_name(model)
    return args


def _finish(code: int, result: _Result):
    if code == _native.EXIT_NUMERICAL:
        raise NumericalFailure(result.status, result.message, result)
    return result


def simulate(model: Union[str, _models.Model], *, set: Optional[Mapping[str, float]] = None,
             init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
             strides: Optional[int] = None, max_events: Optional[int] = None,
             output_interval: Optional[float] = None, rtol: Optional[float] = None,
             atol: Optional[float] = None, t_max: Optional[float] = None,
             method: Optional[str] = None, out: Optional[str] = None,
             **options: Any) -> SimulationResult:
    """Simulate ``strides`` strides from the model's default (or ``init``) state, as ``hybridgait
    simulate``. With ``output_interval`` (as ``--output-interval``), the result also has the
    trajectory sampled every ``output_interval`` and on both sides of every event (the rows of
    ``--out``); ``out`` writes them as the CSV ``--out`` writes. Raises NumericalFailure (with
    the result) unless the status is ``completed``."""
    args = _call_args("simulate", "simulate", locals())
    code, doc, arrays = _native.core.simulate(args)
    return _finish(code, SimulationResult(doc, arrays))


def find_cycle(model: Union[str, _models.Model], *, set: Optional[Mapping[str, float]] = None,
               init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
               free: Optional[Sequence[str]] = None, periodic: Optional[Sequence[str]] = None,
               floquet: Optional[str] = None, fixed_period: bool = False,
               strides: Optional[int] = None, shooting: Optional[str] = None,
               segments: Optional[int] = None,
               max_iterations: Optional[int] = None, residual_tolerance: Optional[float] = None,
               rtol: Optional[float] = None, atol: Optional[float] = None,
               t_max: Optional[float] = None, method: Optional[str] = None,
               **options: Any) -> CycleResult:
    """Find a limit cycle from the default (or ``init``) guess, with its Floquet multipliers
    (``floquet``: "fd", "exact" or "none"), as ``hybridgait find-cycle`` (``shooting``: "single"
    or "multiple", with ``segments`` segments of whole strides). Raises NumericalFailure
    (with the result) if no cycle is found or the multipliers failed."""
    args = _call_args("find_cycle", "find_cycle", locals())
    code, doc, arrays = _native.core.find_cycle(args)
    result = CycleResult(doc, arrays)
    if code == _native.EXIT_NUMERICAL and result.converged and result.floquet is not None:
        # a cycle, but its multipliers failed: the Floquet status says why
        raise NumericalFailure("floquet_" + result.floquet.status, result.floquet.message, result)
    return _finish(code, result)


def floquet(model: Union[str, _models.Model], *, set: Optional[Mapping[str, float]] = None,
            init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
            floquet: Optional[str] = None, fixed_period: bool = False,
            free: Optional[Sequence[str]] = None, periodic: Optional[Sequence[str]] = None,
            strides: Optional[int] = None, rtol: Optional[float] = None,
            atol: Optional[float] = None, t_max: Optional[float] = None,
            method: Optional[str] = None, **options: Any) -> FloquetResult:
    """Floquet multipliers of the stride map at the given state (normally a limit cycle's, e.g.
    ``init=cycle.init, raw_init=True``), without a search; ``floquet`` "fd" (the default) or
    "exact" and ``method`` the integrator, as in find_cycle. ``to_dict()`` is the ``floquet``
    object of ``find-cycle --json``. Raises NumericalFailure if a stride fails."""
    args = _call_args("floquet", "floquet", locals())
    code, doc, arrays = _native.core.floquet(args)
    return _finish(code, FloquetResult(doc, arrays))


def continue_branch(model: Union[str, _models.Model], *, param: str, to: float,
                    set: Optional[Mapping[str, float]] = None,
                    init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
                    from_: Optional[float] = None, step: Optional[float] = None,
                    max_step: Optional[float] = None, max_points: Optional[int] = None,
                    out: Optional[str] = None, plot: Optional[str] = None,
                    plot_y: Optional[str] = None, save: Optional[str] = None,
                    resume: Optional[str] = None, rtol: Optional[float] = None,
                    atol: Optional[float] = None, t_max: Optional[float] = None,
                    method: Optional[str] = None, **options: Any) -> BranchResult:
    """Follow a gait as parameter ``param`` goes to ``to`` (pseudo-arclength continuation with
    folds, period doublings and Neimark-Sacker points located), as ``hybridgait continue``
    (``from_`` is ``--from``; ``out``, ``plot``, ``save`` write the CSV, SVG and JSON files).
    Raises NumericalFailure (with the branch) unless the status is ``reached_end``."""
    args = _call_args("continue", "continue_branch", locals())
    code, doc, arrays = _native.core.continue_branch(args)
    return _finish(code, BranchResult(doc, arrays))


def curve(model: Union[str, _models.Model], *, type: str, param: str, to: float, with_: str,
          near: Optional[float] = None, set: Optional[Mapping[str, float]] = None,
          init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
          step: Optional[float] = None, max_step: Optional[float] = None,
          max_points: Optional[int] = None, out: Optional[str] = None,
          plot: Optional[str] = None, rtol: Optional[float] = None, atol: Optional[float] = None,
          t_max: Optional[float] = None, method: Optional[str] = None,
          **options: Any) -> CurveResult:
    """Follow a gait's ``type`` bifurcation (``"fold"``, ``"period_doubling"``,
    ``"neimark_sacker"``) in two parameters, as ``hybridgait curve``: located on the branch in
    ``with_`` (``--with``; the one nearest ``near`` if given), then followed as ``param`` goes to
    ``to``. Raises NumericalFailure (with the curve) unless the status is ``reached_end``."""
    args = _call_args("curve", "curve", locals())
    code, doc, _ = _native.core.curve(args)
    return _finish(code, CurveResult(doc))


def bifurcations(model: Union[str, _models.Model], *, param: str, to: float,
                 set: Optional[Mapping[str, float]] = None,
                 init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
                 from_: Optional[float] = None, max_period: Optional[int] = None,
                 max_depth: Optional[int] = None, switch_at: Optional[float] = None,
                 step: Optional[float] = None, max_step: Optional[float] = None,
                 max_points: Optional[int] = None, out: Optional[str] = None,
                 plot: Optional[str] = None, plot_y: Optional[str] = None,
                 save: Optional[str] = None, rtol: Optional[float] = None,
                 atol: Optional[float] = None, t_max: Optional[float] = None,
                 method: Optional[str] = None, **options: Any) -> BifurcationsResult:
    """The bifurcation diagram in ``param`` up to ``to``, as ``hybridgait bifurcations``: the gait
    continued, switched at every period doubling and branch point (up to ``max_period`` and
    ``max_depth``), every new branch continued. Raises NumericalFailure (with the tree) if the
    first branch does not reach ``to`` or a switch finds no new branch."""
    args = _call_args("bifurcations", "bifurcations", locals())
    code, doc, _ = _native.core.bifurcations(args)
    return _finish(code, BifurcationsResult(doc))


def optimize(model: Union[str, _models.Model], *, vary: Sequence[str],
             objective: Optional[str] = None,
             bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
             algorithm: Optional[str] = None, max_evals: Optional[int] = None,
             floquet: Optional[str] = None, max_multiplier: Optional[float] = None,
             min_event_rate: Optional[float] = None, initial_step: Optional[float] = None,
             quiet: bool = True, set: Optional[Mapping[str, float]] = None,
             init: Optional[Mapping[str, float]] = None, raw_init: bool = False,
             rtol: Optional[float] = None, atol: Optional[float] = None,
             t_max: Optional[float] = None, method: Optional[str] = None,
             periodicity: Optional[str] = None, check_gradients: bool = False,
             starts: Optional[int] = None, seed: Optional[int] = None,
             threads: Optional[int] = None, **options: Any) -> OptimizeResult:
    """Minimize stride output ``objective`` over the parameters ``vary`` while the gait stays a
    limit cycle (NLopt), as ``hybridgait optimize``; ``bounds`` maps a varied parameter to (lo,
    hi); ``objective="max_abs_multiplier"`` minimizes the largest Floquet multiplier modulus and
    ``max_multiplier`` bounds it (with ``algorithm="cobyla"``); ``min_event_rate`` bounds every
    event crossing's normalized rate from below (the transversality constraint); ``initial_step``
    is the first step as a fraction of each bound's width; ``starts`` runs
    a multistart from ``seed``'s points on ``threads`` threads, ``periodicity`` and ``check_gradients`` as
    their flags. ``quiet=False`` prints the command line's progress lines on stderr. Raises
    NumericalFailure (with the result) unless the status is ``optimized``."""
    given = dict(locals())
    args = _call_args("optimize", "optimize", {k: v for k, v in given.items() if k != "quiet"})
    args["quiet"] = bool(quiet)
    code, doc, arrays = _native.core.optimize(args)
    return _finish(code, OptimizeResult(doc, arrays))


def study(file: str, *, out: Optional[str] = None, threads: Optional[int] = None,
          quiet: bool = True, resume: bool = False) -> StudyResult:
    """Run a study file (TOML) as ``hybridgait study FILE --out DIR``: its jobs in order, every
    result into the folder ``out`` (default ``study-NAME`` in the working directory); grid jobs on
    ``threads`` worker threads (``--threads``; default all cores). ``quiet=False`` prints the grid
    jobs' progress lines on stderr (``-q`` is the default here, as in ``optimize()``);
    ``resume=True`` continues the grid jobs of an earlier run into the same ``out`` from their
    checkpoints (``--resume``). Raises NumericalFailure (with the result) if a job failed."""
    code, doc, _ = _native.core.study({"file": _text("file", file), "out": _text("--out", out),
                             "threads": _optional(_integer, "--threads", threads),
                             "quiet": bool(quiet), "resume": bool(resume)})
    return _finish(code, StudyResult(doc))
