# Type hints of the hybridgait package (the docstrings are in its modules _errors.py, _models.py,
# _results.py and _calls.py; help() shows them).
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.ArrayLike, Mapping[str, float]]

class Error(Exception): ...
class InvalidArgumentError(Error, ValueError): ...
class UnknownNameError(InvalidArgumentError, KeyError): ...

class NumericalFailure(Error):
    status: str
    message: str
    result: Any
    def __init__(self, status: str, message: str, result: Any = ...) -> None: ...

class Variable:
    name: str
    unit: str
    default: float
    description: str
    lower: float
    upper: float
    lower_open: bool
    upper_open: bool
    range: str
    @property
    def bounds(self) -> Tuple[float, float]: ...
    def in_bounds(self, value: float) -> bool: ...

class Event:
    name: str
    index: int
    direction: str
    priority: int
    description: str

class Section:
    free: List[str]
    periodic: List[str]
    dependent: List[str]
    fixed: List[str]
    description: str

class Output:
    name: str
    unit: str
    description: str
    ratio: Optional[Tuple[str, str]]

class StrideResult:
    status: str
    message: str
    x_next: Optional[np.ndarray]
    z_next: Optional[np.ndarray]
    stride_time: Optional[float]
    outputs: Dict[str, float]
    @property
    def ok(self) -> bool: ...

class _Result:
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...
    @property
    def status(self) -> str: ...
    @property
    def message(self) -> str: ...

class SimulationResult(_Result):
    model: str
    parameters: Dict[str, Any]
    state_names: List[str]
    discrete_state_names: List[str]
    initial_state: np.ndarray
    initial_discrete_state: np.ndarray
    final_state: np.ndarray
    final_discrete_state: np.ndarray
    strides: int
    t_final: float
    events: List[Dict[str, Any]]
    event_times: np.ndarray
    event_names: List[str]
    counters: Dict[str, int]
    columns: Optional[List[str]]
    t: Optional[np.ndarray]
    trajectory: Optional[np.ndarray]
    discrete_trajectory: Optional[np.ndarray]
    samples: Optional[np.ndarray]
    @property
    def ok(self) -> bool: ...

class FloquetResult(_Result):
    method: str
    flow_multiplier: str
    multipliers: np.ndarray
    kinds: List[str]
    nontrivial: np.ndarray
    max_abs: float
    stable: bool
    monodromy: Optional[np.ndarray]
    @property
    def ok(self) -> bool: ...

class CycleResult(_Result):
    model: str
    parameters: Optional[Dict[str, Any]]
    converged: bool
    residual: float
    iterations: int
    shooting: str
    segments: int
    unknowns: List[str]
    state_names: List[str]
    state: np.ndarray
    discrete_state_names: List[str]
    discrete_state: np.ndarray
    stride_time: float
    speed: Optional[float]
    outputs: Dict[str, Any]
    events: List[Dict[str, Any]]
    floquet: Optional[FloquetResult]
    multipliers: Optional[np.ndarray]
    stable: Optional[bool]
    @property
    def init(self) -> Dict[str, float]: ...

class BranchResult(_Result):
    model: str
    parameter: str
    parameters: Dict[str, Any]
    unknown_names: List[str]
    points: List[Dict[str, Any]]
    values: np.ndarray
    state_names: List[str]
    states: np.ndarray
    unknowns: np.ndarray
    output_names: List[str]
    outputs: np.ndarray
    stride_time: np.ndarray
    speed: np.ndarray
    max_abs_multiplier: np.ndarray
    multipliers: np.ndarray
    stable: List[Optional[bool]]
    bifurcations: List[Dict[str, Any]]
    counters: Dict[str, int]

class CurveResult(_Result):
    model: str
    type: str
    parameter: str
    second: str
    points: List[Dict[str, Any]]
    values: np.ndarray
    state_names: List[str]
    states: np.ndarray
    multipliers: List[np.ndarray]
    normal_form: np.ndarray
    codim2: List[Dict[str, Any]]
    start: Dict[str, Any]
    counters: Dict[str, Any]

class BifurcationsResult(_Result):
    model: str
    parameter: str
    parameters: Dict[str, Any]
    strides: int
    branches: List[BranchResult]  # each with id, parent, period, depth, born_at

class OptimizeResult(_Result):
    model: str
    objective: str
    algorithm: str
    start_objective: Optional[float]
    final_objective: Optional[float]
    parameters: Dict[str, Any]
    varied: List[str]
    values: np.ndarray
    start_values: np.ndarray
    bounds: Dict[str, List[float]]
    periodicity_residual: Optional[float]
    cycle: Optional[CycleResult]
    evaluations: int
    rejected: int
    nlopt_result: int
    nlopt_result_name: str

