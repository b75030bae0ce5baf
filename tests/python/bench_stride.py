#!/usr/bin/env python3
"""Benchmark (not a test; its figures are rows of BENCHMARKS.md): one simplest-walker stride

  - in C++ (StrideMap::Apply in a loop inside the extension: no binding on the way),
  - through the raw binding (_hybridgait.StrideMap.apply),
  - through hybridgait.Model.stride_map (the package's checks and conversions),
  - as a seed-style pure-Python stride: fixed-step RK4 on the same equations, the heelstrike
    located by bisection on the last step, the same jump map,

all from Garcia's long-period fixed point at slope 0.009: CPU time, medians of repetitions in one
process.

    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_stride.py [--method adams|dopri5]
"""
import argparse
import math
import statistics
import time

import numpy as np

import hybridgait

THETA, DTHETA = 0.20031090049483, -0.19983247291764  # Garcia et al. 1998, slope 0.009
SLOPE = 0.009


def flow(y, g):
    th, dth, ph, dph = y
    s, c, sp = math.sin(th - g), math.cos(th - g), math.sin(ph)
    return (dth, s, dph, s + dth * dth * sp - c * sp)


def rk4(y, h, g):
    k1 = flow(y, g)
    k2 = flow([a + 0.5 * h * b for a, b in zip(y, k1)], g)
    k3 = flow([a + 0.5 * h * b for a, b in zip(y, k2)], g)
    k4 = flow([a + h * b for a, b in zip(y, k3)], g)
    return [a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4)]


def python_stride(y, g=SLOPE, h=1e-3, t_max=10.0):
    """One stride in pure Python, as a seed-style framework writes it."""
    guard = lambda y: y[2] - 2 * y[0]  # noqa: E731
    t = 0.0
    while t < t_max:
        y_next = rk4(y, h, g)
        if y_next[0] < 0 and guard(y) < 0 <= guard(y_next):
            lo, hi = 0.0, h  # bisection on the step for the crossing
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if guard(rk4(y, mid, g)) < 0:
                    lo = mid
                else:
                    hi = mid
            ym = rk4(y, hi, g)
            c2 = math.cos(2 * ym[0])
            return [-ym[0], c2 * ym[1], -2 * ym[0], c2 * (1 - c2) * ym[1]], t + hi
        y, t = y_next, t + h
    raise RuntimeError("no heelstrike")


def median_time(f, n, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.process_time()  # CPU time, as the C++ loop's std::clock
        for _ in range(n):
            f()
        times.append((time.process_time() - t0) / n)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--method", default="adams")
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("-n", type=int, default=500, help="strides per repetition")
    a = ap.parse_args()

    walker = hybridgait.model("simplest_walker")
    x = np.array([THETA, DTHETA, 2 * THETA, (1 - math.cos(2 * THETA)) * DTHETA])
    p = np.array([SLOPE])
    raw = walker._map(None, None, None, None, None, None, a.method)
    walker.stride_map(x, method=a.method)  # warm up

    # Interleaved: every repetition times the three ways in turn, so that a shared machine's load
    # falls on all of them alike; the overhead is the median of the per-repetition differences.
    cpp_t, raw_t, pkg_t = [], [], []
    for _ in range(a.repeats):
        cpp_t.append(raw.time_apply(x, None, p, a.n))
        raw_t.append(median_time(lambda: raw.apply(x, None, p), a.n, 1))
        pkg_t.append(median_time(lambda: walker.stride_map(x, p, method=a.method), a.n, 1))
    cpp, binding, package = (statistics.median(t) for t in (cpp_t, raw_t, pkg_t))
    d_raw = statistics.median(r - c for r, c in zip(raw_t, cpp_t))
    d_pkg = statistics.median(k - c for k, c in zip(pkg_t, cpp_t))
    y0 = x.tolist()
    pure = median_time(lambda: python_stride(y0), max(1, a.n // 50), a.repeats)

    y_cpp = walker.stride_map(x, p, method=a.method)
    y_py, _ = python_stride(y0)
    err_cpp = max(abs(y_cpp[0] - THETA), abs(y_cpp[1] - DTHETA))
    err_py = max(abs(y_py[0] - THETA), abs(y_py[1] - DTHETA))
    print(f"method {a.method}, {a.n} strides x {a.repeats} repetitions, medians per stride")
    print(f"  C++ StrideMap::Apply loop        {cpp * 1e6:9.2f} us   err {err_cpp:.1e}")
    print(f"  raw binding StrideMap.apply      {binding * 1e6:9.2f} us   "
          f"(+{d_raw * 1e6:.2f} us, {binding / cpp:.3f}x)")
    print(f"  hybridgait Model.stride_map      {package * 1e6:9.2f} us   "
          f"(+{d_pkg * 1e6:.2f} us, {package / cpp:.3f}x)")
    print(f"  pure-Python RK4 (h = 1e-3)       {pure * 1e6:9.2f} us   err {err_py:.1e}   "
          f"({pure / package:.0f}x Model.stride_map)")


if __name__ == "__main__":
    main()
