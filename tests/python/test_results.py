"""Every numerical call gives the command line's --json document for the same inputs, to the last
bit (the document is parsed back from the binary's output, whose numbers round-trip exactly)."""
import json
import os

import numpy as np
import pytest

import hybridgait


def test_simulate_equals_cli(cli):
    r = hybridgait.simulate("simplest_walker", strides=3, set={"slope": 0.0095},
                            init={"theta": 0.2}, method="dopri5", rtol=1e-9)
    code, doc, _ = cli("simulate", "simplest_walker", "--strides", "3", "--set", "slope=0.0095",
                       "--init", "theta=0.2", "--method", "dopri5", "--rtol", "1e-9", "--json")
    assert code == 0
    assert r.to_dict() == doc
    assert r.ok and r.strides == 3 and len(r.event_times) == 3
    assert r.state_names == ["theta", "dtheta", "phi", "dphi"]
    assert r.final_state.tolist() == [doc["final_state"][n] for n in r.state_names]
    assert r.trajectory is None


def test_simulate_trajectory_equals_cli_csv(cli, tmp_path):
    csv = tmp_path / "walk.csv"
    r = hybridgait.simulate("compass_gait", strides=2, output_interval=0.05)
    code, doc, _ = cli("simulate", "compass_gait", "--strides", "2", "--out", str(csv),
                       "--output-interval", "0.05", "--json")
    assert code == 0
    out = doc.pop("out")
    assert out["written"]
    assert r.to_dict() == doc
    rows = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    header = csv.read_text().splitlines()[0].split(",")
    assert r.columns == header
    assert r.samples.shape == rows.shape == (out["rows"], len(header))
    assert np.array_equal(r.samples, rows)
    assert np.array_equal(r.t, rows[:, 0])
    assert r.trajectory.shape == (rows.shape[0], 4)


@pytest.mark.parametrize("method", ["fd", "exact"])
def test_find_cycle_equals_cli(cli, method):
    r = hybridgait.find_cycle("simplest_walker", init={"theta": 0.1939, "dtheta": -0.2039},
                              floquet=method)
    code, doc, _ = cli("find-cycle", "simplest_walker", "--init", "theta=0.1939", "--init",
                       "dtheta=-0.2039", "--floquet", method, "--json")
    assert code == 0
    assert r.to_dict() == doc
    assert r.converged and r.state_names[:2] == ["theta", "dtheta"]
    assert abs(r.state[0] - 0.19393736960624) < 1e-9
    assert r.multipliers.dtype == np.complex128 and len(r.multipliers) == 4
    assert abs(abs(r.multipliers[0]) - 4.004) < 1e-3
    assert r.floquet.kinds[2:] == ["section_dependent", "section_dependent"]
    assert r.stable is False


@pytest.mark.parametrize("model, method", [("passive_biped", "exact"),
                                           ("simplest_walker", "fd")])
def test_floquet_at_the_cycle_equals_find_cycles(cli, model, method):
    code, doc, _ = cli("find-cycle", model, "--floquet", method, "--json")
    assert code == 0
    init = doc["state"]  # the periodic state, given exactly (no section completion)
    f = hybridgait.floquet(model, init=init, raw_init=True, floquet=method)
    assert f.to_dict() == doc["floquet"]
    assert f.ok and f.multipliers.dtype == np.complex128
    assert f.stable == doc["floquet"]["stable"]


def test_continue_branch_equals_cli(cli, tmp_path):
    save = tmp_path / "branch.json"
    r = hybridgait.continue_branch("simplest_walker", param="slope", to=0.011, save=str(save))
    code, doc, _ = cli("continue", "simplest_walker", "--param", "slope", "--to", "0.011",
                       "--json")
    assert code == 0
    assert r.to_dict() == doc
    assert json.loads(save.read_text()) == doc
    assert r.values[-1] == 0.011 and r.states.shape == (len(r.points), 4)
    assert r.multipliers.shape[0] == len(r.points)
    assert np.all(r.max_abs_multiplier < 1) and all(r.stable)
    assert r.output_names == ["stride_time", "step_length", "speed"]
    assert r.outputs.shape == (len(r.points), 3)
    assert np.array_equal(r.outputs[:, 0], r.stride_time)
    assert np.array_equal(r.outputs[:, 2], r.speed)
    # --resume goes on from the saved branch, as on the command line
    r2 = hybridgait.continue_branch("simplest_walker", param="slope", to=0.012,
                                    resume=str(save))
    code, doc2, _ = cli("continue", "simplest_walker", "--param", "slope", "--to", "0.012",
                        "--resume", str(save), "--json")
    assert code == 0 and r2.to_dict() == doc2


def test_bifurcations_equals_cli(cli):
    r = hybridgait.bifurcations("simplest_walker", param="slope", to=0.0178, max_period=2)
    code, doc, _ = cli("bifurcations", "simplest_walker", "--param", "slope", "--to", "0.0178",
                       "--max-period", "2", "--json")
    assert code == 0
    assert r.to_dict() == doc
    assert [(b.id, b.parent, b.period) for b in r.branches] == [(0, None, 1), (1, 0, 2)]
    assert r.branches[1].born_at["type"] == "period_doubling"
    pd = r.branches[0].bifurcations[0]
    assert pd["criticality"] == "supercritical" and pd["children"] == [1]
    assert abs(r.branches[1].born_at["value"] - 0.015088437941) < 1e-9
    with pytest.raises(hybridgait.InvalidArgumentError, match="--max-period"):
        hybridgait.bifurcations("simplest_walker", param="slope", to=0.0178, max_period=1)


