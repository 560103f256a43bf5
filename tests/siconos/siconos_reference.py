#!/usr/bin/python3
"""Reference trajectories of Siconos 4.4's sliding-mode controllers.

Runs Siconos' own control toolbox (Debian package ``python3-siconos``,
4.4.0+dfsg-2, run it with ``/usr/bin/python3``) on small LTI cases.

By default it writes ``siconos_reference.json`` next to this file: the
reference of the C++ test tests/framework/sim/siconos_match_test.cc, i.e. only
the LinearSMCimproved cases (Siconos' implicit law with the exact discrete
equivalent control, which is smc's implicit constant_rate law on the sampled
model with k = alpha (C Gamma) / h; see README.md) and only what that test
reads.  Per case: the parameters (A, B, C, x0, h, alpha, d, prediction), the
number of control samples N of the run, k_reach (the first sample at which
Siconos' relay multiplier is strictly inside the bound, ||lambda||_inf < alpha)
and, at the stored samples k (ascending), the rows

    x[k], u[k], s[k] = C x[k]

Long runs are decimated: every sample of the first 10, of the reaching window
[k_reach - 5, k_reach + 10] and of multiples of the case's stride, and the last
one.  Numbers are written by Python's float repr (shortest round-trip, <= 17
significant digits), so they are Siconos' doubles exactly.

With ``--study`` it writes instead, to ``-o``, every case of the original study
(LinearSMC, LinearSMCimproved, ExplicitLinearSMC, ExplicitTwisting, options)
with every sample and the controller's split u = ueq + us (+ up); README.md's
findings are about that set.  implicit_law_numpy.py reads either file.

The output depends on nothing but Siconos and NumPy: no clock, no randomness;
two runs write the same bytes (check_reference.py checks the committed file).

Conventions (the same as Siconos' own test control/src/tests/SMCTest.cpp and
the tutorials examples/control/SMC/SMCExampleImplicit.*):

* plant      xdot = A x + B u + b,  b = B d for a constant matched disturbance d
             (b is the plant's own FirstOrderLinearTIDS b vector; the
             controller copies the plant but resets its b to 0, so it does
             NOT know the disturbance);
* sensor     LinearSensor with C_sensor = I, so the controller sees x[k];
* simulation ControlZOHSimulation(t0, T, h_sim) (plant integrated with the
             ZeroOrderHoldOSI, u held constant between control samples);
             sensor and actuator both sampled at h (h_sim divides h);
* row k of the output is (t_k = k h, x(t_k), u_k) where u_k is computed from
  x(t_k) and applied on [t_k, t_k + h).  This is exactly the layout of
  ControlZOHSimulation::data(), which the loop below reproduces while also
  reading the controller's ueq/us/up at each sample.

Only the first row of C is a sliding variable per input (C is m x n with
m = number of inputs; Siconos calls it Csurface).

Usage:  /usr/bin/python3 siconos_reference.py [-o out.json] [--study]
"""

import argparse
import json
import math
import os
import sys

import numpy as np

import siconos.kernel as K
from siconos.control.simulation import ControlZOHSimulation
from siconos.control.sensor import LinearSensor
from siconos.control.controller import (LinearSMC, LinearSMCimproved,
                                        ExplicitLinearSMC, ExplicitTwisting)

HERE = os.path.dirname(os.path.abspath(__file__))

# --------------------------------------------------------------------------
# Cases
# --------------------------------------------------------------------------

# Siconos' own LinearSMC / ExplicitLinearSMC unit test (SMCTest.cpp):
# unstable 2-state plant, s = x1 + x2, default alpha = 1, theta = 0.5.
SMCTEST = dict(
    A=[[0.0, 1.0], [19.0, -2.0]],
    B=[[0.0], [1.0]],
    C=[[1.0, 1.0]],
    x0=[-15.0, 20.0],
    h=0.05, h_sim=0.05, T=100.0, alpha=1.0, theta=0.5,
    source="siconos control/src/tests/SMCTest.cpp (refs iSMC.ref / eSMC.ref)",
)

