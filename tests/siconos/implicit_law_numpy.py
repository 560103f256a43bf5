#!/usr/bin/env python3
"""Plain-numpy re-implementation of Siconos 4.4's sliding-mode control laws.

Independent of Siconos: it only reads the case parameters from
siconos_reference.json (written by siconos_reference.py: the LinearSMCimproved
cases of the C++ test, x, u, s at its stored samples) or from the file of
``siconos_reference.py --study -o FILE`` (every case and sample, with the
ueq / us / up split), re-simulates every case with the per-sample equations
below, and compares what the file holds with what Siconos produced.

Notation (smc): plant xdot = A x + B u + b, sample period h, sliding variable
s = C x (Siconos: Csurface), m inputs, n states,

    Phi   = e^{A h}
    Gamma = int_0^h e^{A t} dt B          (exact ZOH input matrix)
    Gb    = int_0^h e^{A t} dt            (acts on the plant's constant b)
    P     = (C B)^{-1} C A                (continuous-time u_eq = -P x)

Laws at sample k (x = x_k, the measured state):

LinearSMC (CommonSMC::computeUeq + LinearSMC::actuate)
    ueq   = -(1-theta) P x - theta P xt,
            xt = (I + theta Gamma P)^{-1} (Phi - (1-theta) Gamma P) x
            (ueq = 0 when noUeq(true))
    relay w = M lam + q,  M = C Gamma + D,  q = C (Phi x + Gamma ueq)
          -w in N_[-alpha, alpha]^m (lam)    i.e. lam in -alpha Sgn(w)
          (scalar, M > 0: lam = clip(-q / M, -alpha, alpha))
    u     = ueq + lam                       (us = lam)
LinearSMCimproved
    ueq   = (C Gamma)^{-1} C (I - Phi) x    (noUeq and theta are ignored)
    relay as above; q = C (Phi x + Gamma ueq) = C x_k = s_k
    u     = ueq + lam + up                  (up: perturbation prediction)
ExplicitLinearSMC
    ueq   as LinearSMC, sigma = C x_k (current sample),
    us_i  = -alpha sign(sigma_i)  (sign(0) = 0), or with D:
            -alpha if sigma_i > D_ii, +alpha if sigma_i < -D_ii,
            else -sigma_i / D_ii   (note: not scaled by alpha)
    u     = ueq + us
ExplicitTwisting (sensor output y = sigma, 2 components)
    u = (copysign(1, -y_1), copysign(1, -y_2)),  plant input B u with
    B = [[0, 0], [g, g beta]]
Twisting / RegularTwisting (implicit, optional check against Siconos' refs)
    y = x_{k+1} = Phi x + Gamma lam,  0 in y + N_P(lam),
    P = {lam : |lam_1| <= 1, |lam_2 - (hc/2) lam_1| <= 1}   (hc = 0: box)

The plant is stepped like Siconos' ZeroOrderHoldOSI:
    x <- Phi_s x + Gb_s b + Gamma_s u   over h / h_sim sub-steps of h_sim.

Usage: implicit_law_numpy.py [--json FILE] [--siconos-refs DIR]
  DIR may hold Siconos' own test references (control/src/tests/ at tag 4.4.0):
  iSMC.ref, eSMC.ref, etw_ZOH.ref, itw2.ref, reg_itw.ref; missing ones are
  skipped.
Exit status 1 if any comparison exceeds its tolerance.
"""

import argparse
import itertools
import json
import math
import os
import sys

import numpy as np
from scipy.linalg import expm

HERE = os.path.dirname(os.path.abspath(__file__))


# --------------------------------------------------------------------------
# Discretisation and the relay problem
# --------------------------------------------------------------------------

