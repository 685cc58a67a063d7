#!/usr/bin/env python3
"""Writes bench/scaling/family_nN.json, the verifier's scaling family, for the given N.

x' = A x + 0.3 x_i^3 + 0.2 x_(i-1)^2 x_(i+1) (indices cyclic), A banded: -1 on the diagonal, 1.5 above,
-0.5 below. V = x^T P x with A^T P + P A = -I (solved exactly as a linear system). c* is the smallest
V over sampled points where dV/dt >= 0 (rays from 0 in random directions, scanned outwards, then
bisected, the best direction refined by random steps); the spec certifies dV/dt < 0 on {V <= 0.5 c*} minus [-0.05, 0.05]^N, inside the bounding
box of that ellipsoid widened by 5 % (|x_i| <= 1.05 sqrt(c (P^-1)_ii), to 3 decimals).
Pure Python (no numpy). Usage: generate_family.py N [N ...]
"""
import json
import math
import random
import sys


def solve(a, b):
    n = len(a)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c and m[r][c] != 0.0:
                f = m[r][c] / m[c][c]
                for k in range(c, n + 1):
                    m[r][k] -= f * m[c][k]
    return [m[i][n] / m[i][i] for i in range(n)]


def lyapunov(a):
    n = len(a)
    # Unknowns P[i][j]; equation (A^T P + P A)[i][j] = -delta_ij.
    rows, rhs = [], []
    for i in range(n):
        for j in range(n):
            row = [0.0] * (n * n)
            for k in range(n):
                row[k * n + j] += a[k][i]
                row[i * n + k] += a[k][j]
            rows.append(row)
            rhs.append(-1.0 if i == j else 0.0)
    p = solve(rows, rhs)
    return [[p[i * n + j] for j in range(n)] for i in range(n)]


def inverse(a):
    n = len(a)
    cols = [solve(a, [1.0 if i == j else 0.0 for i in range(n)]) for j in range(n)]
    return [[cols[j][i] for j in range(n)] for i in range(n)]


def family(n):
    a = [[0.0] * n for _ in range(n)]
    for i in range(n):
        a[i][i] = -1.0
        if i + 1 < n:
            a[i][i + 1] = 1.5
        if i > 0:
            a[i][i - 1] = -0.5
    p = lyapunov(a)

    def f(x):
        return [sum(a[i][j] * x[j] for j in range(n)) + 0.3 * x[i] ** 3 + 0.2 * x[i - 1] ** 2 * x[(i + 1) % n]
                for i in range(n)]

    def v(x):
        return sum(p[i][j] * x[i] * x[j] for i in range(n) for j in range(n))

    def vdot(x):
        fx = f(x)
        return 2.0 * sum(p[i][j] * x[j] * fx[i] for i in range(n) for j in range(n))

    def level(u):
        s = math.sqrt(v(u))
        u = [x / s for x in u]  # V(u) = 1: the level along the ray is r^2
        r = 0.05
        while r < 10.0 and vdot([r * x for x in u]) < 0.0:
            r *= 1.05
        if r >= 10.0:
            return math.inf
        lo, hi = r / 1.05, r
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            if vdot([mid * x for x in u]) < 0.0:
                lo = mid
            else:
                hi = mid
        return hi * hi

    rng = random.Random(n)
    best, best_u = math.inf, None
    for _ in range(3000):
        u = [rng.gauss(0.0, 1.0) for _ in range(n)]
        c_u = level(u)
        if c_u < best:
            best, best_u = c_u, u
    # Local refinement of the best direction (random steps, shrinking).
    step = 0.1
    for _ in range(1500):
        u = [x + step * rng.gauss(0.0, 1.0) for x in best_u]
        c_u = level(u)
        if c_u < best:
            best, best_u = c_u, u
        else:
            step = max(step * 0.995, 1e-4)
    c = 0.5 * best
    pinv = inverse(p)
    names = [f"x{i + 1}" for i in range(n)]
    half = [round(1.05 * math.sqrt(c * pinv[i][i]), 3) for i in range(n)]
    states = {names[i]: [-half[i], half[i]] for i in range(n)}
    drift = []
    for i in range(n):
        terms = [f"{a[i][j]:+g}*{names[j]}" for j in range(n) if a[i][j] != 0.0]
        text = " ".join(terms) + f" +0.3*{names[i]}^3 +0.2*{names[i - 1]}^2*{names[(i + 1) % n]}"
        drift.append(text.lstrip("+"))
    quad = []
    for i in range(n):
        for j in range(i, n):
            coef = p[i][j] if i == j else 2.0 * p[i][j]
            quad.append(f"{coef:.10g}*{names[i]}*{names[j]}")
    return {
        "name": f"family-n{n}",
        "description": f"x' = A x + 0.3 x_i^3 + 0.2 x_(i-1)^2 x_(i+1), V = x^T P x, c = 0.5 c* (c* ~ {best:.6g})",
        "states": states,
        "exclude": {name: [-0.05, 0.05] for name in names},
        "drift": drift,
        "P": [[float(f"{p[i][j]:.10g}") for j in range(n)] for i in range(n)],
        "constraints": [" + ".join(quad) + f" - {c:.6g}"],
        "min_width": 1e-06,
    }


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        n = int(arg)
        with open(f"{sys.path[0]}/family_n{n}.json", "w") as out:
            json.dump(family(n), out, indent=1)
            out.write("\n")