# A case set up to the same conventions: SISO 3-state plant, s = C x with
# C B = 1, surface polynomial (p + 2)^2, s0 = 2.5, alpha = 5 (continuous-time
# reaching time s0 / alpha = 0.5 s), run 3 s.
PLANT3 = dict(
    A=[[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-2.0, -3.0, -1.0]],
    B=[[0.0], [0.0], [1.0]],
    C=[[4.0, 4.0, 1.0]],
    x0=[1.0, -0.5, 0.5],
    T=3.0, alpha=5.0, theta=0.5,
    source="smc: 3-state case set up to SMCTest conventions",
)
D_MATCHED = 1.5  # constant matched disturbance (|d| < alpha)


def case(name, controller, base, **kw):
    c = dict(base)
    c.update(name=name, controller=controller)
    c.setdefault("h_sim", None)
    c.update(kw)
    if c["h_sim"] is None:
        c["h_sim"] = c["h"]
    c.setdefault("d", None)            # matched disturbance value (per input)
    c.setdefault("D", None)            # setSaturationMatrix
    c.setdefault("noUeq", False)       # noUeq(True)
    c.setdefault("prediction", None)   # LinearSMCimproved: {"order", "ub"}
    return c


# Every case of the study (--study).
STUDY_CASES = [
    # --- Siconos' own test -------------------------------------------------
    case("SMCTest_LinearSMC", "LinearSMC", SMCTEST),
    case("SMCTest_ExplicitLinearSMC", "ExplicitLinearSMC", SMCTEST),
    # --- 3-state case, h = 0.01 ---------------------------------------------
    case("P3_LinearSMC_h0.01", "LinearSMC", PLANT3, h=0.01),
    case("P3_LinearSMCimproved_h0.01", "LinearSMCimproved", PLANT3, h=0.01),
    case("P3_ExplicitLinearSMC_h0.01", "ExplicitLinearSMC", PLANT3, h=0.01),
    # same with a constant matched disturbance b = B d
    case("P3_LinearSMC_h0.01_dist", "LinearSMC", PLANT3, h=0.01, d=[D_MATCHED]),
    case("P3_LinearSMCimproved_h0.01_dist", "LinearSMCimproved", PLANT3,
         h=0.01, d=[D_MATCHED]),
    case("P3_LinearSMCimproved_h0.01_dist_pred0", "LinearSMCimproved", PLANT3,
         h=0.01, d=[D_MATCHED], prediction=dict(order=0, ub=100.0)),
    case("P3_LinearSMCimproved_h0.01_dist_pred1", "LinearSMCimproved", PLANT3,
         h=0.01, d=[D_MATCHED], prediction=dict(order=1, ub=100.0)),
    case("P3_LinearSMCimproved_h0.01_dist_pred2_ub1", "LinearSMCimproved",
         PLANT3, h=0.01, d=[D_MATCHED], prediction=dict(order=2, ub=1.0)),
    case("P3_ExplicitLinearSMC_h0.01_dist", "ExplicitLinearSMC", PLANT3,
         h=0.01, d=[D_MATCHED]),
    # the plant integrated 10x finer than the controller samples: identical
    # to h_sim = h up to rounding (Siconos' ZOH OSI is exact for LTI plants)
    case("P3_LinearSMC_h0.01_dist_hsim0.001", "LinearSMC", PLANT3, h=0.01,
         h_sim=0.001, d=[D_MATCHED]),
    # options
    case("P3_LinearSMC_h0.01_theta1", "LinearSMC", PLANT3, h=0.01, theta=1.0),
    case("P3_LinearSMC_h0.01_noUeq", "LinearSMC", PLANT3, h=0.01, noUeq=True,
         alpha=50.0),
    case("P3_LinearSMC_h0.01_D0.05", "LinearSMC", PLANT3, h=0.01, D=[[0.05]]),
    case("P3_ExplicitLinearSMC_h0.01_D0.05", "ExplicitLinearSMC", PLANT3,
         h=0.01, D=[[0.05]]),
    # --- 3-state case, h = 0.001 --------------------------------------------
    case("P3_LinearSMC_h0.001", "LinearSMC", PLANT3, h=0.001),
    case("P3_LinearSMCimproved_h0.001_dist_pred0", "LinearSMCimproved",
         PLANT3, h=0.001, d=[D_MATCHED], prediction=dict(order=0, ub=100.0)),
    case("P3_ExplicitLinearSMC_h0.001", "ExplicitLinearSMC", PLANT3, h=0.001),
    # --- explicit twisting (Siconos' TwistingTest.cpp set-up, T shortened:
    # the open loop is unstable (eigenvalue 3.47) and the explicit law does
    # not stabilise it at h = 0.05, so rounding differences double every
    # 4 samples).
    # The implicit Twisting / RegularTwisting need lp_solve, which the Debian
    # build lacks ("You need to compile the lp_solve support"): they cannot
    # be run here; implicit_law_numpy.py checks them against Siconos' own
    # itw2.ref / reg_itw.ref instead.
    dict(name="TwistingTest_ExplicitTwisting", controller="ExplicitTwisting",
         A=[[0.0, 1.0], [19.0, -2.0]], B=[[0.0, 0.0], [300.0, 60.0]],
         C=[[1.0, 0.0], [0.0, 1.0]], x0=[-15.0, 20.0], h=0.05, h_sim=0.05,
         T=2.0, alpha=None, theta=None, gain=300.0, beta=0.2, d=None, D=None,
         noUeq=False, prediction=None,
         source="siconos control/src/tests/TwistingTest.cpp (ref etw_ZOH.ref)"),
]


