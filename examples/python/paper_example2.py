#!/usr/bin/env python3
"""Thukral & Innocenti's example 2 from Python: design, fly, tune, fly again, and plot.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/paper_example2.py [-o FIGURE.png] [--quick] [--budget N]

The design is the paper's (LQR surface with Q = I_8, unit-vector law, rho = 10, delta = 0.5):
the 200 ft climb of a 50 ft/s ramp. The tuning is the shipped tune_example2.toml ([tune]: rho,
delta and Lambda3* against the chatter of the commanded inputs, on the nominal plant, 25% loss
of control effectiveness and a slower elevator). Needs matplotlib (apt-get install
python3-matplotlib) for the figure; without it, the numbers are printed all the same.
"""
import argparse
import pathlib
import sys

import numpy as np

import smc

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "plants" / "aircraft_longitudinal" / "examples"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--out", default="paper_example2.png", help="figure to write")
    parser.add_argument("--quick", action="store_true",
                        help="tune on 2 noise realizations and validate on 4 fresh seeds (the "
                             "file's 32 and 20 take about a minute)")
    parser.add_argument("--budget", type=int, metavar="N",
                        help="at most N optimizer evaluations in each of the global and the local "
                             "search (the file's 150 and 60)")
    args = parser.parse_args()
    if args.budget is not None and args.budget < 1:
        parser.error(f"--budget must be a positive number of evaluations, got {args.budget}")

    design = smc.design()  # The embedded default: paper example 2.
    print(design)
    print("sliding poles:", np.array2string(design.sliding_poles, precision=3))
    print("L =\n", np.array2string(design.L, precision=4, max_line_width=120))

    noiseless = smc.simulate()
    print(f"paper's gains, no sensor noise: max |h error| "
          f"{noiseless.metric('max_abs_error.h'):.2f} ft, passed: {noiseless.passed}")

    # The tuning flies with sensor noise (tune_example2.toml [simulation.noise]): compare the
    # paper's gains and the tuned ones on that same run.
    config = EXAMPLES / "tune_example2.toml"
    paper = smc.simulate(config)
    overrides = {"tune.noise_realizations": 2, "tune.validation_realizations": 4} if args.quick else {}
    if args.budget is not None:
        overrides.update({"tune.global_evaluations": min(args.budget, 150),
                          "tune.local_evaluations": min(args.budget, 60)})
    tuning = smc.tune(config, **overrides)
    print(tuning.verdict)
    tuned = smc.simulate(tuning.tuned_toml)
    for label, run in (("paper's gains", paper), ("tuned gains  ", tuned)):
        rates = [run.metric(f"chatter.inputs.{u}.total_variation_rate")
                 for u in ("dE_cmd", "dTH_cmd")]
        print(f"{label} with noise: max |h error| {run.metric('max_abs_error.h'):.2f} ft, total "
              f"variation of dE_cmd {rates[0]:.2f}/s and dTH_cmd {rates[1]:.2f}/s")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (apt-get install python3-matplotlib): no figure",
              file=sys.stderr)
        return 0

    runs = (("paper: rho = 10, delta = 0.5, Lambda3* = -3 I", paper),
            ("tuned: " + ", ".join(f"{k.split('.', 1)[1]} = {v:.3g}"
                                   for k, v in tuning.values.items()), tuned))
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    t = paper.columns["t"]
    axes[0, 0].plot(t, paper.columns["ref_h"], "k--", lw=1, label="command h_c")
    for label, run in runs:
        c = run.columns
        axes[0, 0].plot(c["t"], c["h"], label=label)
        axes[0, 1].plot(c["t"], c["h"] - c["ref_h"], label=label)
        axes[1, 0].plot(c["t"], np.degrees(c["dE_cmd"]), lw=0.8, label=label)
        axes[1, 1].plot(c["t"], c["dTH_cmd"], lw=0.8, label=label)
    for ax, title, unit in ((axes[0, 0], "altitude h", "ft"), (axes[0, 1], "error h - h_c", "ft"),
                            (axes[1, 0], "elevator command dE_cmd", "deg"),
                            (axes[1, 1], "throttle command dTH_cmd", "")):
        ax.set_title(title)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t (s)")
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="lower center", ncol=3, fontsize=9)
    fig.suptitle("Thukral & Innocenti, example 2 (50 ft/s ramp to 200 ft) with sensor noise, "
                 "from Python")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(args.out, dpi=110)
    print("figure written to", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
