#!/usr/bin/env python3
"""The MPI overhead per Monte Carlo sample, from the CPU time of every thread.

Wall times on a shared 2-core machine move by 10-30% between launches (other jobs; before
2026-12-24 also the address-layout "two modes" of the step), far more than the overhead to be
measured. The CPU
time of each thread, read from /proc while the run goes, does not depend on who else runs:
  - 1 process x 2 threads: the calling thread delivers (parses and writes the samples), the
    two workers fly them;
  - mpirun -n 2 x 1 thread: rank 0's main thread hands out chunks and delivers, its task
    thread and rank 1 fly them (rank 1 also receives and sends its chunks).
The marginal CPU per sample, (CPU(4000) - CPU(1000)) / 3000, leaves out what a run pays once.
The MPI overhead is what the communicating main threads of the MPI run cost more than the
delivering thread of the threaded run; the tasks' own CPU time is reported too, but it moves
by several per cent from run to run with the load of the machine.

Usage: benchmarks/mpi_overhead.py [build/bin/smc]   (needs mpirun; Linux /proc)
"""
import glob
import os
import subprocess
import sys
import time

SMC = sys.argv[1] if len(sys.argv) > 1 else "build/bin/smc"
CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                      "../plants/aircraft_longitudinal/examples/montecarlo_example2.toml")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def thread_cpu(command):
    """{(process, thread is main): CPU seconds} at the end of the run (the largest reading)."""
    p = subprocess.Popen(command, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    best = {}
    while p.poll() is None:
        for pid in os.popen("pgrep -x smc").read().split():
            for task in glob.glob("/proc/%s/task/*" % pid):
                try:
                    stat = open(task + "/stat").read()
                except OSError:
                    continue
                fields = stat[stat.rindex(")") + 2:].split()
                cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
                key = (pid, os.path.basename(task))
                best[key] = max(best.get(key, 0.0), cpu)
        time.sleep(0.05)
    if p.returncode != 0:
        sys.exit("failed: " + " ".join(command))
    # The thread that delivers: the process's main thread alone, or rank 0's.
    # The main threads: one process's delivers; in an MPI run, rank 0's hands out and
    # delivers, and the other's receives and sends (its tasks run on another thread).
    mains = sum(v for (pid, tid), v in best.items() if pid == tid)
    return mains, sum(best.values())


def run(samples, mpi):
    args = [SMC, "montecarlo", CONFIG, "--samples", str(samples)]
    if mpi:
        return thread_cpu(["mpirun", "--bind-to", "none", "-n", "2"] + args + ["--threads", "1"])
    return thread_cpu(args + ["--threads", "2"])


for mpi in (False, True):
    lo, hi = run(1000, mpi), run(4000, mpi)
    main, total = (hi[0] - lo[0]) / 3000, (hi[1] - lo[1]) / 3000
    name = "mpirun -n 2 x 1 thread" if mpi else "1 process x 2 threads"
    print("%-24s marginal CPU per sample %.3f ms, of it the main threads %.4f ms" % (
        name, 1e3 * total, 1e3 * main))
    if mpi:
        print("MPI overhead per sample: the communicating threads cost %+.4f ms more than the "
              "delivering thread of one process, %+.2f%% of a sample's CPU; all threads "
              "together %+.1f%% (the tasks' own CPU time moves with the machine's load)" % (
                  1e3 * (main - base_main), 100 * (main - base_main) / base,
                  100 * (total / base - 1)))
    else:
        base, base_main = total, main
