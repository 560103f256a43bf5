#!/usr/bin/env bash
# `pip install .` as a Python user runs it: a fresh virtual environment that sees Debian's
# NumPy, `pip install --no-build-isolation --no-index` of the source tree through the in-tree
# backend (scripts/wheel_backend.py) reusing this build folder (SMC_WHEEL_BUILD_DIR: nothing
# is built twice), then, in a clean process outside the source and build trees, `import smc`
# from the environment and design and fly the default aircraft case on the plugin the wheel
# carries. Prints the seconds the install took.
set -euo pipefail
source_dir=$1 build_dir=$2 python=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$(date +%s%N)
# Debian's pip drives the environment's interpreter (pip --python) instead of a copy of pip
# installed into it (venv's ensurepip), which would add 5 s; the build and the install run in
# the environment all the same.
"$python" -m venv --without-pip --system-site-packages "$work/venv"
SMC_WHEEL_BUILD_DIR="$build_dir" PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1 \
  "$python" -m pip --python "$work/venv/bin/python" install -q --no-build-isolation --no-index \
  "$source_dir" > "$work/pip.log" 2>&1 || { cat "$work/pip.log"; exit 1; }
echo "venv + pip install: $(( ($(date +%s%N) - start) / 1000000 )) ms"
grep -q "^smc$" <(ls "$work/venv/lib/"python3*/site-packages) || { echo "smc not installed into the venv"; exit 1; }
cd "$work"
env -i PATH=/usr/bin:/bin PYTHONDONTWRITEBYTECODE=1 HOME="$work" \
  "$work/venv/bin/python" - "$work/venv" "$source_dir" "$build_dir" <<'PY'
import os, sys
venv, source, build = (os.path.realpath(p) for p in sys.argv[1:4])
import numpy as np
import smc
where = os.path.realpath(smc.__file__)
assert where.startswith(venv + os.sep), f"smc imported from {where}, not from {venv}"
plant = smc.load_plant("aircraft_longitudinal")
plugin = os.path.realpath(plant.path)
assert plugin.startswith(os.path.dirname(where) + os.sep), f"plugin {plugin} not in the package"
for tree in (source, build):
    loaded = [line.split()[-1] for line in open("/proc/self/maps")
              if line.split()[-1].startswith(tree + os.sep)]
    assert not loaded, f"loaded from {tree}: {sorted(set(loaded))}"

# The default design, the paper's example 2 (Concepts: s = G x, G = [K I] T, so G B = B2, and
# G (A + B L) = Phi G for the linear part): 8 states, 2 inputs, 6 sliding poles in the left
# half-plane, Phi Hurwitz.
d = smc.design()
n, m = 8, 2
assert d.G.shape == (m, n) and d.L.shape == (m, n) and d.Phi.shape == (m, m), (d.G.shape, d.L.shape)
assert d.K.shape == (m, n - m), d.K.shape
poles = np.asarray(d.sliding_poles)
assert poles.shape == (n - m,) and np.all(poles.real < 0), poles
assert np.all(np.linalg.eigvals(d.Phi).real < 0), d.Phi
model = plant.linear_model()
A, B = model.A, model.B
assert np.allclose(d.G @ B, d.json["B2"], atol=1e-9), "G B != B2"
scale = np.abs(d.G @ A).max()
assert np.allclose(d.G @ (A + B @ d.L), d.Phi @ d.G, atol=1e-8 * scale), "G (A + B L) != Phi G"

# Fly it: completed and settled on the held 200 ft, with the 3.28 ft offset the paper's Eq. 21
# leaves there (docs/index.md).
run = smc.simulate()
assert run.completed and run.passed, (run.outcome, run.verdict)
h, r = run.columns["h"], run.columns["ref_h"]
assert r[-1] == 200.0 and abs(r[-1] - h[-1] - 3.28) < 0.01, (h[-1], r[-1])
print(f"import smc from {where}: {plant!r}; sliding poles {np.round(poles, 3)}; {run!r}, "
      f"max |h error| {run.metric('max_abs_error.h'):.2f} ft")
PY
