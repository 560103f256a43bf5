#!/usr/bin/env bash
# Compares two builds of smc_benchmarks on the step's benchmarks, launch by launch, alternating
# them so that both see the same minutes of a shared machine. Address randomization is off
# (setarch -R) and the environment is the same for both, so that both see the same memory
# layout (builds before 2026-12-24 landed in a fast or a 30% slower mode from launch to launch
# with it on). Each line is one launch: medians of interleaved repetitions, as ratios to the
# hand-written loop of that launch.
#
#   benchmarks/ab_builds.sh OLD/bin/smc_benchmarks NEW/bin/smc_benchmarks [rounds]
set -euo pipefail

if [[ $# -lt 2 ]]; then
  echo "usage: benchmarks/ab_builds.sh OLD_BENCHMARKS NEW_BENCHMARKS [rounds]" >&2
  exit 2
fi
rounds=${3:-3}
if ! [[ $rounds =~ ^[1-9][0-9]*$ ]]; then
  echo "ab_builds: rounds must be a positive integer, got '$rounds'" >&2
  exit 2
fi
for binary in "$1" "$2"; do
  if [[ ! -x $binary ]]; then
    echo "ab_builds: $binary is not an executable; build it: cmake --build <dir> --target smc_benchmarks" >&2
    exit 2
  fi
done
for tool in setarch python3; do
  command -v "$tool" > /dev/null || { echo "ab_builds: $tool is missing" >&2; exit 2; }
done

filter='Baseline_HandWritten|StudyEvaluation|SimulateAircraftTracking$|SimulateAircraftGenericStep$'
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for ((round = 1; round <= rounds; ++round)); do
  for label in old new; do
    binary=$1
    [[ $label == new ]] && binary=$2
    setarch -R "$binary" --benchmark_filter="$filter" --benchmark_repetitions=3 \
      --benchmark_enable_random_interleaving=true --benchmark_format=json 2> /dev/null > "$out"
    python3 - "$label" "$out" << 'EOF'
import json
import sys

label, path = sys.argv[1], sys.argv[2]
runs = json.load(open(path))["benchmarks"]
median = {b["run_name"]: b["cpu_time"] for b in runs if b.get("aggregate_name") == "median"}
base = median["BM_Baseline_HandWrittenAircraftLoop"]
study = median["BM_StudyEvaluation"] / base
simulate = median["BM_SimulateAircraftTracking"] / base
line = f"{label}: hand-written loop {base:.3f} ms, study {study:.2f}x, simulate {simulate:.2f}x"
# Builds since the benchmark was added: a plant that does not step itself.
if "BM_SimulateAircraftGenericStep" in median:
    line += f", generic step {median['BM_SimulateAircraftGenericStep'] / base:.2f}x"
print(line)
EOF
  done
done
