#!/usr/bin/env python3
"""Writes linalg_scipy.json: the cases of the matrix exponential, the ZOH discretization and
the discrete algebraic Riccati equation, with SciPy's results, for the tests of smc::linalg's
expm(), c2d() and dare() (tests/framework/linalg/expm_test.cc, c2d_test.cc, dare_test.cc).
Run once with Debian's python3-scipy:

    /usr/bin/python3 tests/data/linalg_reference.py > tests/data/linalg_scipy.json

The cases are made here from a fixed NumPy seed and the aircraft of aircraft.json, and written
out in full (json writes the shortest decimal that reads back as the same double), so the
C++ test needs neither NumPy nor SciPy; linalg_reference_octave.m reads the inputs from the
JSON this writes and solves the same cases with GNU Octave. Never edit a number in the JSON to
make a test pass.

References: scipy.linalg.expm (Al-Mohy and Higham 2009), scipy.signal.cont2discrete(...,
method='zoh'), scipy.linalg.solve_discrete_are(A, B, Q, R, s=N) (QZ on the extended pencil);
K = (R + Bᵀ X B)⁻¹ (Bᵀ X A + Nᵀ) from SciPy's X by numpy.linalg.solve."""
import json
import os
import sys

import numpy as np
import scipy
from scipy import linalg, signal

HERE = os.path.dirname(os.path.abspath(__file__))


def rows(M):
    return [[float(v) for v in row] for row in np.atleast_2d(M)]


def aircraft():
    with open(os.path.join(HERE, "aircraft.json")) as f:
        data = json.load(f)
    return np.array(data["A"], dtype=float), np.array(data["B"], dtype=float)


def expm_cases(rng):
    A_air, _ = aircraft()
    cases = [
        ("random 4x4", rng.normal(size=(4, 4))),
        ("random 8x8", rng.normal(size=(8, 8))),
        ("aircraft A", A_air),
        ("aircraft A*0.02", A_air * 0.02),
        # D M D⁻¹ with D = diag(1e-4, 1, 1e4): entries from 1e-8 to 1e8.
        ("badly scaled 3x3", np.diag([1e-4, 1.0, 1e4]) @ np.array(
            [[-1.0, 2.0, 0.5], [0.3, -2.0, 1.0], [-0.7, 0.4, -3.0]]) @ np.diag([1e4, 1.0, 1e-4])),
        ("non-normal 2x2", np.array([[-1.0, 1e4], [0.0, -2.0]])),
        ("30 randn(6) - 60 I", 30.0 * rng.normal(size=(6, 6)) - 60.0 * np.eye(6)),
    ]
    # One case below each Padé degree's bound θ_m (m = 3, 5, 7, 9) and one just above θ_13.
    M = rng.normal(size=(5, 5))
    for target in (0.01, 0.2, 0.9, 2.0, 5.5):
        cases.append((f"random 5x5 norm1={target}", M * (target / np.abs(M).sum(axis=0).max())))
    return [{"name": name, "A": rows(A), "expA": rows(linalg.expm(A))} for name, A in cases]


def c2d_cases(rng):
    A_air, B_air = aircraft()
    A_rand = rng.normal(size=(5, 5))
    B_rand = rng.normal(size=(5, 2))
    out = []
    for name, A, B in (("aircraft", A_air, B_air), ("random 5x5 m=2", A_rand, B_rand)):
        n, m = B.shape
        for T in (0.001, 0.01, 0.02, 0.1, 1.0):
            Phi, Gamma, _, _, _ = signal.cont2discrete(
                (A, B, np.eye(n), np.zeros((n, m))), T, method="zoh")
            out.append({"name": f"{name} T={T}", "A": rows(A), "B": rows(B), "T": T,
                        "Phi": rows(Phi), "Gamma": rows(Gamma)})
    return out


