"""The stride map and its Jacobian from Python."""
import numpy as np
import pytest

import hybridgait


@pytest.fixture(scope="module")
def walker():
    return hybridgait.model("simplest_walker")


@pytest.fixture(scope="module")
def cycle():
    return hybridgait.find_cycle("simplest_walker", floquet="exact")


def test_one_stride_is_the_simulators(walker):
    x = walker.default_state
    s = hybridgait.simulate("simplest_walker", strides=1)
    np.testing.assert_allclose(walker.stride_map(x), s.final_state, rtol=0, atol=1e-13)
    r = walker.stride(x)
    assert r.ok and r.stride_time == pytest.approx(s.t_final, abs=1e-12)
    assert set(r.outputs) == set(walker.output_names)


def test_fixed_point(walker, cycle):
    x_next = walker.stride_map(cycle.state)
    assert x_next.dtype == np.float64 and x_next.shape == (4,)
    np.testing.assert_allclose(x_next, cycle.state, rtol=0, atol=1e-9)
    # dict inputs and params as dict or array
    d = walker.stride_map(cycle.init, {"slope": 0.009})
    np.testing.assert_array_equal(d, walker.stride_map(cycle.state, np.array([0.009])))


def test_jacobian_eigenvalues_are_the_multipliers(walker, cycle):
    for exact in (False, True):
        j = walker.stride_jacobian(cycle.state, exact=exact)
        assert j.shape == (4, 4)
        mu = sorted(np.linalg.eigvals(j), key=lambda z: -abs(z))
        np.testing.assert_allclose(np.abs(mu[:2]), np.abs(cycle.floquet.nontrivial),
                                   rtol=1e-5 if not exact else 1e-8)
    fd = walker.stride_jacobian(cycle.state)
    ex = walker.stride_jacobian(cycle.state, exact=True)
    np.testing.assert_allclose(fd, ex, rtol=0, atol=1e-5)


def test_exact_jacobian_from_one_integration_with_dopri5(walker, cycle):
    # dopri5: the stride and its sensitivities are one integration (CVODES: two passes); the
    # same derivatives to the tolerances, states and a parameter alike.
    for wrt in (None, ["slope", "theta"]):
        two = walker.stride_jacobian(cycle.state, wrt=wrt, exact=True)
        one = walker.stride_jacobian(cycle.state, wrt=wrt, exact=True, method="dopri5")
        np.testing.assert_allclose(one, two, rtol=0, atol=1e-7)


def test_jacobian_in_parameters_and_outputs(walker, cycle):
    dy, dout = walker.stride_jacobian(cycle.state, wrt=["slope", "theta"], exact=True,
                                      outputs=True)
    assert dy.shape == (4, 2) and dout.shape == (len(walker.output_names), 2)
    h = 1e-6
    fd = (walker.stride_map(cycle.state, {"slope": 0.009 + h}) -
          walker.stride_map(cycle.state, {"slope": 0.009 - h})) / (2 * h)
    np.testing.assert_allclose(dy[:, 0], fd, rtol=1e-4, atol=1e-6)
    full = walker.stride_jacobian(cycle.state, exact=True)
    # the same column; with a parameter the sensitivity system is larger (its error control differs)
    np.testing.assert_allclose(dy[:, 1], full[:, 0], rtol=1e-7)


def test_period_two_map_and_options(walker, cycle):
    x2 = walker.stride_map(cycle.state, strides=2, method="dopri5")
    np.testing.assert_allclose(x2, cycle.state, rtol=0, atol=1e-7)
    with pytest.raises(hybridgait.InvalidArgumentError):
        walker.stride_map(cycle.state, strides=0)
