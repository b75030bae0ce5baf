#!/usr/bin/env python3
"""A Newton iteration written in Python on hybridgait's stride map.

    python3 examples/python/newton_stride_map.py --out /tmp

The simplest walker's limit cycles are fixed points of its stride map P on the free states
(theta, dtheta); phi = 2 theta and dphi follow on the section. Newton's method on
r(x) = P(x) - x with the exact Jacobian dP/dx (sensitivities and saltation matrices) from
stride_jacobian() finds Garcia's short-period gait from (0.19, -0.20), quadratically; the result
is checked against hybridgait.find_cycle.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hybridgait  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=".", help="folder for newton_stride_map.png")
    args = parser.parse_args()

    walker = hybridgait.model("simplest_walker")
    free = [walker.state_names.index(n) for n in walker.section.free]  # theta, dtheta
    x = walker.default_state.copy()
    x[free] = [0.19, -0.20]
    residuals = []
    for iteration in range(20):
        r = walker.stride_map(x)[free] - x[free]
        residuals.append(np.max(np.abs(r)))
        print(f"iteration {iteration}: x = {x[free]}, max |P(x) - x| = {residuals[-1]:.3e}")
        if residuals[-1] < 1e-13:
            break
        jac = walker.stride_jacobian(x, wrt=walker.section.free, exact=True)[free, :]
        x[free] -= np.linalg.solve(jac - np.eye(len(free)), r)
    cycle = hybridgait.find_cycle(walker, init=dict(zip(walker.section.free, x[free].tolist())))
    diff = np.max(np.abs(cycle.state[free] - x[free]))
    mu = np.linalg.eigvals(walker.stride_jacobian(x, wrt=walker.section.free, exact=True)[free, :])
    print(f"Newton: theta* = {x[free][0]:.14f}, dtheta* = {x[free][1]:.14f} after {iteration} "
          f"iterations; find_cycle agrees to {diff:.1e}; multipliers {np.round(mu, 6)}")

    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.semilogy(range(len(residuals)), np.maximum(residuals, 1e-17), "o-")
    ax.set_xlabel("Newton iteration")
    ax.set_ylabel("max |P(x) - x|")
    ax.set_title("simplest_walker: Newton on the stride map")
    fig.tight_layout()
    path = os.path.join(args.out, "newton_stride_map.png")
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
