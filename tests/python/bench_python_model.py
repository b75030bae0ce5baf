#!/usr/bin/env python3
"""Benchmark (not a test; BENCHMARKS.md "Python models"): the simplest walker written in Python
(examples/python/simplest_walker_in_python.py) against the built-in simplest_walker:

  - one right-hand side: HybridModel::FlowMap called in a C++ loop with the GIL released, as the
    integrators call it (for the Python model: GIL, arrays in, the user's flow, result checked and
    copied out);
  - one stride from Garcia's long-period fixed point (StrideMap::Apply in a C++ loop, the
    integrator's calls to flow, events, active and jump included);
  - one exact stride Jacobian (sensitivities and saltation matrices: flow_jacobian and
    jump_jacobian on top).

CPU time, medians of interleaved repetitions in one process, and the ratio Python / built-in.

    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_python_model.py [--method dopri5]
"""
import argparse
import importlib.util
import os
import statistics
import time

import numpy as np

import hybridgait
from hybridgait import _core

HERE = os.path.dirname(os.path.abspath(__file__))


def load_walker():
    path = os.path.join(HERE, "..", "..", "examples", "python", "simplest_walker_in_python.py")
    spec = importlib.util.spec_from_file_location("simplest_walker_in_python", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return hybridgait.register_model(module.PySimplestWalker)


def cpu(f, n):
    t0 = time.process_time()
    for _ in range(n):
        f()
    return (time.process_time() - t0) / n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--method", default="adams")
    ap.add_argument("--repeats", type=int, default=11)
    a = ap.parse_args()

    mine = load_walker()
    builtin = hybridgait.model("simplest_walker")
    x = builtin.default_state
    p = builtin.default_parameters
    maps = {m.name: m._map(None, None, None, None, None, None, a.method) for m in (mine, builtin)}
    for m in (mine, builtin):
        m.stride_map(x, method=a.method)  # warm up
    names = (mine.name, builtin.name)
    rhs = {n: [] for n in names}
    stride = {n: [] for n in names}
    jac = {n: [] for n in names}
    y, z, pp = x.tolist(), [], p.tolist()
    for _ in range(a.repeats):  # interleaved, so that the machine's load falls on both alike
        for n in names:
            rhs[n].append(_core._time_flow(n, 0.1, y, z, pp, 20000 if n == builtin.name else 2000))
            stride[n].append(maps[n].time_apply(x, None, p, 200 if n == builtin.name else 10))
            jac[n].append(cpu(lambda: maps[n].jacobian(x, None, p, [0, 1], [], True),
                              50 if n == builtin.name else 3))
    print(f"method {a.method}, {a.repeats} repetitions, medians (CPU time)")
    for label, d, unit, scale in (("right-hand side", rhs, "us", 1e6),
                                  ("stride", stride, "us", 1e6),
                                  ("exact stride Jacobian", jac, "ms", 1e3)):
        py_t, cpp_t = statistics.median(d[mine.name]), statistics.median(d[builtin.name])
        ratio = statistics.median(q / c for q, c in zip(d[mine.name], d[builtin.name]))
        print(f"  {label:22s} Python {py_t * scale:10.3f} {unit}   built-in "
              f"{cpp_t * scale:10.3f} {unit}   ratio {ratio:7.1f}x")
    y_py = mine.stride_map(x, method=a.method)
    y_cpp = builtin.stride_map(x, method=a.method)
    print(f"  stride ends agree to {np.max(np.abs(y_py - y_cpp)):.1e}")


if __name__ == "__main__":
    main()