class OptimalGaitsResult(_Result):
    model: str
    param: str
    objective: str
    varied: List[str]
    succeeded: int
    values: np.ndarray
    optimal: np.ndarray
    warm_starts: List[int]
    points: List[OptimizeResult]

class StudyResult(_Result):
    name: str
    out: str
    jobs: List[Dict[str, Any]]
    results: Dict[str, _Result]
    documents: Dict[str, Dict[str, Any]]

class Model:
    name: str
    description: str
    states: List[Variable]
    discrete_states: List[Variable]
    parameters: List[Variable]
    events: List[Event]
    section: Section
    outputs: List[Output]
    state_names: List[str]
    discrete_state_names: List[str]
    parameter_names: List[str]
    output_names: List[str]
    default_state: np.ndarray
    default_discrete_state: np.ndarray
    default_parameters: np.ndarray
    def __init__(self, name: str) -> None: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def simulate(self, **kwargs: Any) -> SimulationResult: ...
    def find_cycle(self, **kwargs: Any) -> CycleResult: ...
    def floquet(self, **kwargs: Any) -> FloquetResult: ...
    def continue_branch(self, **kwargs: Any) -> BranchResult: ...
    def optimize(self, **kwargs: Any) -> OptimizeResult: ...
    def stride(self, x: Optional[ArrayLike] = ..., params: Optional[ArrayLike] = ..., *,
               z: Optional[ArrayLike] = ..., strides: Optional[int] = ...,
               rtol: Optional[float] = ..., atol: Optional[float] = ...,
               t_max: Optional[float] = ..., method: Optional[str] = ...) -> StrideResult: ...
    def stride_map(self, x: Optional[ArrayLike] = ..., params: Optional[ArrayLike] = ..., *,
                   z: Optional[ArrayLike] = ..., strides: Optional[int] = ...,
                   rtol: Optional[float] = ..., atol: Optional[float] = ...,
                   t_max: Optional[float] = ..., method: Optional[str] = ...) -> np.ndarray: ...
    def stride_jacobian(self, x: Optional[ArrayLike] = ..., params: Optional[ArrayLike] = ..., *,
                        z: Optional[ArrayLike] = ..., wrt: Optional[Sequence[str]] = ...,
                        exact: bool = ..., outputs: bool = ..., strides: Optional[int] = ...,
                        rtol: Optional[float] = ..., atol: Optional[float] = ...,
                        t_max: Optional[float] = ..., method: Optional[str] = ...) -> Any: ...

def models() -> List[Model]: ...
def model(name: str) -> Model: ...
def load_model(path: Union[str, os.PathLike[str]]) -> Model: ...
def load_plugin(path: Union[str, os.PathLike[str]]) -> List[str]: ...
class PythonModel:
    name: str
    description: str
    states: Sequence[Any]
    discrete_states: Sequence[Any]
    parameters: Sequence[Any]
    event_specs: Sequence[Any]
    section: Optional[Mapping[str, Any]]
    outputs: Sequence[Any]
    def flow(self, t: float, y: np.ndarray, z: np.ndarray, p: np.ndarray) -> ArrayLike: ...
    def events(self, t: float, y: np.ndarray, z: np.ndarray, p: np.ndarray) -> ArrayLike: ...
    def jump(self, event: int, t: float, y_minus: np.ndarray, z_minus: np.ndarray,
             p: np.ndarray) -> Tuple[ArrayLike, ArrayLike, bool]: ...
    active: Any
    complete_section: Any
    stride_outputs: Any
    flow_jacobian: Any
    event_gradient: Any
    jump_jacobian: Any
    complete_section_jacobian: Any

def register_model(model: Union[PythonModel, type]) -> Model: ...
def unregister_model(model: Union[str, PythonModel]) -> None: ...
def models() -> List[Model]: ...
def model(name: Union[str, PythonModel]) -> Model: ...

def simulate(model: Union[str, Model, PythonModel], *, set: Optional[Mapping[str, float]] = ...,
             init: Optional[Mapping[str, float]] = ..., raw_init: bool = ...,
             strides: Optional[int] = ..., max_events: Optional[int] = ..., output_interval: Optional[float] = ...,
             rtol: Optional[float] = ..., atol: Optional[float] = ...,
             t_max: Optional[float] = ..., method: Optional[str] = ...,
             out: Optional[Union[str, os.PathLike]] = ..., **options: Any) -> SimulationResult: ...
