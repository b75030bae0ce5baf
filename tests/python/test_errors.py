"""Bad input raises InvalidArgumentError (a ValueError) or UnknownNameError (also a KeyError) with
the command line's message; numerical outcomes raise NumericalFailure with status and message."""
import math

import numpy as np
import pytest

import hybridgait

Invalid = hybridgait.InvalidArgumentError
Unknown = hybridgait.UnknownNameError


def test_exception_hierarchy():
    assert issubclass(Invalid, ValueError) and issubclass(Invalid, hybridgait.Error)
    assert issubclass(Unknown, KeyError) and issubclass(Unknown, Invalid)
    assert not issubclass(hybridgait.NumericalFailure, ValueError)


@pytest.mark.parametrize("call, words", [
    (lambda: hybridgait.simulate("nope"), ["unknown model 'nope'", "simplest_walker"]),
    (lambda: hybridgait.simulate("simplest_walker", set={"slop": 0.02}),
     ["unknown parameter 'slop'", "known: slope"]),
    (lambda: hybridgait.simulate("simplest_walker", init={"thet": 0.2}), ["'thet'"]),
    (lambda: hybridgait.simulate("simplest_walker", method="rk4"), ["rk4", "dopri5"]),
    (lambda: hybridgait.find_cycle("simplest_walker", floquet="exactly"), ["exactly"]),
    (lambda: hybridgait.find_cycle("simplest_walker", free=["theta", "x"]), ["'x'"]),
    (lambda: hybridgait.continue_branch("simplest_walker", param="g", to=1), ["'g'"]),
    (lambda: hybridgait.optimize("simplest_walker", vary=["slope"], objective="CoT"), ["CoT"]),
    (lambda: hybridgait.optimize("simplest_walker", vary=["slope"], objective="speed",
                                algorithm="newton"),
     ["newton"]),
    (lambda: hybridgait.model("simplest_walker").stride_jacobian(wrt=["slop"]), ["slop"]),
    (lambda: hybridgait.model("simplest_walker").stride_map(params={"g": 1.0}), ["'g'"]),
])
def test_unknown_names(call, words):
    with pytest.raises(Unknown) as e:
        call()
    for w in words:
        assert w in str(e.value)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, "0.02", None, True, 1e400])
def test_non_finite_or_non_numbers_are_refused(value):
    with pytest.raises(Invalid):
        hybridgait.simulate("simplest_walker", set={"slope": value})


@pytest.mark.parametrize("kw, words", [
    (dict(rtol=1e-20), ["--rtol"]),
    (dict(atol=math.nan), ["--atol"]),
    (dict(t_max=-1), ["--t-max"]),
    (dict(strides=0), ["--strides"]),
    (dict(strides=2.0), ["--strides", "integer"]),
    (dict(output_interval=0), ["--output-interval"]),
    (dict(output_interval=1e-300), ["rows"]),
    (dict(max_events="10"), ["--max-events"]),
])
def test_out_of_range_options(kw, words):
    with pytest.raises(Invalid) as e:
        hybridgait.simulate("simplest_walker", **kw)
    for w in words:
        assert w in str(e.value)


def test_parameter_out_of_its_range():
    with pytest.raises(Invalid) as e:
        hybridgait.find_cycle("passive_biped", set={"l_0": -1})
    assert "l_0" in str(e.value)


def test_array_shape_and_dtype():
    m = hybridgait.model("simplest_walker")
    x = m.default_state
    for bad in (x[:3], np.zeros((2, 2)), np.zeros(5), 0.2, [[0.1, 0.2, 0.3, 0.4]]):
        with pytest.raises(Invalid) as e:
            m.stride_map(bad)
        assert "shape" in str(e.value)
    for bad in (x.astype(complex), np.array(["a", "b", "c", "d"]), np.array([True] * 4),
                np.array([0.1, None, 0.2, 0.3], dtype=object)):
        with pytest.raises(Invalid) as e:
            m.stride_map(bad)
        assert "dtype" in str(e.value)
    with pytest.raises(Invalid):
        m.stride_map(x, np.zeros(2))
    with pytest.raises(Invalid) as e:
        m.stride_map(np.array([0.2, np.nan, 0.4, 0.0]))
    assert "NaN" in str(e.value)
    with pytest.raises(Invalid):
        m.stride_map(x, {"slope": math.inf})
    # integer arrays and lists of numbers are converted
    assert m.stride_map(list(x)).shape == (4,)
    with pytest.raises(Invalid):
        m.stride_jacobian(x, z=np.zeros(3))


def test_numerical_failure_carries_status_message_and_result(cli):
    with pytest.raises(hybridgait.NumericalFailure) as e:
        hybridgait.simulate("simplest_walker", t_max=0.5)
    f = e.value
    assert f.status == "no_event_before_t_max" and f.message
    code, doc, _ = cli("simulate", "simplest_walker", "--t-max", "0.5", "--json")
    assert code == 3 and f.result.to_dict() == doc
    with pytest.raises(hybridgait.NumericalFailure) as e:
        hybridgait.model("simplest_walker").stride_map(t_max=0.5)
    assert e.value.status == "no_event_before_t_max"
    r = hybridgait.model("simplest_walker").stride(t_max=0.5)
    assert not r.ok and r.x_next is None


def test_no_cycle_is_a_numerical_failure(cli):
    with pytest.raises(hybridgait.NumericalFailure) as e:
        hybridgait.find_cycle("simplest_walker", max_iterations=1, init={"theta": 0.3})
    code, doc, _ = cli("find-cycle", "simplest_walker", "--max-iterations", "1", "--init",
                       "theta=0.3", "--json")
    assert code == 3
    assert e.value.status == doc["status"] and e.value.result.to_dict() == doc


def test_study_errors(tmp_path):
    bad = tmp_path / "s.toml"
    bad.write_text('model = "simplest_walker"\n[set]\nslop = 0.01\n[[jobs]]\nkind = "simulate"\n')
    with pytest.raises(Unknown) as e:
        hybridgait.study(str(bad), out=str(tmp_path / "out"))
    assert "slop" in str(e.value)
    with pytest.raises(Invalid):
        hybridgait.study(str(tmp_path / "missing.toml"))


def test_ctrl_c_stops_a_long_call_within_a_stride():
    """SIGINT during a long call (a million strides: minutes) stops it between strides and raises
    KeyboardInterrupt at once; the next call runs normally."""
    import os
    import signal
    import threading
    import time

    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            hybridgait.simulate("simplest_walker", strides=1000000)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 30
    assert hybridgait.simulate("simplest_walker").strides == 1
