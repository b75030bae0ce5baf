#!/usr/bin/env python3
"""Generates the Bounding Quadruped's dynamics terms for tests/bench/quadruped_floor.h.

An independent derivation of the model of models/bounding_quadruped/README.md (Remy's planar
bounding quadruped), written for the benchmark floor: sympy builds the five bodies' centre-of-mass
positions and orientations from the kinematics, and from them

  M(q)          the mass matrix, sum_b m_b J_b^T J_b + j_b r_b^T r_b,
  h(q, dq)      gravity and Coriolis/centrifugal forces, sum_b J_b^T m_b (g - dJ_b/dt dq)
                (the projected Newton-Euler form, equal to Lagrange's h_cg),
  J_F, J_B      the rolling-contact Jacobians (foot centre plus the disc's rolling term),
  b_F, b_B      their convective terms dJ/dt dq,
  P_F,y, P_B,y  the feet's lowest points (the touchdown guards),

and prints one C++ function with common subexpressions eliminated. The script checks the
structure the hand-written solve relies on: M's leg block (rows and columns alphaF, lF, alphaB,
lB) is diagonal, and the contact Jacobians' x and y columns are the identity.

Usage: gen_quadruped_floor.py OUTPUT.h   (CMake runs it at build time; nothing generated is
committed).
"""
import sys

import sympy as sp
from sympy.printing.cxx import CXX11CodePrinter


def main():
    out = sys.argv[1]
    x, y, phi, aF, lF, aB, lB = q = sp.symbols("q0:7")
    dq = sp.symbols("dq0:7")
    m1, m2, m3, l1, l2, l3, r, j1, j2, j3, gx, gy = sp.symbols(
        "m1 m2 m3 l1 l2 l3 r j1 j2 j3 gx gy")
    qv, dqv = sp.Matrix(q), sp.Matrix(dq)
    b = sp.Matrix([sp.cos(phi), sp.sin(phi)])
    c = sp.Matrix([x, y])
    hips = {"F": c + l1 * b, "B": c - l1 * b}
    angle = {"F": aF + phi, "B": aB + phi}
    length = {"F": lF, "B": lB}
    e = {k: sp.Matrix([sp.sin(angle[k]), -sp.cos(angle[k])]) for k in "FB"}
    # (mass, inertia, centre of mass, orientation) of the five bodies.
    bodies = [(m1, j1, c, phi)]
    for k in "FB":
        bodies.append((m2, j2, hips[k] + l2 * e[k], angle[k]))
        bodies.append((m3, j3, hips[k] + (length[k] - l3) * e[k], angle[k]))
    g = sp.Matrix([gx, gy])

    def bias(J):
        # dJ/dt dq = d(J dq)/dq dq
        return (J * dqv).jacobian(qv) * dqv

    M = sp.zeros(7, 7)
    h = sp.zeros(7, 1)
    for m, j, pos, th in bodies:
        Jb = pos.jacobian(qv)
        rb = sp.Matrix([th]).jacobian(qv)
        M += m * Jb.T * Jb + j * rb.T * rb
        h += Jb.T * (m * (g - bias(Jb)))
    contacts = {}
    for k in "FB":
        centre = hips[k] + length[k] * e[k]
        J = centre.jacobian(qv) + sp.Matrix([[r], [0]]) * sp.Matrix([angle[k]]).jacobian(qv)
        contacts[k] = (J, bias(J), centre[1] - r)

    for i in range(3, 7):
        for k in range(3, 7):
            if i != k and sp.simplify(M[i, k]) != 0:
                sys.exit(f"gen_quadruped_floor: M[{i},{k}] = {M[i, k]} is not zero")
    for k in "FB":
        J = contacts[k][0]
        if J[:, 0:2] != sp.eye(2):
            sys.exit(f"gen_quadruped_floor: J_{k}'s x, y columns are not the identity")

    # Outputs: A (3x3 upper triangle), B (3x4), D (4), h (7), J_F and J_B columns 2..6 (x row,
    # then y row), b_F, b_B, heights.
    names, exprs = [], []

    def put(name, expr):
        names.append(name)
        exprs.append(expr)

    for i in range(3):
        for k in range(i, 3):
            put(f"t->A[{i}][{k}]", M[i, k])
    for i in range(3):
        for k in range(4):
            put(f"t->B[{i}][{k}]", M[i, 3 + k])
    for i in range(4):
        put(f"t->D[{i}]", M[3 + i, 3 + i])
    for i in range(7):
        put(f"t->h[{i}]", h[i])
    for n, k in enumerate("FB"):
        J, bk, height = contacts[k]
        for row in range(2):
            for col in range(2, 7):
                put(f"t->J[{n}][{row}][{col - 2}]", J[row, col])
            put(f"t->b[{n}][{row}]", bk[row])
        put(f"t->height[{n}]", height)

    subs = {x: 0}  # nothing depends on x; keeps the printed code free of an unused input
    exprs = [sp.sympify(ex).subs(subs) for ex in exprs]
    trig = {sp.sin(phi): sp.Symbol("s_phi"), sp.cos(phi): sp.Symbol("c_phi"),
            sp.sin(aF + phi): sp.Symbol("s_thF"), sp.cos(aF + phi): sp.Symbol("c_thF"),
            sp.sin(aB + phi): sp.Symbol("s_thB"), sp.cos(aB + phi): sp.Symbol("c_thB")}
    exprs = [sp.expand(ex.subs(trig)) for ex in exprs]
    leftover = set().union(*(ex.atoms(sp.sin, sp.cos) for ex in exprs))
    if leftover:
        sys.exit(f"gen_quadruped_floor: trigonometric terms left after substitution: {leftover}")
    repl, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("w"), optimizations="basic")

    inputs = {**{f"q{i}": f"q[{i}]" for i in range(7)}, **{f"dq{i}": f"dq[{i}]" for i in range(7)}}
    for n in ["m1", "m2", "m3", "l1", "l2", "l3", "r", "j1", "j2", "j3", "gx", "gy"]:
        inputs[n] = f"k.{n}"
    printer = CXX11CodePrinter()

    # Inputs renamed by symbol substitution (robust against name prefixes).
    symbol_map = {sp.Symbol(n): sp.Symbol(t) for n, t in inputs.items()}
    lines = []
    for w, ex in repl:
        lines.append(f"  const double {w} = {printer.doprint(ex.xreplace(symbol_map))};")
    for name, ex in zip(names, reduced):
        lines.append(f"  {name} = {printer.doprint(sp.sympify(ex).xreplace(symbol_map))};")

    with open(out, "w") as f:
        f.write("// Generated by tools/gen_quadruped_floor.py at build time; do not edit.\n")
        f.write("#pragma once\n\n#include <cmath>\n\n")
        f.write("namespace hybridgait::bench::quadruped_floor {\n\n")
        f.write("inline void GeneratedTerms(const double* q, const double* dq, const Constants& k,\n"
                "                           Terms* t) {\n")
        f.write("  const double s_phi = std::sin(q[2]), c_phi = std::cos(q[2]);\n")
        f.write("  const double s_thF = std::sin(q[3] + q[2]), c_thF = std::cos(q[3] + q[2]);\n")
        f.write("  const double s_thB = std::sin(q[5] + q[2]), c_thB = std::cos(q[5] + q[2]);\n")
        f.write("\n".join(lines))
        f.write("\n}\n\n}  // namespace hybridgait::bench::quadruped_floor\n")


if __name__ == "__main__":
    main()
