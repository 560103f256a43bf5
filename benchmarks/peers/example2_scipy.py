"""Paper example 2 in SciPy/NumPy, timed: the LQR-surface design chain and the 15-s closed-loop
RK4 run at 1 ms. Called by benchmarks/compare_peers.sh:
    python3 example2_scipy.py [REFERENCE_TRAJECTORY_CSV]
Prints "version", "design_s", "simulate_s" (median seconds) and "max_abs_dx", "max_abs_du", the
largest state and input differences from smc's trajectory.csv of the same run.
"""
import math
import statistics
import sys
import time

import numpy as np
import scipy.linalg as sla


def aircraft():
    a_lo = np.array([[-0.0149, -41.8, 0, -32.17, 0], [-0.0001, -0.523, 0.9985, -0.0018, 0],
                     [0, -3.79, -0.422, 0, 0], [0, 0, 1, 0, 0], [0, -568.1, 0, 568.1, 0]])
    b_lo = np.array([[0, 13.71], [-0.045, 0], [-4.712, -0.0019], [0, 0], [0, 0]])
    a_act = np.array([[-20.0, 0, 0], [0, 0, 1], [0, -20, -21]])
    b_act = np.array([[20.0, 0], [0, 0], [0, 10]])
    c_act = np.array([[1.0, 0, 0], [0, 1, 0]])
    A = np.block([[a_lo, b_lo @ c_act], [np.zeros((3, 5)), a_act]])
    B = np.vstack([np.zeros((5, 2)), b_act])
    return A, B, math.radians(-25.0), math.radians(15.0)


def design(A, B):
    """The chain of smc::design_controller: regular form, LQR surface (Eqs. 10'-14), unit-vector
    law (L, P1, M, N), G_unit, closed-loop poles, command-generator feedforward for h."""
    n, m = B.shape
    r = n - m
    Qb, Rb = sla.qr(B)
    T = np.vstack([Qb[:, m:].T, Qb[:, :m].T])
    B2 = Rb[:m, :]
    TA = T @ A @ T.T
    A11, A12, A21, A22 = TA[:r, :r], TA[:r, r:], TA[r:, :r], TA[r:, r:]
    Qt = T @ np.eye(n) @ T.T
    Q11, Q12, Q21, Q22 = Qt[:r, :r], Qt[:r, r:], Qt[r:, :r], Qt[r:, r:]
    Q22 = 0.5 * (Q22 + Q22.T)
    W = sla.solve(Q22, Q21, assume_a="pos")
    Qs = Q11 - Q12 @ W
    Qs = 0.5 * (Qs + Qs.T)
    P = sla.solve_continuous_are(A11 - A12 @ W, A12, Qs, Q22)
    K = sla.solve(Q22, Q21 + A12.T @ P, assume_a="pos")
    Lam1 = A11 - A12 @ K
    sliding_poles = np.linalg.eigvals(Lam1)
    G = np.hstack([K, np.eye(m)]) @ T
    Lam3s = -3.0 * np.eye(m)
    Lam2 = K @ Lam1 + A21 - A22 @ K
    Lam3 = K @ A12 + A22
    Theta = sla.solve(B2, np.hstack([Lam2, Lam3 - Lam3s]))
    T2T = T.copy()
    T2T[r:, :] += K @ T[:r, :]
    L = -Theta @ T2T
    P1 = sla.solve_continuous_lyapunov(Lam3s.T, -np.eye(m))
    M = P1 @ T2T[r:, :]
    N = -sla.solve(B2, M)
    G_unit = sla.solve(G @ B, G)
    poles = np.linalg.eigvals(A + B @ L)
    H = np.zeros((1, n))
    H[0, 4] = 1.0
    S = np.block([[A, B], [H, np.zeros((1, m))]])
    target = np.zeros((n + 1, 1))
    target[n, 0] = 1.0
    z = sla.lstsq(S, target)[0]  # minimum norm (underdetermined)
    F = z[n:] - L @ z[:n]
    return {"L": L, "M": M, "N": N, "P1": P1, "G": G, "G_unit": G_unit, "F": F[:, 0],
            "poles": poles, "sliding_poles": sliding_poles}


def simulate(A, B, lo, hi, d):
    """RK4 at dt with the input held, u = L x + F r + rho N x / (|M x| + delta), logged."""
    dt, steps, rho, delta = 1e-3, 15000, 10.0, 0.5
    c = np.concatenate([A[:5, 5], np.zeros(3)])  # the clamp acts on the airframe's column
    L, F, M, N = d["L"], d["F"], d["M"], d["N"]
    x = np.zeros(8)
    u = np.zeros(2)
    log = np.zeros((steps + 1, 11))
    norm = np.linalg.norm

    def f(y):
        e = y[5]
        return A @ y + B @ u + c * (min(max(e, lo), hi) - e)

    for k in range(steps + 1):
        t = k * dt
        if k < steps:
            ref = 50.0 * min(max(t, 0.0), 4.0)
            u = L @ x + F * ref + (rho / (norm(M @ x) + delta)) * (N @ x)
        log[k, 0] = t
        log[k, 1:9] = x
        log[k, 9:11] = u
        if k == steps:
            break
        k1 = f(x)
        k2 = f(x + (0.5 * dt) * k1)
        k3 = f(x + (0.5 * dt) * k2)
        k4 = f(x + dt * k3)
        x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return log


def main():
    import scipy
    print(f"version SciPy {scipy.__version__}, NumPy {np.__version__}, "
          f"Python {sys.version.split()[0]}")
    A, B, lo, hi = aircraft()
    d = design(A, B)
    # Design: rounds of about 0.2 s, median per design.
    reps = 50
    start = time.perf_counter()
    for _ in range(reps):
        d = design(A, B)
    reps = max(1, round(0.2 / ((time.perf_counter() - start) / reps)))
    times = []
    for _ in range(7):
        start = time.perf_counter()
        for _ in range(reps):
            d = design(A, B)
        times.append((time.perf_counter() - start) / reps)
    print(f"design_s {statistics.median(times):.9g}")
    log = simulate(A, B, lo, hi, d)
    times = []
    for _ in range(5):
        start = time.perf_counter()
        log = simulate(A, B, lo, hi, d)
        times.append(time.perf_counter() - start)
    print(f"simulate_s {statistics.median(times):.9g}")
    if len(sys.argv) > 1:
        ref = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
        print(f"max_abs_dx {np.abs(ref[:, 1:9] - log[:, 1:9]).max():.3g}")
        print(f"max_abs_du {np.abs(ref[:-1, 9:11] - log[:-1, 9:11]).max():.3g}")


if __name__ == "__main__":
    main()
