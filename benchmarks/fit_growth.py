#!/usr/bin/env python3
"""Fits time ~ c n^k by least squares on log-log to a Google Benchmark JSON report.

    build/bin/smc_benchmarks --benchmark_filter='^BM_DesignRandom/' --benchmark_format=json \
        | python3 benchmarks/fit_growth.py [--family BM_DesignRandom] [--time cpu_time|real_time]

Reads the report from a file argument or stdin. With repetitions the median of each n is used
(also from --benchmark_report_aggregates_only=true).
Standard library only.
"""
import argparse
import json
import math
import statistics
import sys

SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def fit(ns, ts):
    """k, c and R^2 of log t = log c + k log n."""
    xs = [math.log(n) for n in ns]
    ys = [math.log(t) for t in ts]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    ss_res = sum((y - (my + k * (x - mx))) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    return k, math.exp(my - k * mx), (1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("report", nargs="?", help="JSON report (default: stdin)")
    parser.add_argument("--family", default="BM_DesignRandom")
    parser.add_argument("--time", default="cpu_time", choices=["cpu_time", "real_time"])
    args = parser.parse_args()
    text = open(args.report).read() if args.report else sys.stdin.read()
    report = json.loads(text[text.index("{"):])  # skip anything printed before the JSON

    # Runs per n; the median aggregates when the report has only aggregates.
    runs, medians = {}, {}
    for b in report["benchmarks"]:
        name = b.get("run_name", b["name"])
        if not name.startswith(args.family + "/"):
            continue
        if b.get("error_occurred"):
            sys.exit(f"{b['name']}: {b.get('error_message', 'error')}")
        kind = b.get("run_type", "iteration")
        if kind == "iteration":
            into = runs
        elif kind == "aggregate" and b.get("aggregate_name") == "median":
            into = medians
        else:
            continue
        n = int(name.split("/")[1])
        into.setdefault(n, []).append(b[args.time] * SECONDS[b.get("time_unit", "ns")])
    samples = runs or medians
    if len(samples) < 2:
        sys.exit(f"need at least two sizes of {args.family}/n in the report, got {len(samples)}")

    ns = sorted(samples)
    ts = [statistics.median(samples[n]) for n in ns]
    k, c, r2 = fit(ns, ts)
    print(f"{'n':>6} {'time [ms]':>12} {'fit [ms]':>12} {'local k':>8}")
    for i, (n, t) in enumerate(zip(ns, ts)):
        local = "" if i == 0 else f"{math.log(t / ts[i - 1]) / math.log(n / ns[i - 1]):8.2f}"
        print(f"{n:6d} {t * 1e3:12.4g} {c * n ** k * 1e3:12.4g} {local:>8}")
    print(f"{args.family}: {args.time} ~ n^k with k = {k:.2f} (least squares on log-log, "
          f"R^2 = {r2:.4f}, {len(ns)} sizes {ns[0]}..{ns[-1]})")
    if len(ns) > 3:
        k3, _, _ = fit(ns[-3:], ts[-3:])
        print(f"{args.family}: k = {k3:.2f} over the largest three sizes {ns[-3]}..{ns[-1]}")

if __name__ == "__main__":
    main()
