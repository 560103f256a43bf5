#!/usr/bin/env bash
# cmake --install into a temporary prefix, then import smc from a clean interpreter (no
# environment but PATH and PYTHONPATH = the prefix's site-packages, outside the source and
# build trees) and design and fly the embedded example on the installed plugins.
set -euo pipefail
build_dir=$1 python=$2 site_dir=$3
# A sanitizer build's module needs the runtime preloaded into the interpreter (4th argument).
preload=()
if [[ -n ${4:-} ]]; then
  preload=(LD_PRELOAD="$4" ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
fi
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build_dir" --prefix "$prefix" > "$prefix/install.log"
site="$prefix/$site_dir"
cd "$prefix"
env -i PATH=/usr/bin:/bin PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 "${preload[@]}" \
  "$python" - "$prefix" <<'PY'
import os, sys
prefix = os.path.realpath(sys.argv[1])
import smc
where = os.path.realpath(smc.__file__)
assert where.startswith(prefix + os.sep), f"smc imported from {where}, not from {prefix}"
plant = smc.load_plant("aircraft_longitudinal")
assert os.path.realpath(plant.path).startswith(prefix + os.sep), plant.path
run = smc.simulate(**{"simulation.t_final": 1.0})
assert run.completed, run.outcome
print(f"import smc from {where}: {plant!r}, {run!r}")
PY
