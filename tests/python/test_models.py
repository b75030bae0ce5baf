"""hybridgait.models() / model(name): the same descriptions as `hybridgait models --json`."""
import math
import os

import numpy as np
import pytest

import hybridgait


def test_models_match_the_command_line(cli):
    code, doc, _ = cli("models", "--json")
    assert code == 0
    cli_models = {m["name"]: m for m in doc["models"]}
    models = hybridgait.models()
    assert [m.name for m in models] == sorted(cli_models)
    for m in models:
        assert m.to_dict() == cli_models[m.name]


def test_model_attributes_simplest_walker():
    m = hybridgait.model("simplest_walker")
    assert m.state_names == ["theta", "dtheta", "phi", "dphi"]
    assert m.parameter_names == ["slope"]
    slope = m.parameters[0]
    assert slope.unit == "rad" and slope.default == 0.009
    assert m.default_parameters.tolist() == [0.009]
    assert m.default_state.shape == (4,) and m.default_state.dtype == np.float64
    assert [e.name for e in m.events] == ["heelstrike"]
    assert m.section.dependent == ["phi", "dphi"]
    assert set(m.section.free) == {"theta", "dtheta"}
    assert m.output_names[0] == "stride_time" and "speed" in m.output_names


def test_bounds_are_numbers_and_agree_with_the_range_text():
    m = hybridgait.model("bounding_quadruped")
    l0 = next(v for v in m.parameters if v.name == "l_0")
    assert l0.lower == 0 and l0.lower_open and math.isinf(l0.upper) and l0.range == "(0, inf)"
    assert l0.in_bounds(1.0) and not l0.in_bounds(0.0) and not l0.in_bounds(-1.0)
    m2 = next(v for v in m.parameters if v.name == "m2")
    assert m2.bounds == (0, math.inf) and not m2.lower_open and m2.in_bounds(0.0)
    slope = next(v for v in m.parameters if v.name == "slope")
    assert slope.lower == -math.pi / 2 and slope.upper_open
    for model in hybridgait.models():
        for v in model.parameters + model.states:
            assert v.in_bounds(v.default) or math.isnan(v.default), (model.name, v.name)
            if math.isinf(v.lower) and math.isinf(v.upper):
                assert v.range == "any value"


def test_quadruped_outputs_and_fixed_states():
    m = hybridgait.model("bounding_quadruped")
    assert "COT" in m.output_names
    cot = next(o for o in m.outputs if o.name == "COT")
    assert cot.ratio is not None
    assert "time" in m.section.fixed


def test_unknown_model_is_a_key_and_value_error():
    with pytest.raises(hybridgait.UnknownNameError) as e:
        hybridgait.model("simplest_walkr")
    assert isinstance(e.value, KeyError) and isinstance(e.value, ValueError)
    assert "known: " in str(e.value) and "simplest_walker" in str(e.value)
    assert not str(e.value).startswith("'")  # not KeyError's quoted repr
    with pytest.raises(hybridgait.InvalidArgumentError):
        hybridgait.model(3)


def test_docstrings_and_type_hints_ship_with_the_package():
    for f in (hybridgait.simulate, hybridgait.find_cycle, hybridgait.floquet,
              hybridgait.continue_branch, hybridgait.optimize, hybridgait.study,
              hybridgait.Model.stride_map, hybridgait.Model.stride_jacobian):
        assert f.__doc__ and len(f.__doc__) > 80, f.__name__
    assert "stride" in hybridgait.__doc__
    package = os.path.dirname(hybridgait.__file__)
    assert os.path.isfile(os.path.join(package, "__init__.pyi"))
    assert os.path.isfile(os.path.join(package, "py.typed"))