def test_continue_that_stops_early_raises_with_the_branch(cli):
    with pytest.raises(hybridgait.NumericalFailure) as e:
        hybridgait.continue_branch("simplest_walker", param="slope", to=0.02, max_points=3)
    assert e.value.status == "max_points"
    code, doc, _ = cli("continue", "simplest_walker", "--param", "slope", "--to", "0.02",
                       "--max-points", "3", "--json")
    assert code == 3
    assert e.value.result.to_dict() == doc
    assert len(e.value.result.points) == 3


def test_optimize_equals_cli(cli):
    kw = dict(vary=["slope"], objective="speed", bounds={"slope": (0.005, 0.012)}, max_evals=8)
    try:
        r = hybridgait.optimize("simplest_walker", **kw)
        code_py = 0
    except hybridgait.NumericalFailure as e:
        r, code_py = e.result, 3
    code, doc, _ = cli("optimize", "simplest_walker", "--vary", "slope", "--objective", "speed",
                       "--bounds", "slope=0.005:0.012", "--max-evals", "8", "-q", "--json")
    assert code == code_py
    assert r.to_dict() == doc
    assert r.varied == ["slope"] and r.values.shape == (1,)
    assert r.cycle is not None and r.cycle.converged
    assert r.final_objective <= r.start_objective


def test_study_equals_cli(cli, source_dir, tmp_path):
    study = os.path.join(source_dir, "studies", "compass_gait.toml")
    a, b = tmp_path / "py", tmp_path / "cli"
    r = hybridgait.study(study, out=str(a))
    code, doc, _ = cli("study", study, "--out", str(b), "--json")
    assert code == 0
    mine = r.to_dict()
    assert mine.pop("out") == str(a) and doc.pop("out") == str(b)
    assert mine == doc
    for job in r.jobs:
        for f in job["files"].values():
            if f.endswith(".json"):
                x, y = json.loads((a / f).read_text()), json.loads((b / f).read_text())
                for d, folder in ((x, a), (y, b)):  # the samples' path names the folder
                    if "out" in d:
                        assert d["out"].pop("path") == str(folder / (job["name"] + ".csv"))
                assert x == y, f
            elif f.endswith(".csv"):
                assert (a / f).read_text() == (b / f).read_text(), f
    assert set(r.results) == {j["name"] for j in r.jobs}
    cycle = next(x for x in r.results.values() if isinstance(x, hybridgait.CycleResult))
    assert cycle.converged


def test_study_quiet_and_resume(tmp_path, capfd):
    study = tmp_path / "slopes.toml"
    study.write_text('name = "slopes"\nmodel = "simplest_walker"\n'
                     '[[jobs]]\nkind = "find_cycle"\nname = "cycle"\n'
                     '[[jobs]]\nkind = "sweep"\nname = "slopes"\nstart = "cycle"\n'
                     'x = {param = "slope", from = 0.006, to = 0.012, n = 4}\n')
    out = tmp_path / "out"
    first = hybridgait.study(str(study), out=str(out), threads=1)
    assert capfd.readouterr().err == ""  # quiet by default
    # A finished run leaves no checkpoint; a damaged one is refused only when resuming (the
    # flag reaches the study), and a fresh run replaces it.
    (out / "slopes.checkpoint").write_text("garbage\n")
    with pytest.raises(hybridgait.InvalidArgumentError, match="checkpoint"):
        hybridgait.study(str(study), out=str(out), threads=1, resume=True)
    again = hybridgait.study(str(study), out=str(out), threads=1, quiet=False)
    assert first.to_dict() == again.to_dict()
    assert not (out / "slopes.checkpoint").exists()


def test_model_methods_are_the_functions():
    m = hybridgait.model("rimless_wheel")
    a = m.find_cycle(floquet="exact").to_dict()
    b = hybridgait.find_cycle("rimless_wheel", floquet="exact").to_dict()
    assert a == b
    assert m.simulate(strides=2).to_dict() == hybridgait.simulate(m, strides=2).to_dict()


def test_curve_equals_cli(cli):
    r = hybridgait.curve("compass_gait", type="period_doubling", param="mh", to=10.5,
                         with_="slope", near=0.0766)
    code, doc, _ = cli("curve", "compass_gait", "--type", "period_doubling", "--param", "mh",
                       "--to", "10.5", "--with", "slope", "--near", "slope=0.0766", "--json")
    assert code == 0
    assert r.to_dict() == doc
    assert r.status == "reached_end" and r.parameter == "mh" and r.second == "slope"
    assert r.values.shape == (len(doc["points"]), 2)
    assert r.values[-1, 0] == 10.5
    # Every point is a period doubling: a multiplier -1.
    for mu in r.multipliers:
        assert np.min(np.abs(mu + 1)) < 1e-7
    with pytest.raises(hybridgait.InvalidArgumentError, match="name a second, different"):
        hybridgait.curve("compass_gait", type="fold", param="mh", to=11, with_="mh")


def test_find_cycle_multiple_shooting_equals_cli(cli):
    r = hybridgait.find_cycle("compass_gait", strides=2, shooting="multiple", segments=2,
                              floquet="none")
    code, doc, _ = cli("find-cycle", "compass_gait", "--strides", "2", "--shooting", "multiple",
                       "--segments", "2", "--floquet", "none", "--json")
    assert code == 0
    assert r.to_dict() == doc
    assert r.converged and r.shooting == "multiple" and r.segments == 2
    with pytest.raises(hybridgait.UnknownNameError):
        hybridgait.find_cycle("compass_gait", shooting="double")