def random_dare(rng, n, m, cross):
    """A with spectral radius about 1.2 (some modes unstable), B, Q ⪰ 0 of rank n/2 + 1,
    R > 0, and N with Q − N R⁻¹ Nᵀ ⪰ 0 (the part that is not N's)."""
    A = rng.normal(size=(n, n))
    A *= 1.2 / max(abs(np.linalg.eigvals(A)))
    B = rng.normal(size=(n, m))
    C = rng.normal(size=(n // 2 + 1, n))
    Qt = C.T @ C
    F = rng.normal(size=(m, m))
    R = F @ F.T + m * np.eye(m)
    if not cross:
        return A, B, Qt, R, None
    N = rng.normal(size=(n, m))
    return A, B, Qt + N @ np.linalg.solve(R, N.T), R, N


def dare_cases(rng):
    cases = []
    for n, m in ((2, 1), (4, 2), (8, 3), (12, 2), (20, 4)):
        for cross in (False, True):
            A, B, Q, R, N = random_dare(rng, n, m, cross)
            cases.append((f"random n={n} m={m}" + (" with N" if cross else ""), A, B, Q, R, N))
    # Singular A: a pure delay chain (nilpotent), input at its end.
    n = 5
    A = np.diag(np.ones(n - 1), 1)
    B = np.zeros((n, 1))
    B[-1, 0] = 1.0
    cases.append(("delay chain n=5", A, B, np.eye(n), np.eye(1), None))
    # Singular A with unstable modes: eigenvalues 1.5, -1.2, 0.3, 0, 0.
    V = rng.normal(size=(5, 5))
    A = V @ np.diag([1.5, -1.2, 0.3, 0.0, 0.0]) @ np.linalg.inv(V)
    B = rng.normal(size=(5, 2))
    cases.append(("singular unstable n=5", A, B, np.eye(5), np.diag([1.0, 2.0]), None))
    # An unstable mode Q does not see (z = 2), and Q = 0 for an unstable A: doubling alone
    # does not find these stabilizing solutions.
    cases.append(("undetectable z=2", np.diag([2.0, 0.5]), np.array([[1.0], [1.0]]),
                  np.diag([0.0, 1.0]), np.eye(1), None))
    A, B, _, R, _ = random_dare(rng, 4, 2, False)
    cases.append(("Q=0 unstable n=4", A, B, np.zeros((4, 4)), R, None))
    # The aircraft sampled at 20 ms, Q = I, R = I, with and without a cross term.
    A_air, B_air = aircraft()
    Phi, Gamma, _, _, _ = signal.cont2discrete((A_air, B_air, np.eye(8), np.zeros((8, 2))), 0.02,
                                               method="zoh")
    cases.append(("aircraft T=0.02", Phi, Gamma, np.eye(8), np.eye(2), None))
    N = 0.1 * rng.normal(size=(8, 2))
    cases.append(("aircraft T=0.02 with N", Phi, Gamma, np.eye(8) + N @ N.T, np.eye(2), N))
    out = []
    for name, A, B, Q, R, N in cases:
        X = linalg.solve_discrete_are(A, B, Q, R, s=N)
        Nm = np.zeros(B.shape) if N is None else N
        K = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A + Nm.T)
        out.append({"name": name, "A": rows(A), "B": rows(B), "Q": rows(Q), "R": rows(R),
                    "N": [] if N is None else rows(N), "X": rows(X), "K": rows(K)})
    return out


def main():
    rng = np.random.default_rng(20261225)
    source = (f"scipy.linalg.expm, scipy.signal.cont2discrete (zoh), "
              f"scipy.linalg.solve_discrete_are of SciPy {scipy.__version__}, NumPy "
              f"{np.__version__} (tests/data/linalg_reference.py)")
    out = sys.stdout
    out.write("{\n\"source\": " + json.dumps(source))
    for key, cases in (("expm", expm_cases(rng)), ("c2d", c2d_cases(rng)),
                       ("dare", dare_cases(rng))):
        out.write(",\n\"" + key + "\": [\n" + ",\n".join(json.dumps(c) for c in cases) + "\n]")
    out.write("\n}\n")


if __name__ == "__main__":
    main()