# The reference of siconos_match_test.cc (the default output): LinearSMCimproved
# only, the law smc's implicit constant_rate law reproduces, each with the
# stride of its decimation (1: every sample is stored).
#
# Siconos' own SMCTest.cpp flies LinearSMC, whose ueq is the theta-method
# approximation of the continuous equivalent control: its relay places
# soft_threshold(C (Phi x + Gamma ueq), alpha C Gamma), not smc's
# soft_threshold(s_k, T k), so the two differ in the reaching phase and that
# case is not a reference of smc.  SMCTest's set-up (plant, x0, s, alpha, h,
# 100 s) is flown here by LinearSMCimproved instead.  The order 2 prediction
# with ub = 1 < |d| (study case ..._pred2_ub1) caps up at 1, which smc does not
# do, and is left out.
REFERENCE_CASES = [
    (case("SMCTest_LinearSMCimproved", "LinearSMCimproved", SMCTEST,
          source="siconos control/src/tests/SMCTest.cpp set-up (plant, x0, "
                 "Csurface, alpha, h, T), flown by LinearSMCimproved"), 20),
    (case("P3_LinearSMCimproved_h0.01", "LinearSMCimproved", PLANT3, h=0.01),
     1),
    (case("P3_LinearSMCimproved_h0.001", "LinearSMCimproved", PLANT3,
          h=0.001), 25),
    (case("P3_LinearSMCimproved_h0.01_dist", "LinearSMCimproved", PLANT3,
          h=0.01, d=[D_MATCHED]), 1),
    (case("P3_LinearSMCimproved_h0.01_dist_pred0", "LinearSMCimproved", PLANT3,
          h=0.01, d=[D_MATCHED], prediction=dict(order=0, ub=100.0)), 1),
    (case("P3_LinearSMCimproved_h0.01_dist_pred1", "LinearSMCimproved", PLANT3,
          h=0.01, d=[D_MATCHED], prediction=dict(order=1, ub=100.0)), 1),
    (case("P3_LinearSMCimproved_h0.001_dist_pred0", "LinearSMCimproved",
          PLANT3, h=0.001, d=[D_MATCHED], prediction=dict(order=0, ub=100.0)),
     25),
]

# What a reference case keeps of its parameters (the C++ test reads these).
REFERENCE_KEYS = ("name", "controller", "source", "A", "B", "C", "x0", "h",
                  "alpha", "d", "prediction")


# --------------------------------------------------------------------------
# Running one case with Siconos
# --------------------------------------------------------------------------

def vec(v):
    """SiconosVector / numpy -> list of floats."""
    if hasattr(v, "getValue") and hasattr(v, "size"):      # SiconosVector
        return [float(v.getValue(i)) for i in range(v.size())]
    return [float(a) for a in np.asarray(v).ravel()]


