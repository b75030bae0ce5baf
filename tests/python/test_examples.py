"""The examples in examples/python/ run (matplotlib's Agg backend, files into a temp dir)."""
import os
import re
import subprocess
import sys

import pytest


def run_example(source_dir, name, out, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    path = os.path.join(source_dir, "examples", "python", name)
    p = subprocess.run([sys.executable, path, "--out", str(out), *args], capture_output=True,
                       text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    return p.stdout


def check_png(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_passive_biped_multipliers(source_dir, tmp_path):
    out = run_example(source_dir, "passive_biped_multipliers.py", tmp_path)
    check_png(tmp_path / "passive_biped_multipliers.png")
    assert "stable: True" in out
    m = re.search(r"(\d+) points from slope ([\d.]+) to ([\d.]+)", out)
    assert m and int(m.group(1)) > 5 and float(m.group(3)) == pytest.approx(0.002)


def test_simplest_walker_orbit_diagram(source_dir, tmp_path):
    out = run_example(source_dir, "simplest_walker_orbit_diagram.py", tmp_path, "--slopes", "40",
                      "--transient", "60")
    check_png(tmp_path / "simplest_walker_orbit_diagram.png")
    m = re.search(r"(\d+) slopes walked; at the last one (\d+) distinct", out)
    # past the period doubling at 0.0151 the gait has at least two heelstrike angles
    assert m and int(m.group(1)) > 25 and int(m.group(2)) >= 2


def test_newton_on_the_stride_map(source_dir, tmp_path):
    out = run_example(source_dir, "newton_stride_map.py", tmp_path)
    check_png(tmp_path / "newton_stride_map.png")
    m = re.search(r"theta\* = ([-\d.]+), dtheta\* = ([-\d.]+) after (\d+) iterations; "
                  r"find_cycle agrees to ([\d.e+-]+)", out)
    assert m
    assert float(m.group(1)) == pytest.approx(0.19393736960624, abs=1e-9)
    assert float(m.group(2)) == pytest.approx(-0.20386692731962, abs=1e-9)
    assert int(m.group(3)) <= 8 and float(m.group(4)) < 1e-9


def test_simplest_walker_in_python(source_dir, tmp_path):
    out = run_example(source_dir, "simplest_walker_in_python.py", tmp_path)
    m = re.search(r"largest difference from the built-in: state ([\d.e+-]+), multipliers "
                  r"([\d.e+-]+)", out)
    assert m and float(m.group(1)) < 1e-9 and float(m.group(2)) < 1e-9
    assert "stable at every one: True" in out
    assert (tmp_path / "py_simplest_walker_branch.csv").read_text().count("\n") > 3
