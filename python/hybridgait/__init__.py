"""hybridgait: periodic gaits of legged systems modeled as hybrid dynamical systems.

The C++ library does the work (SUNDIALS CVODE with event location, Ceres for limit cycles, exact
Floquet multipliers, NLopt, pseudo-arclength continuation); Python steers. The functions take the
command line's flags as keyword arguments (``--set slope=0.02`` is ``set={"slope": 0.02}``,
``--t-max 5`` is ``t_max=5``, ``--from`` is ``from_``) as typed values (numbers, lists, dicts)
and run the library's jobs that the ``hybridgait`` command runs, so ``result.to_dict()`` is the
document ``--json`` prints, number for number. Results carry NumPy arrays and the names of their
entries.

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

The package is split by what it holds: ``_errors`` (the exceptions), ``_models`` (models, stride
maps, model files and plugins), ``_results`` (the result objects), ``_calls`` (the numerical
calls), ``_python_model`` (models written in Python); every public name is here.
"""

from __future__ import annotations

__all__ = [
    "Error", "InvalidArgumentError", "UnknownNameError", "NumericalFailure",
    "Variable", "Event", "Section", "Output", "Model", "models", "model", "load_model", "load_plugin",
    "SimulationResult", "CycleResult", "FloquetResult", "BranchResult", "OptimizeResult",
    "StudyResult", "StrideResult", "BifurcationsResult", "OptimalGaitsResult",
    "simulate", "find_cycle", "floquet", "continue_branch", "bifurcations", "optimize", "study",
    "curve", "PythonModel", "register_model", "unregister_model",
]


from ._errors import Error, InvalidArgumentError, NumericalFailure, UnknownNameError
from ._models import (Event, Model, Output, Section, StrideResult, Variable, load_model,
                      load_plugin, model, models)
from ._results import (BifurcationsResult, BranchResult, CurveResult, CycleResult,
                       FloquetResult, OptimalGaitsResult, OptimizeResult, SimulationResult,
                       StudyResult)
from ._calls import (bifurcations, continue_branch, curve, find_cycle, floquet, optimize,
                     simulate, study)
from ._python_model import PythonModel, register_model, unregister_model
from . import _native
from ._native import core as _core  # the C++ extension (tests and benchmarks reach it)

# The plugins of HYBRIDGAIT_PLUGIN_PATH, as the command line loads them at its start.
_native.core.load_plugin_path()
