"""The calls are bound to the library's jobs: keyword arguments go through the job layer's field
declarations (every declared Python field is a keyword, a field the signature does not name
included), and the result arrays are the result structs' own, equal to the --json document's
numbers."""
import json

import numpy as np
import pytest

import hybridgait

_CALLS = {"simulate": hybridgait.simulate, "find_cycle": hybridgait.find_cycle,
          "continue": hybridgait.continue_branch, "curve": hybridgait.curve,
          "bifurcations": hybridgait.bifurcations, "optimize": hybridgait.optimize}
_REQUIRED = {"continue": dict(param="slope", to=0.01), "bifurcations": dict(param="slope", to=0.01),
             "curve": dict(type="fold", param="mh", to=11.0, with_="slope"),
             "optimize": dict(vary=["slope"])}
_BAD = object()  # a value of no kind: every field's type check refuses it


def _fields():
    for kind in _CALLS:
        for key, value_kind in hybridgait._core.job_fields(kind):
            if value_kind not in ("model", "flag"):
                yield kind, key


@pytest.mark.parametrize("kind, key", list(_fields()))
def test_every_declared_field_is_a_keyword_checked_by_its_kind(kind, key):
    kw = dict(_REQUIRED.get(kind, {}))
    kw[key + "_" if key in ("from", "with") else key] = _BAD
    with pytest.raises(hybridgait.InvalidArgumentError) as e:
        _CALLS[kind]("simplest_walker", **kw)
    assert "--" + key.replace("_", "-") in str(e.value) or key in str(e.value)


def test_an_unknown_keyword_is_a_type_error():
    with pytest.raises(TypeError, match="'strides_'.*known: set, init"):
        hybridgait.simulate("simplest_walker", strides_=2)


def test_a_field_the_signature_does_not_name_reaches_the_job(cli, tmp_path):
    """simulate's `out` is declared for Python but not in the signature: it writes the CSV the
    command line writes, and the document has its "out" entry."""
    a, b = tmp_path / "py.csv", tmp_path / "cli.csv"
    r = hybridgait.simulate("compass_gait", strides=2, out=str(a), output_interval=0.05)
    code, doc, _ = cli("simulate", "compass_gait", "--strides", "2", "--out", str(b),
                       "--output-interval", "0.05", "--json")
    assert code == 0
    mine = r.to_dict()
    assert mine["out"].pop("path") == str(a) and doc["out"].pop("path") == str(b)
    assert mine == doc and mine["out"]["written"]
    assert a.read_text() == b.read_text()


def test_cycle_arrays_are_the_documents_numbers():
    r = hybridgait.find_cycle("passive_biped", floquet="exact")
    d = r.to_dict()
    assert r.state.tolist() == [d["state"][n] for n in r.state_names]
    assert r.multipliers.tolist() == [complex(re, im) for re, im in d["floquet"]["multipliers"]]
    # The monodromy matrix (the struct's, in no document): its eigenvalues are the multipliers.
    m = r.floquet.monodromy
    assert m.ndim == 2 and m.shape[0] == m.shape[1]
    mu = np.sort_complex(np.linalg.eigvals(m))
    nontrivial = np.sort_complex(r.floquet.nontrivial)
    assert np.allclose(mu[np.abs(mu) > 1e-9], nontrivial[np.abs(nontrivial) > 1e-9], atol=1e-9)


def test_branch_arrays_are_the_documents_numbers():
    r = hybridgait.continue_branch("simplest_walker", param="slope", to=0.012, max_points=6)
    d = r.to_dict()
    points = d["points"]
    assert r.values.tolist() == [p["value"] for p in points]
    assert r.states.tolist() == [[p["state"][n] for n in r.state_names] for p in points]
    outputs = np.array([[np.nan if p["outputs"][n] is None else p["outputs"][n]
                         for n in r.output_names] for p in points], dtype=float)
    assert np.array_equal(r.outputs, outputs, equal_nan=True)
    for row, p in zip(r.multipliers, points):
        assert row[:len(p["multipliers"])].tolist() == [complex(a, b) for a, b in p["multipliers"]]


def _study_result(tmp_path, text):
    """A study of `text` run into tmp_path/out: its result (also when a job failed) and the
    folder."""
    study = tmp_path / "study.toml"
    study.write_text(text)
    out = tmp_path / "out"
    try:
        return hybridgait.study(str(study), out=str(out)), out
    except hybridgait.NumericalFailure as e:
        return e.result, out


def test_a_studys_optimize_job_is_in_its_result(tmp_path):
    r, out = _study_result(tmp_path, 'name = "opt"\nmodel = "simplest_walker"\n'
                           '[[jobs]]\nkind = "optimize"\nname = "fast"\nvary = ["slope"]\n'
                           'objective = "speed"\nbounds = { slope = [0.005, 0.012] }\n'
                           'max_evals = 6\n')
    opt = r.results["fast"]
    assert isinstance(opt, hybridgait.OptimizeResult)
    assert opt.to_dict() == json.loads((out / "fast.json").read_text())
    assert opt.varied == ["slope"] and opt.values.shape == (1,)


