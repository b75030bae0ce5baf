"""Models written in Python (hybridgait.PythonModel): the simplest walker of
examples/python/simplest_walker_in_python.py against the built-in simplest_walker, through every
analysis; user exceptions, NaNs and wrong shapes; Python models on several threads."""
import importlib.util
import json
import os
import threading
import traceback

import numpy as np
import pytest

import hybridgait


def _example(source_dir):
    path = os.path.join(source_dir, "examples", "python", "simplest_walker_in_python.py")
    spec = importlib.util.spec_from_file_location("simplest_walker_in_python", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.PySimplestWalker


@pytest.fixture(scope="module", autouse=True)
def unregister_at_the_end():
    """The Python models this file registers are removed after it (other test files list the
    registry's models)."""
    yield
    for name in hybridgait._core._python_model_names():
        hybridgait.unregister_model(name)
    assert all(not m.name.startswith(("py_", "kicked")) for m in hybridgait.models())


@pytest.fixture(scope="module")
def walker_class(source_dir):
    return _example(source_dir)


@pytest.fixture(scope="module")
def walker(walker_class):
    return hybridgait.register_model(walker_class)


INIT = {"theta": 0.2, "dtheta": -0.2}


def sorted_mu(result):
    return np.sort_complex(result.multipliers)


def test_declaration_matches_the_builtin(walker):
    builtin = hybridgait.model("simplest_walker")
    assert walker.state_names == builtin.state_names
    assert walker.parameter_names == builtin.parameter_names
    assert walker.output_names == builtin.output_names
    assert walker.section.dependent == ["phi", "dphi"]
    assert [e.direction for e in walker.events] == [e.direction for e in builtin.events]
    assert walker.parameters[0].range == builtin.parameters[0].range
    assert "py_simplest_walker" in [m.name for m in hybridgait.models()]


def test_one_stride_matches_the_builtin(walker):
    builtin = hybridgait.model("simplest_walker")
    x = builtin.default_state
    mine, theirs = walker.stride(x), builtin.stride(x)
    assert mine.ok and theirs.ok
    np.testing.assert_allclose(mine.x_next, theirs.x_next, rtol=0, atol=1e-12)
    assert mine.stride_time == pytest.approx(theirs.stride_time, abs=1e-12)
    assert mine.outputs["step_length"] == pytest.approx(theirs.outputs["step_length"], abs=1e-12)
    assert mine.outputs["speed"] == pytest.approx(theirs.outputs["speed"], abs=1e-12)


@pytest.mark.parametrize("floquet", ["fd", "exact"])
def test_cycle_and_multipliers_match_the_builtin(walker, floquet):
    mine = walker.find_cycle(init=INIT, floquet=floquet)
    theirs = hybridgait.find_cycle("simplest_walker", init=INIT, floquet=floquet)
    assert mine.converged and theirs.converged
    np.testing.assert_allclose(mine.state, theirs.state, rtol=0, atol=1e-9)
    assert mine.stride_time == pytest.approx(theirs.stride_time, abs=1e-9)
    np.testing.assert_allclose(sorted_mu(mine), sorted_mu(theirs), rtol=0, atol=1e-9)
    # Garcia et al. 1998, slope 0.009: the long-period gait, stable
    assert mine.state[0] == pytest.approx(0.20031090049483, abs=1e-8)
    assert mine.stable


def test_exact_and_fd_multipliers_agree(walker):
    fd = walker.floquet(init=INIT)
    exact = walker.floquet(init=INIT, floquet="exact")
    np.testing.assert_allclose(np.sort_complex(exact.multipliers),
                               np.sort_complex(fd.multipliers), rtol=0, atol=1e-6)


def test_exact_stride_jacobian_matches_the_builtin_and_central_differences(walker):
    builtin = hybridgait.model("simplest_walker")
    x, wrt = walker.default_state, ["theta", "dtheta", "slope"]
    exact = walker.stride_jacobian(x, wrt=wrt, exact=True)
    np.testing.assert_allclose(exact, builtin.stride_jacobian(x, wrt=wrt, exact=True), rtol=1e-9)
    np.testing.assert_allclose(exact, walker.stride_jacobian(x, wrt=wrt), rtol=1e-6)


def test_without_jacobians_exact_says_what_is_missing(walker_class):
    class NoJacobians(walker_class):
        name = "py_walker_no_jacobians"
        flow_jacobian = None
        jump_jacobian = None
        event_gradient = None
        complete_section_jacobian = None

    m = hybridgait.register_model(NoJacobians)
    fd = m.find_cycle(init=INIT)  # fd multipliers need no Jacobian
    ref = hybridgait.find_cycle("simplest_walker", init=INIT)
    np.testing.assert_allclose(fd.state, ref.state, rtol=0, atol=1e-12)
    # the section's chart from differences of complete_section instead of its Jacobian: far
    # below the fd multipliers' own error (test_exact_and_fd_multipliers_agree)
    np.testing.assert_allclose(sorted_mu(fd), sorted_mu(ref), rtol=0, atol=1e-8)
    with pytest.raises(hybridgait.InvalidArgumentError, match="defines no flow_jacobian"):
        m.find_cycle(init=INIT, floquet="exact")
    with pytest.raises(hybridgait.InvalidArgumentError, match="defines no flow_jacobian"):
        m.simulate(method="bdf")
    # the failure does not stick: the next call runs
    assert m.simulate().status == "completed"


def test_continuation_matches_the_builtin(walker):
    args = dict(param="slope", to=0.012, init=INIT)
    mine = walker.continue_branch(**args)
    theirs = hybridgait.continue_branch("simplest_walker", **args)
    assert mine.status == "reached_end"
    assert len(mine.values) == len(theirs.values)
    np.testing.assert_allclose(mine.values, theirs.values, rtol=0, atol=1e-8)
    np.testing.assert_allclose(mine.states, theirs.states, rtol=0, atol=1e-8)


def test_simulate_matches_the_builtin(walker):
    mine = hybridgait.simulate(walker, strides=3, output_interval=0.1)
    theirs = hybridgait.simulate("simplest_walker", strides=3, output_interval=0.1)
    np.testing.assert_allclose(mine.final_state, theirs.final_state, rtol=0, atol=1e-10)
    assert mine.trajectory.shape == theirs.trajectory.shape


SWEEP_STUDY = """
name = "sweep_{model}"
model = "{model}"
[[jobs]]
kind = "find_cycle"
name = "cycle"
[[jobs]]
kind = "sweep"
name = "slopes"
start = "cycle"
x = {{param = "slope", from = 0.004, to = 0.012, n = 6}}
[[jobs]]
kind = "basin"
name = "basin"
start = "cycle"
relative = true
max_strides = 20
x = {{state = "theta", from = -0.01, to = 0.01, n = 3}}
y = {{state = "dtheta", from = -0.01, to = 0.01, n = 3}}
"""


def run_sweep_study(model, tmp_path):
    study = tmp_path / f"{model}.toml"
    study.write_text(SWEEP_STUDY.format(model=model))
    out = tmp_path / model
    result = hybridgait.study(str(study), out=str(out), threads=2)
    files = {job["name"]: job["files"]["json"] for job in result.jobs if "files" in job}
    return {name: json.loads((out / f).read_text()) for name, f in files.items()}


@pytest.mark.parametrize("method", ["adams", "bdf", "dopri5"])
def test_every_integrator_matches_the_builtin(walker, method):
    mine = hybridgait.simulate(walker, strides=2, method=method)
    theirs = hybridgait.simulate("simplest_walker", strides=2, method=method)
    np.testing.assert_allclose(mine.final_state, theirs.final_state, rtol=0, atol=1e-12)
    assert mine.event_times == pytest.approx(theirs.event_times, abs=1e-12)


def test_sweep_and_basin_on_two_threads_match_the_builtin(walker, tmp_path):
    mine = run_sweep_study("py_simplest_walker", tmp_path)
    theirs = run_sweep_study("simplest_walker", tmp_path)
    assert set(mine) == {"cycle", "slopes", "basin"}
    points, ref = mine["slopes"]["points"], theirs["slopes"]["points"]
    assert len(points) == len(ref) == 6
    for a, b in zip(points, ref):
        assert a["values"] == b["values"] and a["status"] == b["status"]
        for name in ("theta", "dtheta"):
            assert a["state"][name] == pytest.approx(b["state"][name], abs=1e-9)
    assert mine["basin"]["counts"] == theirs["basin"]["counts"]
    assert [c["outcome"] for c in mine["basin"]["cells"]] == \
        [c["outcome"] for c in theirs["basin"]["cells"]]


def test_python_threads_share_a_python_model(walker):
    results, errors = [None, None], []

    def work(k):
        try:
            results[k] = walker.find_cycle(init=INIT, set={"slope": 0.008 + 0.002 * k})
        except Exception as e:  # reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not errors and all(r is not None and r.converged for r in results)
    for k, r in enumerate(results):
        ref = hybridgait.find_cycle("simplest_walker", init=INIT, set={"slope": 0.008 + 0.002 * k})
        np.testing.assert_allclose(r.state, ref.state, rtol=0, atol=1e-9)


# ---- user errors ----

class Boom(RuntimeError):
    pass


def make_variant(walker_class, name, **methods):
    return type(name, (walker_class,), dict(name=name, **methods))


def test_exception_in_flow_reaches_the_caller_with_its_traceback(walker_class):
    calls = []

    def flow(self, t, y, z, p):
        calls.append(t)
        if t > 0.5:
            raise Boom(f"flow refused t = {t}")
        return walker_class.flow(self, t, y, z, p)

    m = make_variant(walker_class, "py_walker_boom", flow=flow)
    with pytest.raises(Boom, match="flow refused") as info:
        hybridgait.find_cycle(m(), init=INIT)
    frames = [f.name for f in traceback.extract_tb(info.value.__traceback__)]
    assert frames[-1] == "flow"
    n = len(calls)
    # the integration stopped at once: no call into Python after the exception
    assert n < 200
    # and the registry still works for the next call, also for the same model
    with pytest.raises(Boom):
        hybridgait.simulate("py_walker_boom")


def test_an_exception_in_one_call_leaves_a_concurrent_call_running(walker_class, tmp_path):
    """A Python model that raises fails its own call only: another thread's call of a Python
    model, running at the same time, goes on to the same result as alone. The failing call is a
    sweep whose first point raises: its other points still run (failing at once, without calling
    Python), so the failure is stored while the other call integrates. The long call's first
    flow evaluation waits until the failing calls are over, so the calls overlap on any machine
    however fast (waiting on an Event releases the GIL)."""
    started = threading.Event()
    failures_done = threading.Event()

    def flow(self, t, y, z, p):
        if not started.is_set():
            started.set()
            failures_done.wait(120)
        return walker_class.flow(self, t, y, z, p)

    def refuse(self, t, y, z, p):
        raise Boom("only this call fails")

    hybridgait.register_model(make_variant(walker_class, "py_walker_long", flow=flow))
    hybridgait.register_model(make_variant(walker_class, "py_walker_refuses", flow=refuse))
    study = tmp_path / "refuses.toml"
    study.write_text(
        'name = "refuses"\nmodel = "py_walker_refuses"\n'
        '[[jobs]]\nkind = "sweep"\nname = "slopes"\n'
        'x = {param = "slope", from = 0.006, to = 0.014, n = 400}\n')
    outcome = {}

    def long_call():
        try:
            outcome["result"] = hybridgait.simulate("py_walker_long", strides=300)
        except Exception as e:  # noqa: BLE001 - the test reports what the call raised
            outcome["raised"] = e

    worker = threading.Thread(target=long_call)
    worker.start()
    assert started.wait(30)
    for k in range(3):  # failures while the long call integrates
        with pytest.raises(Boom, match="only this call fails"):
            hybridgait.study(str(study), out=str(tmp_path / f"out{k}"), threads=1, quiet=True)
    still_running = worker.is_alive()
    failures_done.set()
    worker.join()
    assert "raised" not in outcome, repr(outcome.get("raised"))
    alone = hybridgait.simulate("py_walker_long", strides=300)
    assert outcome["result"].strides == 300
    np.testing.assert_array_equal(outcome["result"].final_state, alone.final_state)
    assert still_running  # else the calls did not overlap and the test showed nothing


def test_exception_in_a_sweep_worker_reaches_the_caller(walker_class, tmp_path):
    def events(self, t, y, z, p):
        if p[0] > 0.01:
            raise KeyError("no guard this steep")
        return walker_class.events(self, t, y, z, p)

    hybridgait.register_model(make_variant(walker_class, "py_walker_steep", events=events))
    study = tmp_path / "steep.toml"
    study.write_text(
        'name = "steep"\nmodel = "py_walker_steep"\n'
        '[[jobs]]\nkind = "sweep"\nname = "slopes"\n'
        'x = {param = "slope", from = 0.006, to = 0.014, n = 5}\n')
    with pytest.raises(KeyError, match="no guard this steep"):
        hybridgait.study(str(study), out=str(tmp_path / "out"), threads=2)


@pytest.mark.parametrize("where", ["flow", "events", "jump", "stride_outputs"])
def test_nan_from_user_code_is_a_numerical_failure(walker_class, where):
    base = getattr(walker_class, where)

    def nan_after_start(self, *args):
        out = base(self, *args)
        if where == "jump":
            y, z, ends = out
            return y * np.nan, z, ends
        if where == "flow" and args[0] < 0.3:
            return out
        return np.asarray(out) * np.nan

    m = make_variant(walker_class, "py_walker_nan_" + where, **{where: nan_after_start})()
    with pytest.raises(hybridgait.NumericalFailure) as info:
        hybridgait.find_cycle(m, init=INIT)
    assert "non-finite" in info.value.message, info.value.message
    if where != "stride_outputs":  # a simulation takes no stride outputs
        with pytest.raises(hybridgait.NumericalFailure) as info:
            hybridgait.simulate(m)
        assert info.value.status == "non_finite_state", info.value


@pytest.mark.parametrize("where,bad,message", [
    ("flow", lambda self, t, y, z, p: np.zeros(3), r"flow\(t, y, z, p\) returned shape \(3,\); "
     r"expected a float array of shape \(4,\), one value per continuous state \(theta, dtheta"),
    ("events", lambda self, t, y, z, p: 1.0, r"events\(t, y, z, p\) returned shape \(\); "
     r"expected .* shape \(1,\), one value per event \(heelstrike\)"),
    ("jump", lambda self, e, t, y, z, p: y, r"expected a tuple \(y_plus, z_plus, ends_stride\)"),
    ("flow_jacobian", lambda self, t, y, z, p: np.zeros(4),
     r"flow_jacobian\(t, y, z, p\) returned shape \(4,\); expected .* \(4, 4\)"),
    ("flow", lambda self, t, y, z, p: None, r"flow\(t, y, z, p\) returned None; expected"),
])
def test_wrong_shapes_say_what_was_expected(walker_class, where, bad, message):
    m = make_variant(walker_class, "py_walker_shape_" + where, **{where: bad})
    with pytest.raises(hybridgait.InvalidArgumentError, match=message):
        hybridgait.find_cycle(m(), init=INIT, floquet="exact")


def test_bad_declarations_are_refused(walker_class):
    with pytest.raises(hybridgait.InvalidArgumentError, match="taken by a built-in model"):
        hybridgait.register_model(make_variant(walker_class, "simplest_walker"))
    with pytest.raises(hybridgait.InvalidArgumentError, match="define flow"):
        class NoFlow(hybridgait.PythonModel):
            name = "py_no_flow"
            states = [("x", "1", 0.0, "")]
            event_specs = ["e"]
        hybridgait.register_model(NoFlow)
    with pytest.raises(hybridgait.UnknownNameError, match="thetta"):
        hybridgait.register_model(make_variant(
            walker_class, "py_walker_typo",
            section={"free": ["thetta"], "periodic": ["theta"], "dependent": []}))
    with pytest.raises(hybridgait.InvalidArgumentError, match="no complete_section"):
        hybridgait.register_model(make_variant(walker_class, "py_walker_no_complete",
                                               complete_section=None))
    with pytest.raises(hybridgait.InvalidArgumentError, match="direction must be"):
        hybridgait.register_model(make_variant(walker_class, "py_walker_dir",
                                               event_specs=[("heelstrike", "up")]))
    with pytest.raises(hybridgait.InvalidArgumentError, match="register_model takes"):
        hybridgait.register_model(42)
    assert "py_walker_typo" not in [m.name for m in hybridgait.models()]


def test_register_replace_unregister(walker_class):
    first = hybridgait.register_model(make_variant(walker_class, "py_walker_tmp"))
    assert first.name == "py_walker_tmp"

    class Steeper(walker_class):
        name = "py_walker_tmp"
        parameters = [dict(walker_class.parameters[0], default=0.011)]

    hybridgait.register_model(Steeper)
    assert hybridgait.model("py_walker_tmp").default_parameters[0] == 0.011
    hybridgait.unregister_model("py_walker_tmp")
    with pytest.raises(hybridgait.UnknownNameError):
        hybridgait.find_cycle("py_walker_tmp")
    with pytest.raises(hybridgait.InvalidArgumentError, match="not a Python model"):
        hybridgait.unregister_model("simplest_walker")


def test_the_guides_example_runs_as_printed(source_dir):
    """docs/model_authors_guide.md, "A model in Python": its code block, run as it stands."""
    with open(os.path.join(source_dir, "docs", "model_authors_guide.md")) as f:
        guide = f.read()
    section = guide[guide.index("## A model in Python"):]
    code = section[section.index("```python\n") + 10:]
    code = code[:code.index("```")].replace("print(", "_ = (")
    scope = {}
    exec(compile(code, "model_authors_guide.md", "exec"), scope)
    cycle = scope["cycle"]
    g, v0 = 9.81, 4.0
    assert cycle.state[1] == pytest.approx(v0, abs=1e-9)
    assert cycle.stride_time == pytest.approx(2 * v0 / g, abs=1e-9)
    np.testing.assert_allclose(cycle.multipliers, [0.5], atol=1e-6)
    assert cycle.outputs["air_time"] == pytest.approx(2 * v0 / g, abs=1e-9)


def test_optimize_matches_the_builtin(walker):
    args = dict(vary=["slope"], objective="step_length", bounds={"slope": (0.006, 0.012)},
                init=INIT, max_evals=30)
    mine = walker.optimize(**args)
    theirs = hybridgait.optimize("simplest_walker", **args)
    assert mine.status == theirs.status
    assert mine.evaluations == theirs.evaluations
    np.testing.assert_allclose(mine.values, theirs.values, rtol=0, atol=1e-9)
    assert mine.final_objective == pytest.approx(theirs.final_objective, abs=1e-9)


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc")
def test_no_leak_over_many_callbacks_and_exceptions(walker, walker_class):
    def rss():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")

    def fail(self, t, y, z, p):
        raise Boom("again")

    failing = make_variant(walker_class, "py_walker_leak", flow=fail)()
    x = walker.default_state

    def calls(n):
        for k in range(n):
            walker.stride_map(x)  # about 150 callbacks each
            if k % 10 == 0:
                with pytest.raises(Boom):
                    hybridgait.simulate(failing)

    calls(300)  # warm up
    before = rss()
    calls(3000)
    growth = rss() - before
    # 4.5e5 callbacks: a leaked float per callback would be 10 MB
    assert growth < 1.5e6, f"RSS grew by {growth / 1e6:.2f} MB"