def run_case(c):
    A = np.array(c["A"], dtype=float)
    B = np.array(c["B"], dtype=float)
    C = np.array(c["C"], dtype=float)
    x0 = np.array(c["x0"], dtype=float)
    n = A.shape[0]
    h, h_sim, T = c["h"], c["h_sim"], c["T"]

    # The disturbance b = B d is put into the plant AFTER sim.initialize():
    # Siconos 4.4's MatrixIntegrator computes Ad = e^{Ah} by integrating a
    # copy of the DS *including its b*, so a plant created with b != 0 gets
    # Ad = e^{Ah} + (int_0^h e^{At} dt b) 1^T (wrong; see the report).  With
    # b = 0 at initialize() all ZOH matrices are right, and the ZOH OSI then
    # adds int_0^h e^{At} dt b to every step as it should.
    if c["d"] is not None:
        ds = K.FirstOrderLinearTIDS(x0, A, np.zeros(n))
    else:
        ds = K.FirstOrderLinearTIDS(x0, A)

    sim = ControlZOHSimulation(0.0, T, h_sim)
    sim.setSaveOnlyMainSimulation(True)
    sim.addDynamicalSystem(ds)
    sens = LinearSensor(ds, np.eye(n))
    sim.addSensor(sens, h)

    ctrl = c["controller"]
    if ctrl == "ExplicitTwisting":
        act = ExplicitTwisting(sens, c["gain"], c["beta"])
    else:
        cls = dict(LinearSMC=LinearSMC, LinearSMCimproved=LinearSMCimproved,
                   ExplicitLinearSMC=ExplicitLinearSMC)[ctrl]
        act = cls(sens, B)
        act.setAlpha(c["alpha"])
        act.setTheta(c["theta"])
        if c["D"] is not None:
            act.setSaturationMatrix(np.array(c["D"], dtype=float))
        if c["noUeq"]:
            act.noUeq(True)
    act.setCsurface(C)
    sim.addActuator(act, h)
    sim.initialize()
    if c["d"] is not None:
        # the plant's TimeStepping is otherwise initialised lazily at the
        # first step, i.e. after setb(): initialise it now, then set b.
        sim.simulation().initialize()
        ds.setb(B @ np.array(c["d"], dtype=float))   # matched: b = B d
    if c["prediction"] is not None:
        # both must come after initialize(): initialize() (re)creates the
        # prediction buffers with capacity 0.
        act.setPerturbationPrediction(float(c["prediction"]["ub"]))
        act.setPredictionOrder(int(c["prediction"]["order"]))

    ts = sim.simulation()
    em = ts.eventsManager()
    rows = []

    def store():
        t = ts.startingTime()
        r = dict(t=t, x=vec(ds.x()), u=vec(act.u()))
        if ctrl != "ExplicitTwisting":
            r["ueq"] = vec(act.ueq())
            r["us"] = vec(act.us())
            r["up"] = vec(act.up()) if ctrl == "LinearSMCimproved" else None
        rows.append(r)

    # same loop as ControlZOHSimulation::run(), storing on TD events
    while ts.hasNextEvent():
        if em.nextEvent().getType() == K.TD_EVENT:
            ts.computeOneStep()
        ts.nextStep()
        if ts.hasNextEvent() and em.nextEvent().getType() == K.TD_EVENT:
            store()
    store()

    # keep the control samples only (one row per h)
    ratio = int(round(h / h_sim))
    rows = rows[::ratio]
    out = {k: c[k] for k in c}
    out["t"] = [r["t"] for r in rows]
    out["x"] = [r["x"] for r in rows]
    out["u"] = [r["u"] for r in rows]
    out["s"] = [vec(C @ np.array(r["x"])) for r in rows]
    if ctrl != "ExplicitTwisting":
        out["ueq"] = [r["ueq"] for r in rows]
        out["us"] = [r["us"] for r in rows]
        if ctrl == "LinearSMCimproved":
            out["up"] = [r["up"] for r in rows]
    return out


