"""Model files through the Python module: a path ending in .toml is accepted wherever a model name
is (the same registry as the command line), with the built-in twin's cycle and multipliers."""
import os

import pytest

import hybridgait

FILES = os.path.join(os.environ["HYBRIDGAIT_SOURCE_DIR"], "models", "files")


@pytest.mark.parametrize("name", ["compass_gait", "passive_biped"])
def test_file_twin_finds_the_builtin_cycle(name):
    a = hybridgait.find_cycle(os.path.join(FILES, name + ".toml"), floquet="exact").to_dict()
    b = hybridgait.find_cycle(name, floquet="exact").to_dict()
    assert a["converged"] and b["converged"]
    for k, v in b["state"].items():
        assert abs(a["state"][k] - v) < 1e-10, k
    assert abs(a["stride_time"] - b["stride_time"]) < 1e-10
    assert abs(a["floquet"]["max_abs"] - b["floquet"]["max_abs"]) < 1e-10
    assert a["floquet"]["stable"] == b["floquet"]["stable"]


def test_slip_runner_exists_only_as_a_file():
    c = hybridgait.find_cycle(os.path.join(FILES, "slip_runner.toml"), set={"alpha0": 68.0},
                              floquet="exact").to_dict()
    assert c["converged"] and c["floquet"]["stable"]
    assert abs(c["state"]["y"] - 0.9402671443) < 1e-8


def test_bad_file_raises_invalid_argument_naming_file_and_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[model]\ngravity = ["0", "-g"]\n[[coordinates]]\nname = "q"\n')
    with pytest.raises(hybridgait.InvalidArgumentError, match=r"bad.toml:2: key 'model.gravity\[1\]'"):
        hybridgait.find_cycle(str(bad))


# The bounding quadruped's gait rounded to 6 digits: a search from the default state takes about
# 140 strides, from here a few Newton steps.
QUADRUPED_NEAR = {"dx": 0.734229, "y": 1.174358, "dy": 0.007203, "phi": 0.000928,
                  "dphi": 0.174403, "alphaF": -0.359717, "dalphaF": 0.600941, "lF": 1.064852,
                  "dlF": -0.370348, "alphaB": 0.084776, "dalphaB": 0.996112, "lB": 0.969425,
                  "dlB": -0.068375}


def test_quadruped_file_twin_finds_the_builtin_cycle():
    # An excitation coefficient set by name as for the built-in (the file declares the same names);
    # the file twin started at the built-in's gait converges after one Newton step there (its own
    # search from near the gait is in tests/modelfile/twin_test.cc).
    kw = dict(floquet="exact", set={"sinalphaF_1": 0.12})
    b = hybridgait.find_cycle("bounding_quadruped", init=QUADRUPED_NEAR, **kw).to_dict()
    assert b["converged"]
    start = {k: v for k, v in b["state"].items() if k in QUADRUPED_NEAR}
    a = hybridgait.find_cycle(os.path.join(FILES, "bounding_quadruped.toml"), init=start,
                              **kw).to_dict()
    assert a["converged"]
    for k, v in b["state"].items():
        assert abs(a["state"][k] - v) < 1e-10, k
    assert abs(a["stride_time"] - b["stride_time"]) < 1e-10
    assert abs(a["floquet"]["max_abs"] - b["floquet"]["max_abs"]) < 1e-10
    # The work integral carries the integrator's error (about 1e-8 at the default tolerances).
    assert abs(a["outputs"]["COT"] - b["outputs"]["COT"]) < 1e-8
    assert a["floquet"]["stable"] == b["floquet"]["stable"]


def test_load_model_registers_the_file_under_its_name():
    path = os.path.join(FILES, "compass_gait_tree.toml")
    m = hybridgait.load_model(path)
    assert m.name == "compass_gait_tree"
    assert "joint tree" in m.description
    assert m.state_names == ["theta_st", "theta_sw", "dtheta_st", "dtheta_sw"]
    assert hybridgait.model("compass_gait_tree").name == m.name
    by_name = m.find_cycle(floquet="exact").to_dict()
    by_path = hybridgait.find_cycle(path, floquet="exact").to_dict()
    assert by_name["converged"] and by_path["converged"]
    for k, v in by_path["state"].items():
        assert abs(by_name["state"][k] - v) < 1e-12, k
    assert abs(by_name["floquet"]["max_abs"] - by_path["floquet"]["max_abs"]) < 1e-12
    assert hybridgait.load_model(path).name == m.name  # loading again replaces it


def test_load_model_refuses_bad_files_and_taken_names(tmp_path):
    bad = tmp_path / "walker.toml"
    bad.write_text('[model]\ngravity = ["0", "-g"]\n[[coordinates]]\nname = "q"\n')
    with pytest.raises(hybridgait.InvalidArgumentError, match=r"walker.toml:2: key 'model.gravity\[1\]'"):
        hybridgait.load_model(bad)
    with pytest.raises(hybridgait.InvalidArgumentError, match=r"does not exist"):
        hybridgait.load_model(tmp_path / "missing.toml")
    # A file declaring a built-in's name does not replace the built-in.
    text = open(os.path.join(FILES, "compass_gait.toml")).read()
    taken = tmp_path / "taken.toml"
    taken.write_text(text.replace('name = "compass_gait_file"', 'name = "compass_gait"'))
    with pytest.raises(hybridgait.InvalidArgumentError, match=r"compass_gait"):
        hybridgait.load_model(taken)
    assert hybridgait.model("compass_gait").description != hybridgait.model("compass_gait_tree").description