def zoh(A, B, h):
    """Phi = e^{Ah}, Gamma = int_0^h e^{At} dt B (augmented exponential)."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n] = A * h
    M[:n, n:] = B * h
    E = expm(M)
    return E[:n, :n], E[:n, n:]


def relay_box(M, q, lb, ub, tol=1e-13):
    """Solve w = M z + q, -w in N_[lb,ub](z) (Siconos' Relay convention).

    Scalar case in closed form; otherwise enumeration of the 3^m active sets
    (fine for the small m used here)."""
    m = len(q)
    if m == 1:
        if M[0, 0] > 0:
            return np.array([min(max(-q[0] / M[0, 0], lb[0]), ub[0])])
        raise ValueError("relay: M <= 0")
    for st in itertools.product((-1, 0, 1), repeat=m):
        z = np.array([lb[i] if st[i] < 0 else ub[i] if st[i] > 0 else 0.0
                      for i in range(m)])
        free = [i for i in range(m) if st[i] == 0]
        if free:
            fix = [i for i in range(m) if st[i] != 0]
            rhs = -q[free] - (M[np.ix_(free, fix)] @ z[fix] if fix else 0.0)
            try:
                z[free] = np.linalg.solve(M[np.ix_(free, free)], rhs)
            except np.linalg.LinAlgError:
                continue
        w = M @ z + q
        scale = tol * (1 + np.abs(q).max())
        if all(lb[i] - scale <= z[i] <= ub[i] + scale for i in free) and \
           all((w[i] <= scale if st[i] > 0 else w[i] >= -scale)
               for i in range(m) if st[i] != 0):
            return z
    raise RuntimeError("relay: no solution found")


# --------------------------------------------------------------------------
# Controllers
# --------------------------------------------------------------------------

class LinearSMC:
    """Siconos LinearSMC (implicit / chattering-free SMC)."""

    def __init__(self, c, Phi, Gam):
        self.A, self.B, self.C = c["A"], c["B"], c["C"]
        self.Phi, self.Gam = Phi, Gam
        self.alpha, self.theta = c["alpha"], c["theta"]
        m = self.B.shape[1]
        self.D = np.zeros((m, m)) if c["D"] is None else np.array(c["D"])
        self.hasD = c["D"] is not None
        self.noUeq = c["noUeq"]
        self.P = np.linalg.solve(self.C @ self.B, self.C @ self.A)
        self.m = m

    def ueq(self, x):
        if self.noUeq:
            return np.zeros(self.m)
        th, P, G, Phi = self.theta, self.P, self.Gam, self.Phi
        n = len(x)
        xt = np.linalg.solve(np.eye(n) + th * G @ P,
                             Phi @ x + (th - 1.0) * (G @ (P @ x)))
        return (th - 1.0) * (P @ x) - th * (P @ xt)

    def relay(self, x, ueq):
        M = self.C @ self.Gam + self.D
        q = self.C @ (self.Phi @ x + self.Gam @ ueq)
        a = self.alpha * np.ones(self.m)
        return relay_box(M, q, -a, a)

    def step(self, x):
        ueq = self.ueq(x)
        us = self.relay(x, ueq)
        return dict(u=ueq + us, ueq=ueq, us=us)


class LinearSMCimproved(LinearSMC):
    """Siconos LinearSMCimproved: exact discrete ueq + optional prediction."""

    def __init__(self, c, Phi, Gam):
        super().__init__(c, Phi, Gam)
        self.CG = self.C @ self.Gam
        pr = c["prediction"]
        self.pred_on = pr is not None
        if self.pred_on:
            self.cap = int(pr["order"]) + 1
            ub = pr.get("ub")
            self.ub = float("nan") if ub is None else float(ub)
        self.meas, self.predc = [], []     # index 0 = newest (boost push_front)
        self.sliding = False
        self.up = np.zeros(self.m)

    def ueq(self, x):
        return np.linalg.solve(self.CG, self.C @ (x - self.Phi @ x))

    def predict(self, x, us):
        if np.abs(us).max() < self.alpha:
            if self.sliding:
                if len(self.meas) == self.cap:
                    if len(self.meas) > 1:          # rotate(end()-1)
                        self.meas.insert(0, self.meas.pop())
                        self.predc.insert(0, self.predc.pop())
                else:
                    self.meas.insert(0, np.zeros(self.m))
                    self.predc.insert(0, np.zeros(self.m))
                L = len(self.meas)
                # C p_k = s_k + (C p~ predicted at the previous sample)
                self.meas[0] = self.C @ x + self.predc[min(1, L - 1)]
                mp = self.meas
                if L == 1:
                    pc = mp[0].copy()
                elif L == 2:
                    pc = 2 * mp[0] - mp[1]
                elif L == 3:
                    pc = 3 * mp[0] - 3 * mp[1] + mp[2]
                else:
                    raise ValueError("prediction order > 2")
                up = np.linalg.solve(self.CG, -pc)
                nrm = np.linalg.norm(up)
                if nrm > self.ub:                    # False when ub is NaN
                    up *= self.ub / nrm
                    pc *= self.ub / nrm
                self.predc[0] = pc
                self.up = up
            else:
                self.sliding = True
        elif self.sliding:
            self.sliding = False
            self.up = np.zeros(self.m)

    def step(self, x):
        ueq = self.ueq(x)
        us = self.relay(x, ueq)
        u = ueq + us
        if self.pred_on:
            self.predict(x, us)
            u = u + self.up
        return dict(u=u, ueq=ueq, us=us, up=self.up.copy())


class ExplicitLinearSMC(LinearSMC):
    """Siconos ExplicitLinearSMC: sign of the current sliding variable."""

    def step(self, x):
        ueq = self.ueq(x)
        sig = self.C @ x
        us = np.zeros(self.m)
        for i in range(self.m):
            if self.hasD:
                Dii = self.D[i, i]
                if sig[i] > Dii:
                    us[i] = -self.alpha
                elif sig[i] < -Dii:
                    us[i] = self.alpha
                else:
                    us[i] = -sig[i] / Dii if Dii != 0 else 0.0
            else:
                us[i] = -self.alpha if sig[i] > 0 else (
                    self.alpha if sig[i] < 0 else 0.0)
        return dict(u=ueq + us, ueq=ueq, us=us)


class ExplicitTwisting:
    def __init__(self, c, Phi, Gam):
        self.C = c["C"]

    def step(self, x):
        y = x            # LinearSensor with C_sensor = I: sigma = x
        return dict(u=np.array([math.copysign(1.0, -y[0]),
                                math.copysign(1.0, -y[1])]))


def implicit_twisting(x, Phi, Gam, hc):
    """Siconos Twisting (hc = h) / RegularTwisting (hc = 0) at one sample.

    Returns every solution lam of 0 in Phi x + Gam lam + N_P(lam).
    With mu = T lam, T = [[1, 0], [-hc/2, 1]], P is the box |mu| <= 1 and
    the law reads mu in -Sgn(T^{-T} x_{k+1}) componentwise:
        mu_1 in -Sgn(x1_{k+1} + (hc/2) x2_{k+1}),  mu_2 in -Sgn(x2_{k+1})."""
    T = np.array([[1.0, 0.0], [-hc / 2.0, 1.0]])
    Ti = np.linalg.inv(T)
    a = Ti.T @ (Phi @ x)
    Mmu = Ti.T @ Gam @ Ti                    # w = a + Mmu mu, mu in -Sgn(w)
    sols = []
    for st in itertools.product((-1, 0, 1), repeat=2):
        mu = np.array(st, dtype=float)
        free = [i for i in range(2) if st[i] == 0]
        fix = [i for i in range(2) if st[i] != 0]
        if free:
            rhs = -a[free] - (Mmu[np.ix_(free, fix)] @ mu[fix] if fix else 0.0)
            mu[free] = np.linalg.lstsq(Mmu[np.ix_(free, free)], rhs,
                                       rcond=None)[0]
        w = a + Mmu @ mu
        sc = 1e-9 * (1 + np.abs(a).max())
        if all(abs(mu[i]) <= 1 + 1e-12 and abs(w[i]) <= sc for i in free) \
                and all(-st[i] * w[i] >= -1e-12 for i in fix):
            sols.append(Ti @ mu)
    return sols


CONTROLLERS = dict(LinearSMC=LinearSMC, LinearSMCimproved=LinearSMCimproved,
                   ExplicitLinearSMC=ExplicitLinearSMC,
                   ExplicitTwisting=ExplicitTwisting)


# --------------------------------------------------------------------------
# Closed loop
# --------------------------------------------------------------------------

def defaults(c):
    """The case with the study's defaults for what a reference case omits."""
    c = dict(c)
    c.setdefault("theta", 0.5)
    c.setdefault("D", None)
    c.setdefault("noUeq", False)
    c.setdefault("prediction", None)
    c.setdefault("d", None)
    if c.get("h_sim") is None:
        c["h_sim"] = c["h"]
    return c


def stored(c):
    """(number of control samples N, the stored sample indices): every sample
    in a --study file, the decimated ones in the test reference."""
    n = c["samples"] if "samples" in c else len(c["x"])
    return n, c["k"] if "k" in c else list(range(n))


def simulate(c, x_feed=None):
    """Closed loop from x0; or, with x_feed (Siconos' own x_k at the stored
    samples), the one-step law alone: u_k = law(x_feed[k]) with the
    controller's internal memory (LinearSMCimproved prediction) evolving as in
    Siconos.  In a decimated reference the loop runs on its own between stored
    samples and is put back on Siconos' x_k at each of them.  Returns the
    signals at the stored samples."""
    c = defaults(c)
    A = np.array(c["A"], float)
    B = np.array(c["B"], float)
    C = np.array(c["C"], float)
    cc = dict(c, A=A, B=B, C=C)
    h, h_sim = c["h"], c["h_sim"]
    r = int(round(h / h_sim))
    Phi, Gam = zoh(A, B, h)                   # controller's model (step h)
    Phis, Gams = zoh(A, B, h_sim)             # plant integrator (step h_sim)
    n = A.shape[0]
    _, Gbs = zoh(A, np.eye(n), h_sim)
    b = B @ np.array(c["d"], float) if c["d"] is not None else np.zeros(n)
    ctrl = CONTROLLERS[c["controller"]](cc, Phi, Gam)
    x = np.array(c["x0"], float)
    out = {k: [] for k in ("x", "u", "s", "ueq", "us", "up")}
    n, ks = stored(c)
    row = {k: i for i, k in enumerate(ks)}
    for k in range(n):
        if x_feed is not None and k in row:
            x = np.array(x_feed[row[k]], float)
        st = ctrl.step(x)
        if k not in row:
            for _ in range(r):
                x = Phis @ x + Gbs @ b + Gams @ st["u"]
            continue
        out["x"].append(x.copy())
        out["s"].append(C @ x)
        for key in ("u", "ueq", "us", "up"):
            if key in st:
                out[key].append(st[key])
        for _ in range(r):
            x = Phis @ x + Gbs @ b + Gams @ st["u"]
    return {k: np.array(v) for k, v in out.items() if v}


def compare(c, res):
    errs = {}
    for key in ("x", "u", "s", "ueq", "us", "up"):
        if key in res and key in c:
            ref = np.array(c[key], float)
            errs[key] = (np.abs(res[key] - ref).max(),
                         max(1.0, np.abs(ref).max()))
    return errs


def check_refs(d):
    """Optional: Siconos' own test references (control/src/tests/*.ref)."""
    A = np.array([[0.0, 1.0], [19.0, -2.0]])
    x0 = np.array([-15.0, 20.0])
    h = 0.05
    ok = True

    def load(name):
        p = os.path.join(d, name)
        return np.loadtxt(p, skiprows=1) if os.path.exists(p) else None

    # LinearSMC / ExplicitLinearSMC: SMCTest.cpp
    for name, cls in (("iSMC.ref", LinearSMC), ("eSMC.ref", ExplicitLinearSMC)):
        ref = load(name)
        if ref is None:
            continue
        c = dict(A=A, B=np.array([[0.0], [1.0]]), C=np.array([[1.0, 1.0]]),
                 alpha=1.0, theta=0.5, D=None, noUeq=False, prediction=None)
        Phi, Gam = zoh(A, c["B"], h)
        ctrl = cls(c, Phi, Gam)
        x = x0.copy()
        ex = eu = 0.0
        for k in range(len(ref)):
            u = ctrl.step(x)["u"]
            ex = max(ex, np.abs(x - ref[k, 1:3]).max())
            eu = max(eu, abs(u[0] - ref[k, 3]))
            x = Phi @ x + Gam @ u
        good = ex < 1e-9 and eu < 1e-9
        ok &= good
        print("  %-12s N=%d max|dx|=%.2e max|du|=%.2e %s"
              % (name, len(ref), ex, eu, "ok" if good else "FAIL"))

    # Twisting / RegularTwisting: TwistingTest.cpp, gain 300, beta 0.2
    g, beta = 300.0, 0.2
    Bu = np.array([[0.0, 0.0], [g, g * beta]])
    Phi, Gam = zoh(A, Bu, h)
    for name, hc in (("itw2.ref", h), ("reg_itw.ref", 0.0)):
        ref = load(name)
        if ref is None:
            continue
        x = x0.copy()
        ex = eu = spread = 0.0
        for k in range(len(ref)):
            sols = implicit_twisting(x, Phi, Gam, hc)
            v = [s[0] + beta * s[1] for s in sols]   # only this is unique
            spread = max(spread, max(v) - min(v))
            vr = ref[k, 3] + beta * ref[k, 4]
            i = int(np.argmin([abs(a - vr) for a in v]))
            ex = max(ex, np.abs(x - ref[k, 1:3]).max())
            eu = max(eu, abs(v[i] - vr))
            x = Phi @ x + Gam @ sols[i]
        good = ex < 1e-7 and eu < 1e-8
        ok &= good
        print("  %-12s N=%d max|dx|=%.2e max|d(l1+beta l2)|=%.2e "
              "solution spread=%.1e %s"
              % (name, len(ref), ex, eu, spread, "ok" if good else "FAIL"))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", default=os.path.join(HERE,
                                                   "siconos_reference.json"))
    ap.add_argument("--siconos-refs", default=None)
    ap.add_argument("--rtol", type=float, default=1e-10,
                    help="pass if max|err| <= rtol * max(1, max|ref|)")
    args = ap.parse_args()

    doc = json.load(open(args.json))
    ok = True
    keys = ("x", "u", "s", "ueq", "us", "up")

    def row(name, errs, bad):
        print("%-44s " % name + " ".join(
            "%10.2e" % errs[k][0] if k in errs else "%10s" % "-"
            for k in keys) + ("  FAIL " + ",".join(bad) if bad else ""))

    # 1) the law alone: numpy law applied to Siconos' own x_k, every sample.
    #    This is the strict check of the equations (rtol on every signal).
    print("1) one-step law, u_k = law(x_k of Siconos): max abs error")
    print("%-44s " % "case" + " ".join("%10s" % k for k in keys))
    for c in doc["cases"]:
        errs = compare(c, simulate(c, x_feed=c["x"]))
        errs.pop("x"), errs.pop("s")
        bad = [k for k, (e, sc) in errs.items() if e > args.rtol * sc]
        ok &= not bad
        row(c["name"], errs, bad)

    # 2) closed loop from x0 with exact (expm) ZOH matrices.  x and s must
    #    agree to rtol; u is compared with a tolerance widened by the gain
    #    |(C Gamma)^{-1}| |C| through which a state difference dx enters
    #    lam (= 1/h-ish: at the reaching sample lam = -(C Gamma)^{-1} q
    #    with q ~ s_k, so Siconos' LSODAR-vs-expm dx ~ 1e-12 becomes
    #    du ~ 1e-9 at h = 1e-3).
    print("2) closed loop from x0: max abs error")
    print("%-44s " % "case" + " ".join("%10s" % k for k in keys))
    for c in doc["cases"]:
        res = simulate(c)
        errs = compare(c, res)
        A = np.array(c["A"], float)
        B = np.array(c["B"], float)
        C = np.array(c["C"], float)
        _, Gam = zoh(A, B, c["h"])
        CG = C @ Gam
        gain = 1.0
        if CG.shape[0] == CG.shape[1] and c["controller"] != "ExplicitTwisting":
            gain = max(1.0, np.linalg.norm(np.linalg.inv(CG), 2)
                       * np.linalg.norm(C, 2))
        bad = []
        for k, (e, sc) in errs.items():
            tol = args.rtol * sc * (1.0 if k in ("x", "s") else gain)
            if e > tol:
                bad.append(k)
        ok &= not bad
        row(c["name"], errs, bad)
    if args.siconos_refs:
        print("Siconos' own reference files in", args.siconos_refs)
        ok &= check_refs(args.siconos_refs)
    print("ALL AGREE" if ok else "MISMATCH")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
