#!/usr/bin/env python3
"""Find the passive biped's limit cycle and plot its Floquet multipliers against the slope.

    python3 examples/python/passive_biped_multipliers.py --out /tmp

The cycle is found at the model's default slope (1 degree) with exact multipliers, then followed in
slope down to 0.002 rad by pseudo-arclength continuation; the plot shows the modulus of every
non-trivial multiplier along the branch and the stability limit |mu| = 1.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hybridgait  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=".", help="folder for passive_biped_multipliers.png")
    args = parser.parse_args()

    biped = hybridgait.model("passive_biped")
    cycle = biped.find_cycle(floquet="exact")
    print(f"cycle at slope {cycle.parameters['slope']:.6f} rad: "
          + ", ".join(f"{n} = {v:.6f}" for n, v in zip(cycle.state_names, cycle.state)))
    print("multipliers:", np.round(cycle.floquet.nontrivial, 6), "stable:", cycle.stable)

    branch = biped.continue_branch(param="slope", to=0.002)
    mu = np.abs(branch.multipliers)
    kinds = cycle.floquet.kinds  # the same kinds at every point of the branch
    nontrivial = [k for k, kind in enumerate(kinds) if kind == "non_trivial"]

    fig, ax = plt.subplots(figsize=(5, 3.5))
    for k in nontrivial:
        ax.plot(branch.values, mu[:, k], "o-", ms=3, label=f"|mu_{k + 1}|")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="|mu| = 1")
    ax.set_xlabel("slope [rad]")
    ax.set_ylabel("|Floquet multiplier|")
    ax.set_title("passive_biped: multipliers along the slope")
    ax.legend()
    fig.tight_layout()
    path = os.path.join(args.out, "passive_biped_multipliers.png")
    fig.savefig(path, dpi=100)
    print(f"{len(branch.points)} points from slope {branch.values[0]:.6f} to "
          f"{branch.values[-1]:.6f}; largest |mu| {np.nanmax(mu):.6f}; wrote {path}")


if __name__ == "__main__":
    main()
