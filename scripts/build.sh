#!/usr/bin/env bash
# Installs what is missing, configures and builds smc into ./build (or $SMC_BUILD_DIR).
# Extra arguments go to the CMake configure step, e.g. -DSMC_SANITIZE=address,undefined.
# SMC_CXX=clang++ builds with Debian's clang (installed if missing) instead of the default g++.
set -euo pipefail
cd "$(dirname "$0")/.."
compiler=()
case "${SMC_CXX:-}" in
  "") scripts/setup.sh ;;
  clang++*) scripts/setup.sh clang libclang-rt-14-dev; compiler=(-DCMAKE_CXX_COMPILER="$SMC_CXX") ;;
  *) scripts/setup.sh; compiler=(-DCMAKE_CXX_COMPILER="$SMC_CXX") ;;
esac
build_dir="${SMC_BUILD_DIR:-build}"
# Ninja: a library's files start compiling while the libraries it links are still being built,
# which keeps both cores busy (make waits for each library). A folder configured earlier keeps
# its generator.
generator=()
[ -f "$build_dir/CMakeCache.txt" ] || generator=(-G Ninja)
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="${SMC_BUILD_TYPE:-Release}" \
  "${compiler[@]}" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
