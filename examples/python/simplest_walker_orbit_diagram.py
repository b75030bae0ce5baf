#!/usr/bin/env python3
"""Orbit diagram of the simplest walker: the stance angle at heelstrike against the slope.

    python3 examples/python/simplest_walker_orbit_diagram.py --out /tmp

As Garcia et al. (1998) did: the slope is raised step by step, each walk starting where the last
one ended; after a transient, the stance angle theta just after each of the next heelstrikes is
plotted. The period-one gait doubles near slope 0.0151 and goes on to chaos until the walker falls.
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
    parser.add_argument("--out", default=".", help="folder for simplest_walker_orbit_diagram.png")
    parser.add_argument("--slopes", type=int, default=60, help="number of slopes")
    parser.add_argument("--transient", type=int, default=100, help="strides left out")
    parser.add_argument("--keep", type=int, default=32, help="strides plotted per slope")
    args = parser.parse_args()

    walker = hybridgait.model("simplest_walker")
    init = dict(zip(walker.state_names, walker.default_state.tolist()))
    xs, ys = [], []
    fell_at = None
    for slope in np.linspace(0.009, 0.0195, args.slopes):
        try:
            walk = hybridgait.simulate(walker, set={"slope": slope}, init=init,
                                       strides=args.transient + args.keep, method="dopri5")
        except hybridgait.NumericalFailure as failure:
            fell_at = slope
            print(f"slope {slope:.5f}: {failure.status} ({failure.message})")
            break
        init = dict(zip(walk.state_names, walk.final_state.tolist()))
        thetas = [e["y_plus"]["theta"] for e in walk.events[-args.keep:]]
        xs += [slope] * len(thetas)
        ys += thetas
    distinct = len(set(np.round(ys[-args.keep:], 6))) if ys else 0
    print(f"{len(set(xs))} slopes walked; at the last one {distinct} distinct heelstrike angles"
          + (f"; fell at slope {fell_at:.5f}" if fell_at else ""))

    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(xs, ys, "k.", ms=1.5)
    ax.set_xlabel("slope [rad]")
    ax.set_ylabel("theta after heelstrike [rad]")
    ax.set_title("simplest_walker: orbit diagram")
    fig.tight_layout()
    path = os.path.join(args.out, "simplest_walker_orbit_diagram.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
