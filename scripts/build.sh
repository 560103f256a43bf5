#!/usr/bin/env bash
# Installs what is missing, configures and builds smc into ./build (or $SMC_BUILD_DIR).
# Extra arguments go to the CMake configure step, e.g. -DSMC_SANITIZE=address,undefined.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build_dir="${SMC_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${SMC_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
