#!/usr/bin/env python3
"""Garcia's simplest walker written in Python, found and followed by hybridgait.

    python3 examples/python/simplest_walker_in_python.py --out /tmp

The model (Garcia, Chatterjee, Ruina, Coleman 1998: a point-mass hip on massless legs walking
down a slope; l = g = M = 1) is a hybridgait.PythonModel: its layout as class attributes, its
flow, heelstrike guard and jump map as functions returning NumPy arrays (scalar math through
`math`, which is the C library's, as the built-in's), with their Jacobians for exact Floquet
multipliers. Registered, it runs through the library's own analyses like a built-in: the cycle
search, fd and exact Floquet multipliers, and continuation in the slope. The script compares its
cycle and multipliers with the built-in simplest_walker's.
"""
import argparse
import math
import os

import numpy as np

import hybridgait


class PySimplestWalker(hybridgait.PythonModel):
    name = "py_simplest_walker"
    description = "Garcia et al. 1998 simplest walking model, written in Python"
    states = [
        ("theta", "rad", 0.20031090049483, "stance-leg angle from the slope normal"),
        ("dtheta", "rad/sqrt(l/g)", -0.19983247291764, "stance-leg angular rate"),
        ("phi", "rad", 0.40062180098966, "angle from the stance leg to the swing leg"),
        ("dphi", "rad/sqrt(l/g)", -0.0158229999337, "inter-leg angular rate"),
    ]
    parameters = [
        {"name": "slope", "unit": "rad", "default": 0.009, "description": "ground slope",
         "lower": -np.pi / 2, "upper": np.pi / 2, "lower_open": True, "upper_open": True},
    ]
    event_specs = [("heelstrike", "rising", 0, "phi - 2 theta rises through zero, theta < 0")]
    section = {"free": ["theta", "dtheta"], "periodic": ["theta", "dtheta"],
               "dependent": ["phi", "dphi"], "description": "just after heelstrike"}
    outputs = [("step_length", "l", "distance between the feet at heelstrike"),
               {"name": "speed", "unit": "sqrt(g*l)", "ratio": ("step_length", "stride_time")}]

    def flow(self, t, y, z, p):
        theta, dtheta, phi, _ = y
        s, c = math.sin(theta - p[0]), math.cos(theta - p[0])
        return np.array([dtheta, s, y[3], s + dtheta * dtheta * math.sin(phi) - c * math.sin(phi)])

    def events(self, t, y, z, p):
        return np.array([y[2] - 2.0 * y[0]])

    def active(self, event, t, y, z, p):
        return y[0] < 0  # after mid-stance: the guard's mid-swing zero is foot scuffing

    def jump(self, event, t, y, z, p):
        c2 = math.cos(2.0 * y[0])
        return np.array([-y[0], c2 * y[1], -2.0 * y[0], c2 * (1.0 - c2) * y[1]]), z, True

    def complete_section(self, y, z, p):
        return np.array([y[0], y[1], 2.0 * y[0], (1.0 - math.cos(2.0 * y[0])) * y[1]])

    def stride_outputs(self, y_start, z_start, y_minus, z_minus, y_end, z_end, p, duration):
        return np.array([2.0 * math.sin(abs(y_minus[0]))])

    # Jacobians (row i: the derivatives of entry i by theta, dtheta, phi, dphi).
    def flow_jacobian(self, t, y, z, p):
        theta, dtheta, phi, _ = y
        s, c = math.sin(theta - p[0]), math.cos(theta - p[0])
        return np.array([[0.0, 1.0, 0.0, 0.0],
                         [c, 0.0, 0.0, 0.0],
                         [0.0, 0.0, 0.0, 1.0],
                         [c + s * math.sin(phi), 2.0 * dtheta * math.sin(phi),
                          (dtheta * dtheta - c) * math.cos(phi), 0.0]])

    def event_gradient(self, event, t, y, z, p):
        return np.array([-2.0, 0.0, 1.0, 0.0])

    def jump_jacobian(self, event, t, y, z, p):
        c2, s2 = math.cos(2.0 * y[0]), math.sin(2.0 * y[0])
        return np.array([[-1.0, 0.0, 0.0, 0.0],
                         [-2.0 * s2 * y[1], c2, 0.0, 0.0],
                         [-2.0, 0.0, 0.0, 0.0],
                         [-2.0 * s2 * (1.0 - 2.0 * c2) * y[1], c2 * (1.0 - c2), 0.0, 0.0]])

    def complete_section_jacobian(self, y, z, p):
        s2 = math.sin(2.0 * y[0])
        return np.array([[1.0, 0.0, 0.0, 0.0],
                         [0.0, 1.0, 0.0, 0.0],
                         [2.0, 0.0, 0.0, 0.0],
                         [2.0 * s2 * y[1], 1.0 - math.cos(2.0 * y[0]), 0.0, 0.0]])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=".", help="folder for the branch's CSV file")
    args = parser.parse_args()

    walker = hybridgait.register_model(PySimplestWalker)
    init = {"theta": 0.2, "dtheta": -0.2}
    mine = walker.find_cycle(init=init)
    exact = walker.find_cycle(init=init, floquet="exact")
    builtin = hybridgait.find_cycle("simplest_walker", init=init)
    print("cycle (theta, dtheta):", mine.state[:2], "stride time", mine.stride_time)
    print("multipliers fd:   ", np.sort_complex(mine.multipliers))
    print("multipliers exact:", np.sort_complex(exact.multipliers))
    print("largest difference from the built-in: state %.2e, multipliers %.2e" % (
        np.max(np.abs(mine.state - builtin.state)),
        np.max(np.abs(np.sort_complex(mine.multipliers) - np.sort_complex(builtin.multipliers)))))
    branch = walker.continue_branch(param="slope", to=0.012, init=mine.init, raw_init=True,
                                    out=os.path.join(args.out, "py_simplest_walker_branch.csv"))
    print(f"{len(branch.values)} points from slope {branch.values[0]:.4g} to "
          f"{branch.values[-1]:.4g}; stable at every one: {all(branch.stable)}")


if __name__ == "__main__":
    main()
