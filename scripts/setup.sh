#!/usr/bin/env bash
# Installs the Debian packages smc needs, if any is missing, and any packages named as
# arguments (e.g. clang libclang-rt-14-dev for the sanitizer build). Idempotent; needs root or
# sudo. clang, the Arm toolchains and qemu-user are the code generator's proofs: Clang's
# -Weverything and its analyzer on the generated C, a Cortex-M4 build, and the armhf build run
# under qemu-arm (docs/codegen.md).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libnlopt-cxx-dev libboost-dev libboost-filesystem-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev clang-format gnuplot-nox
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy
  mkdocs python3-matplotlib python3-nbclient python3-nbformat python3-ipykernel
  python3-venv python3-pip python3-siconos
  clang gcc-arm-none-eabi libnewlib-arm-none-eabi crossbuild-essential-armhf qemu-user
  "$@"
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
