#!/usr/bin/env python3
"""MPI scaling of the aircraft Monte Carlo from BM_MonteCarloProcess (bm_cluster.cc).

Usage: build/bin/smc_benchmarks --benchmark_filter=BM_MonteCarloProcess \
           --benchmark_format=json > cluster.json && benchmarks/mpi_scaling.py cluster.json

The marginal cost of a sample, (T(4000) - T(1000)) / 3000, leaves out what a run pays once
(start, MPI_Init, plugin load); the MPI overhead is the 2-rank marginal cost against the
2-thread one, and the efficiency is the 1-process marginal cost over ranks x threads / 2 CPUs.
"""
import json
import re
import sys

runs = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    m = re.search(r"ranks:(\d+)/threads:(\d+)/samples:(\d+)", b["name"])
    if m and b.get("run_type", "iteration") == "iteration":
        ranks, threads, samples = map(int, m.groups())
        runs.setdefault((ranks, threads), {})[samples] = b["real_time"]  # seconds
marginal = {k: (v[4000] - v[1000]) / 3000 for k, v in runs.items() if 1000 in v and 4000 in v}
base = marginal[(0, 2)]
print("| run | wall 1000 / 4000 samples (s) | marginal ms per sample | samples/s | vs 2 threads |")
print("|---|---|---|---|---|")
for (ranks, threads), cost in sorted(marginal.items()):
    name = "1 process x %d threads" % threads if ranks == 0 else \
        "mpirun -n %d x %d thread%s" % (ranks, threads, "s" if threads > 1 else "")
    v = runs[(ranks, threads)]
    print("| %s | %.2f / %.2f | %.3f | %.0f | %.3f |" % (
        name, v[1000], v[4000], 1e3 * cost, 1 / cost, base / cost))
if (2, 1) in marginal:
    print("\nMPI overhead per sample (2 ranks x 1 thread against 1 process x 2 threads): "
          "%+.1f%%" % (100 * (marginal[(2, 1)] / base - 1)))