def summary(out):
    """What the trajectory does: reaching, exact sliding, switching.

    k_r    first sample from which us (the relay multiplier) stays strictly
           inside (-alpha, alpha)  (None: never; explicit laws always switch)
    k_0    first sample from which |s_k| <= 1e-12 for good
    then   max |s_k| for k > k_r, max |us_{k+1} - us_k| for k > k_r, and
           the tail (last 10% of the run): max |s|, max |us| (explicit
           laws: sign changes of u)."""
    s = np.array(out["s"])[:, 0]
    N = len(s)
    tail = slice(int(0.9 * N), N)
    line = "%-42s N=%5d" % (out["name"], N)
    if "us" not in out:
        u = np.array(out["u"])
        line += "  tail: max|s|=%.2e  sign changes of u1=%d" % (
            np.abs(s[tail]).max(), np.sum(np.diff(np.sign(u[tail, 0])) != 0))
        return line
    us = np.array(out["us"])[:, 0]
    alpha = out["alpha"]
    sat = np.abs(us) >= alpha
    k_r = next((k for k in range(N) if not sat[k:].any()), None)
    small = np.abs(s) <= 1e-12
    k_0 = next((k for k in range(N) if small[k:].all()), None)
    line += "  k_r=%s k_0=%s" % (k_r, k_0)
    if k_r is not None and k_r + 2 < N:
        line += "  max|s[k>k_r]|=%.2e max|dus[k>k_r]|=%.2e" % (
            np.abs(s[k_r + 1:]).max(), np.abs(np.diff(us[k_r + 1:])).max())
    line += "  tail: max|s|=%.2e max|us|=%.2e" % (
        np.abs(s[tail]).max(), np.abs(us[tail]).max())
    return line


def k_reach(out):
    """The first sample at which Siconos' relay multiplier is strictly inside
    its bound, ||us||_inf < alpha (LinearSMCimproved's own test of sliding)."""
    us = np.abs(np.array(out["us"])).max(axis=1)
    return next(k for k in range(len(us)) if us[k] < out["alpha"])


def reference_record(out, stride):
    """What siconos_match_test.cc needs of a run: the parameters, N, k_reach
    and x, u, s at the stored samples (every one when stride is 1)."""
    n = len(out["t"])
    kr = k_reach(out)
    keep = sorted(set(range(min(10, n)))
                  | set(range(max(0, kr - 5), min(n, kr + 11)))
                  | set(range(0, n, stride)) | {n - 1})
    rec = {k: out[k] for k in REFERENCE_KEYS}
    rec.update(samples=n, k_reach=kr, stride=stride, k=keep)
    for key in ("x", "u", "s"):
        rec[key] = [out[key][k] for k in keep]
    return rec


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output",
                    default=os.path.join(HERE, "siconos_reference.json"))
    ap.add_argument("--study", action="store_true",
                    help="every case of the study, every sample and the "
                         "ueq/us/up split (to -o; not the test reference)")
    args = ap.parse_args()

    results = []
    if args.study:
        for c in STUDY_CASES:
            out = run_case(c)
            results.append(out)
            print(summary(out))
        layout = ("row k: t_k, x(t_k), u_k = control computed from x(t_k) and "
                  "held on [t_k, t_k+h); s_k = C x(t_k); u = ueq + us (+ up)")
    else:
        for c, stride in REFERENCE_CASES:
            out = run_case(c)
            print(summary(out))
            results.append(reference_record(out, stride))
        layout = ("case: samples N (t_k = k h, k = 0..N-1), k_reach = first k "
                  "with ||lambda||_inf < alpha, and at the stored samples k: "
                  "x(t_k), u_k = control computed from x(t_k) and held on "
                  "[t_k, t_k+h), s_k = C x(t_k)")

    doc = dict(
        generator="tests/siconos/siconos_reference.py" +
                  (" --study" if args.study else ""),
        siconos="4.4.0 (Debian python3-siconos 4.4.0+dfsg-2)",
        layout=layout,
        cases=results,
    )
    with open(args.output, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")
    print("wrote", args.output, "(%d bytes)" % os.path.getsize(args.output))


if __name__ == "__main__":
    sys.exit(main())