def test_a_studys_optimal_gaits_job_is_in_its_result(tmp_path):
    r, out = _study_result(tmp_path, 'name = "gaits"\nmodel = "actuated_biped"\n'
                           '[[jobs]]\nkind = "optimal_gaits"\nname = "g"\n'
                           'vary = ["hip_offset", "coship_1"]\nalgorithm = "cobyla"\n'
                           'max_evals = 8\n'
                           'bounds = { hip_offset = [0.008, 0.016], coship_1 = [-0.01, 0.016] }\n'
                           'along = {param = "slope", values = [0.0, 0.002]}\n')
    g = r.results["g"]
    assert isinstance(g, hybridgait.OptimalGaitsResult)
    assert g.to_dict() == json.loads((out / "g.json").read_text())
    assert g.param == "slope" and g.values.tolist() == [0.0, 0.002]
    assert g.varied == ["hip_offset", "coship_1"]
    assert all(isinstance(p, hybridgait.OptimizeResult) for p in g.points)
    csv = np.genfromtxt(out / "g.csv", delimiter=",", names=True, dtype=None, encoding=None)
    assert csv["slope"].tolist() == g.values.tolist()
    for row, point, optimal in zip(csv, g.points, g.optimal):
        assert row["status"] == point.status
        assert row["COT"] == point.final_objective
        if point.status in ("optimized", "not_improved"):
            assert optimal == point.final_objective
    assert g.warm_starts[0] == -1


def test_the_extension_holds_no_command_line_code():
    """The module is bound to the library: no symbol of the command line's namespace
    (hybridgait::cli, mangled "10hybridgait3cli") is in the extension."""
    with open(hybridgait._core.__file__, "rb") as f:
        assert b"10hybridgait3cli" not in f.read()


@pytest.mark.parametrize("kw, args", [
    (dict(bounds={"slope": (0.01, 0.005)}), ["--bounds", "slope=0.01:0.005"]),
    (dict(bounds={"slope": (0.01, 0.01)}), ["--bounds", "slope=0.01:0.01"]),
    (dict(bounds={"slope": (float("nan"), 0.01)}), ["--bounds", "slope=nan:0.01"]),
    (dict(set={"slope": float("inf")}), ["--set", "slope=inf"]),
    (dict(rtol=1e-20), ["--rtol", "1e-20"]),
    (dict(max_evals=0), ["--max-evals", "0"]),
])
def test_typed_values_are_refused_with_the_command_lines_message(cli, kw, args):
    with pytest.raises(hybridgait.InvalidArgumentError) as e:
        hybridgait.optimize("simplest_walker", vary=["slope"], objective="speed", **kw)
    code, _, err = cli("optimize", "simplest_walker", "--vary", "slope", "--objective", "speed",
                       *args)
    assert code == 2
    assert err.strip() == "hybridgait optimize: error: " + str(e.value)


def test_an_integer_beyond_long_gets_the_command_lines_message(cli):
    with pytest.raises(hybridgait.InvalidArgumentError) as e:
        hybridgait.simulate("simplest_walker", strides=10 ** 30)
    code, _, err = cli("simulate", "simplest_walker", "--strides", str(10 ** 30))
    assert code == 2 and err.strip() == "hybridgait simulate: error: " + str(e.value)


# floquet() and the Model stride methods read their keywords through the stride map's field
# declarations (hybridgait/jobs/stride_map_job.h): find-cycle's free, periodic, strides and
# integrator fields, floquet()'s own Floquet method and fixed_period.
def test_floquet_and_stride_map_keywords_are_declared_as_find_cycles(cli):
    floquet = [key for key, _ in hybridgait._core.job_fields("floquet")]
    assert floquet == ["model", "set", "init", "raw_init", "floquet", "fixed_period", "free",
                       "periodic", "strides", "rtol", "atol", "t_max", "method"]
    stride_map = dict(hybridgait._core.job_fields("stride_map"))
    find_cycle = dict(hybridgait._core.job_fields("find_cycle"))
    for key in ("free", "periodic", "strides", "rtol", "atol", "t_max", "method"):
        assert stride_map[key] == find_cycle[key], key
    # Their values are refused with find-cycle's messages.
    m = hybridgait.model("simplest_walker")
    for call, kw, args in [
            (hybridgait.floquet, dict(strides=0), ["--strides", "0"]),
            (hybridgait.floquet, dict(rtol=1e-20), ["--rtol", "1e-20"]),
            (hybridgait.floquet, dict(strides=1001), ["--strides", "1001"]),
            (m.stride, dict(strides=0), ["--strides", "0"]),
            (m.stride_map, dict(atol=-1.0), ["--atol", "-1"])]:
        with pytest.raises(hybridgait.Error) as e:
            call("simplest_walker", **kw) if call is hybridgait.floquet else call(**kw)
        code, _, err = cli("find-cycle", "simplest_walker", *args)
        assert code == 2
        assert err.strip() == "hybridgait find-cycle: error: " + str(e.value), kw


def test_an_unknown_floquet_keyword_is_a_type_error_naming_the_known_ones():
    with pytest.raises(TypeError, match="floquet\\(\\) got an unexpected keyword argument "
                                        "'stride'; known: set, init, raw_init, floquet"):
        hybridgait.floquet("simplest_walker", stride=2)


def test_curve_near_is_a_typed_value_of_the_second_parameter():
    """near=VALUE is the value of with_: a non-finite one is refused as --near slope=nan is."""
    with pytest.raises(hybridgait.InvalidArgumentError, match="invalid value 'nan' for --near "
                                                              "slope: not finite"):
        hybridgait.curve("compass_gait", type="fold", param="mh", to=11.0, with_="slope",
                         near=float("nan"))
