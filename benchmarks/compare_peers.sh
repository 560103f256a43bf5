#!/usr/bin/env bash
# Times paper example 2 in smc and in the peers installed on this machine, in one run:
#   design      the LQR-surface design chain (Q = I): regular form, CARE, L, M, N, P1, G_unit,
#               closed-loop poles, feedforward F
#   simulation  the 15-s closed loop, RK4 at 1 ms, u = L x + F r + rho N x / (|M x| + delta),
#               elevator clamp, every step logged
# smc: build/bin/smc_benchmarks (BM_DesignAircraftLqr, BM_SimulateAircraftTracking,
# BM_Baseline_HandWrittenAircraftLoop), medians of repetitions. Peers: GNU Octave with the
# control package (benchmarks/peers/example2.m), SciPy/NumPy (benchmarks/peers/example2_scipy.py);
# each checks its trajectory against smc's. Ratios are times over smc's in the same run.
#
#   benchmarks/compare_peers.sh            # on a shared machine: flock /tmp/smc-build.lock ...
#   SMC_BUILD_DIR=build-x SMC_REPETITIONS=10 benchmarks/compare_peers.sh
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SMC_BUILD_DIR:-$root/build}
repetitions=${SMC_REPETITIONS:-5}
benchmarks=$build/bin/smc_benchmarks
smc=$build/bin/smc
example=$root/plants/aircraft_longitudinal/examples/example2.toml
peers=$root/benchmarks/peers

for tool in "$benchmarks" "$smc"; do
  if [[ ! -x $tool ]]; then
    echo "compare_peers: $tool not found; build first: cmake --build build --target smc smc_benchmarks" >&2
    exit 1
  fi
done

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
results=$tmp/results # lines: label <tab> design_s <tab> simulate_s <tab> check
: >"$results"

echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -1)"

# smc's reference run for the peers' checks (not timed).
if ! "$smc" simulate "$example" -o "$tmp/reference" >"$tmp/reference.log" 2>&1; then
  cat "$tmp/reference.log" >&2
  exit 1
fi

# smc: medians of real time, in seconds.
echo "smc: smc_benchmarks, $repetitions repetitions ..."
"$benchmarks" \
  --benchmark_filter='^BM_(DesignAircraftLqr|SimulateAircraftTracking|Baseline_HandWrittenAircraftLoop)$' \
  --benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true \
  --benchmark_format=json 2>/dev/null >"$tmp/smc.json"
median() { # median real time of benchmark $1 in seconds (its only run when 1 repetition)
  awk -v want="\"$1_median\"," -v single="\"$1\"," '
    $1 == "\"name\":" { hit = ($2 == want || $2 == single) }
    hit && $1 == "\"real_time\":" { t = $2 + 0 }
    hit && $1 == "\"time_unit\":" {
      u = $2; gsub(/[",]/, "", u)
      f = (u == "ns") ? 1e-9 : (u == "us") ? 1e-6 : (u == "ms") ? 1e-3 : 1
      printf "%.9g\n", t * f; exit
    }' "$tmp/smc.json"
}
design=$(median BM_DesignAircraftLqr)
simulate=$(median BM_SimulateAircraftTracking)
handwritten=$(median BM_Baseline_HandWrittenAircraftLoop)
if [[ -z $design || -z $simulate || -z $handwritten ]]; then
  echo "compare_peers: smc_benchmarks did not report all three benchmarks:" >&2
  cat "$tmp/smc.json" >&2
  exit 1
fi
printf 'smc (smc::design_controller, smc::simulate)\t%s\t%s\treference\n' "$design" "$simulate" \
  >>"$results"
printf 'smc hand-written loop (fixed-size Eigen)\t-\t%s\tagrees (checked by the benchmark)\n' \
  "$handwritten" >>"$results"

# Runs a peer's command with the reference trajectory; reads its "key value" lines.
run_peer() {
  local out=$tmp/peer.out err=$tmp/peer.err
  if ! "$@" "$tmp/reference/trajectory.csv" >"$out" 2>"$err"; then
    echo "  failed:" >&2
    cat "$err" >&2
    return 0
  fi
  value() { awk -v k="$1" '$1 == k { $1 = ""; sub(/^ /, ""); print; exit }' "$out"; }
  printf '%s\t%s\t%s\tmax abs dx %s, du %s\n' "$(value version)" \
    "$(value design_s)" "$(value simulate_s)" "$(value max_abs_dx)" "$(value max_abs_du)" \
    >>"$results"
}

# GNU Octave with the control package.
if ! command -v octave-cli >/dev/null; then
  echo "GNU Octave: not installed; get it with: apt-get install octave octave-control"
elif ! octave-cli --norc -q --eval 'pkg load control' >/dev/null 2>&1; then
  echo "GNU Octave: the control package is missing; get it with: apt-get install octave-control" \
    "(or in Octave: pkg install -forge control)"
else
  echo "GNU Octave: running benchmarks/peers/example2.m ..."
  run_peer octave-cli --norc -q "$peers/example2.m"
fi

# SciPy: the system python first (python3 on PATH may be a pyenv shim without SciPy).
python=""
for candidate in /usr/bin/python3 "$(command -v python3 || true)"; do
  if [[ -n $candidate && -x $candidate ]] && "$candidate" -c 'import numpy, scipy' 2>/dev/null; then
    python=$candidate
    break
  fi
done
if [[ -z $python ]]; then
  echo "SciPy: not installed; get it with: apt-get install python3-scipy (or pip install scipy)"
else
  echo "SciPy: running benchmarks/peers/example2_scipy.py with $python ..."
  run_peer "$python" "$peers/example2_scipy.py"
fi

# The table: ratios to smc's design, to smc::simulate and to the hand-written loop, each within
# this run.
echo
awk -F '\t' '
  function show(s) {
    if (s == "-" || s == "") return "-"
    if (s < 1e-3) return sprintf("%.3g µs", s * 1e6)
    if (s < 1) return sprintf("%.3g ms", s * 1e3)
    return sprintf("%.3g s", s)
  }
  function ratio(s, base) { return (s == "-" || s == "") ? "-" : sprintf("%.3g", s / base) }
  BEGIN {
    print "| implementation | design chain | ÷ smc | 15-s simulation | ÷ smc::simulate | ÷ hand-written | trajectory vs smc |"
    print "|---|---|---|---|---|---|---|"
  }
  NR == 1 { d0 = $2; s0 = $3 }
  NR == 2 { h0 = $3 }
  { row[NR] = $0 }
  END {
    for (i = 1; i <= NR; ++i) {
      split(row[i], f, "\t")
      printf "| %s | %s | %s | %s | %s | %s | %s |\n", f[1], show(f[2]), ratio(f[2], d0), \
        show(f[3]), ratio(f[3], s0), ratio(f[3], h0), f[4]
    }
  }' "$results"
