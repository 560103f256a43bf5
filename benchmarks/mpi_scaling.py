#!/usr/bin/env python3
"""MPI scaling of the aircraft Monte Carlo from BM_MonteCarloProcess (bm_cluster.cc).

Usage:
  build/bin/smc_benchmarks --benchmark_filter=BM_MonteCarloProcess --benchmark_repetitions=5 \\
      --benchmark_enable_random_interleaving=true --benchmark_format=json > cluster.json
  benchmarks/mpi_scaling.py cluster.json

The marginal cost of a sample, (T(4000) - T(1000)) / 3000 from the medians of the
repetitions, leaves out what a run pays once (start, MPI_Init, plugin load). The MPI overhead
is the 2-rank marginal cost against the 2-thread one, in wall time and in CPU time (every
process of the run).
"""
import json
import re
import statistics
import sys

wall, cpu = {}, {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    m = re.search(r"ranks:(\d+)/threads:(\d+)/samples:(\d+)", b["name"])
    if not m or b.get("run_type", "iteration") != "iteration":
        continue
    key = tuple(map(int, m.groups()))
    wall.setdefault(key, []).append(b["real_time"])  # seconds
    cpu.setdefault(key, []).append(b["cpu_s"])


def marginal(table, ranks, threads):
    hi, lo = table.get((ranks, threads, 4000)), table.get((ranks, threads, 1000))
    if not hi or not lo:
        return None
    return (statistics.median(hi) - statistics.median(lo)) / 3000


runs = sorted({(r, t) for r, t, _ in wall})
base_wall, base_cpu = marginal(wall, 0, 2), marginal(cpu, 0, 2)
print("| run | wall, 1000 / 4000 samples (s) | marginal wall per sample (ms) | samples/s "
      "| vs 1 process x 2 threads | marginal CPU per sample (ms) | vs 1 process |")
print("|---|---|---|---|---|---|---|")
for ranks, threads in runs:
    name = ("1 process x %d threads" % threads if ranks == 0 else
            "mpirun -n %d x %d thread%s" % (ranks, threads, "s" if threads > 1 else ""))
    w, c = marginal(wall, ranks, threads), marginal(cpu, ranks, threads)
    print("| %s | %.2f / %.2f | %.3f | %.0f | %.3f | %.3f | %.3f |" % (
        name, statistics.median(wall[(ranks, threads, 1000)]),
        statistics.median(wall[(ranks, threads, 4000)]), 1e3 * w, 1 / w, base_wall / w,
        1e3 * c, c / base_cpu))
w2, c2 = marginal(wall, 2, 1), marginal(cpu, 2, 1)
if w2 and c2:
    print("\nMPI overhead per sample, 2 ranks x 1 thread against 1 process x 2 threads: "
          "%+.1f%% of the wall time, %+.1f%% of the CPU time" % (
              100 * (w2 / base_wall - 1), 100 * (c2 / base_cpu - 1)))