def find_cycle(model: Union[str, Model, PythonModel], *, set: Optional[Mapping[str, float]] = ...,
               init: Optional[Mapping[str, float]] = ..., raw_init: bool = ...,
               free: Optional[Sequence[str]] = ..., periodic: Optional[Sequence[str]] = ...,
               floquet: Optional[str] = ..., fixed_period: bool = ...,
               strides: Optional[int] = ..., shooting: Optional[str] = ...,
               segments: Optional[int] = ...,
               max_iterations: Optional[int] = ..., residual_tolerance: Optional[float] = ...,
               rtol: Optional[float] = ..., atol: Optional[float] = ...,
               t_max: Optional[float] = ..., method: Optional[str] = ...,
               **options: Any) -> CycleResult: ...
def floquet(model: Union[str, Model, PythonModel], *, set: Optional[Mapping[str, float]] = ...,
            init: Optional[Mapping[str, float]] = ..., raw_init: bool = ...,
            floquet: Optional[str] = ..., fixed_period: bool = ..., free: Optional[Sequence[str]] = ...,
            periodic: Optional[Sequence[str]] = ..., strides: Optional[int] = ...,
            rtol: Optional[float] = ..., atol: Optional[float] = ...,
            t_max: Optional[float] = ..., method: Optional[str] = ...,
            **options: Any) -> FloquetResult: ...
def continue_branch(model: Union[str, Model, PythonModel], *, param: str, to: float,
                    set: Optional[Mapping[str, float]] = ...,
                    init: Optional[Mapping[str, float]] = ..., raw_init: bool = ...,
                    from_: Optional[float] = ..., step: Optional[float] = ...,
                    max_step: Optional[float] = ..., max_points: Optional[int] = ...,
                    out: Optional[str] = ..., plot: Optional[str] = ...,
                    plot_y: Optional[str] = ..., save: Optional[str] = ...,
                    resume: Optional[str] = ..., rtol: Optional[float] = ...,
                    atol: Optional[float] = ..., t_max: Optional[float] = ...,
                    method: Optional[str] = ..., **options: Any) -> BranchResult: ...
def curve(model: Union[str, Model, PythonModel], *, type: str, param: str, to: float, with_: str,
          near: Optional[float] = ..., set: Optional[Mapping[str, float]] = ...,
          init: Optional[Mapping[str, float]] = ..., raw_init: bool = ...,
          step: Optional[float] = ..., max_step: Optional[float] = ...,
          max_points: Optional[int] = ..., out: Optional[str] = ..., plot: Optional[str] = ...,
          rtol: Optional[float] = ..., atol: Optional[float] = ..., t_max: Optional[float] = ...,
          method: Optional[str] = ..., **options: Any) -> CurveResult: ...

def bifurcations(model: Union[str, Model, PythonModel], *, param: str, to: float,
                 set: Optional[Mapping[str, float]] = ...,
                 init: Optional[Mapping[str, float]] = ..., raw_init: bool = ...,
                 from_: Optional[float] = ..., max_period: Optional[int] = ...,
                 max_depth: Optional[int] = ..., switch_at: Optional[float] = ...,
                 step: Optional[float] = ..., max_step: Optional[float] = ...,
                 max_points: Optional[int] = ..., out: Optional[str] = ...,
                 plot: Optional[str] = ..., plot_y: Optional[str] = ...,
                 save: Optional[str] = ..., rtol: Optional[float] = ...,
                 atol: Optional[float] = ..., t_max: Optional[float] = ...,
                 method: Optional[str] = ..., **options: Any) -> BifurcationsResult: ...
def optimize(model: Union[str, Model, PythonModel], *, vary: Sequence[str],
             objective: Optional[str] = ...,
             bounds: Optional[Mapping[str, Tuple[float, float]]] = ...,
             algorithm: Optional[str] = ..., max_evals: Optional[int] = ...,
             floquet: Optional[str] = ..., max_multiplier: Optional[float] = ...,
             initial_step: Optional[float] = ..., quiet: bool = ...,
             set: Optional[Mapping[str, float]] = ...,
             init: Optional[Mapping[str, float]] = ..., raw_init: bool = ...,
             rtol: Optional[float] = ..., atol: Optional[float] = ...,
             t_max: Optional[float] = ..., method: Optional[str] = ...,
             periodicity: Optional[str] = ..., check_gradients: bool = ...,
             starts: Optional[int] = ..., seed: Optional[int] = ..., threads: Optional[int] = ...,
             **options: Any) -> OptimizeResult: ...
def study(file: str, *, out: Optional[str] = ..., threads: Optional[int] = ...,
          quiet: bool = ..., resume: bool = ...) -> StudyResult: ...
