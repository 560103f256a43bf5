#!/usr/bin/env bash
# Runs the manual's "Writing a plant plugin" tutorial (docs/plugins.md) exactly as written (the shell block between
# <!-- tutorial:begin --> and <!-- tutorial:end -->), in a fresh folder, against a fresh install
# of this build into a temporary prefix. Then builds and tests plugins/template itself out of
# tree against that prefix. Nothing from the build tree is used but `cmake --install`.
#   tutorial_test.sh <source dir> <build dir>
set -euo pipefail
src=$1
build=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/smc_tutorial.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
ln -s "$build" build            # the tutorial says `cmake --install build`
unset SMC_PLUGIN_PATH

# The tutorial's commands, verbatim.
sed -n '/<!-- tutorial:begin -->/,/<!-- tutorial:end -->/p' "$src/docs/plugins.md" |
  sed -n '/^```sh$/,/^```$/p' | sed '/^```/d' > tutorial.sh
[ -s tutorial.sh ] || { echo "no tutorial block found in docs/plugins.md"; exit 1; }
echo "--- running the tutorial of docs/plugins.md:"; cat tutorial.sh
bash -euo pipefail tutorial.sh

# What the tutorial promised.
grep -q '"settled": true' my_plant/run/summary.json
grep -q '"settled": true' my_plant/tuned_run/summary.json
for f in tuned.toml tuning.json report.md convergence.png; do [ -s "my_plant/tuned/$f" ]; done
for f in samples.csv montecarlo.json report.md histograms.png; do [ -s "my_plant/samples/$f" ]; done
[ "$(wc -l < my_plant/samples/samples.csv)" -eq 201 ]   # a header and 200 samples
python3 - my_plant <<'PY'
import json, sys
d = sys.argv[1]
t = json.load(open(f"{d}/tuned/tuning.json"))
assert t["feasible"] is True, t["verdict"]
for s in t["validation"]["scenarios"]:
    assert s["passed"] == s["flights"] == 20, (s["name"], s["passed"], s["flights"])
m = json.load(open(f"{d}/samples/montecarlo.json"))
assert m["samples"] == 200 and m["failed"] == 0, (m["samples"], m["failed"])
passed = [f for f in m["fractions"] if f["what"].startswith("passed")]
assert passed and passed[0]["count"] == 200, passed
assert m["design"].startswith("designed once on the nominal model"), m["design"]
PY
# tuned.toml is study.toml with the tuned values edited in: the diff is the header (added
# comment lines) and one changed line per tuned value, each with its comment.
diff my_plant/study.toml my_plant/tuned/tuned.toml > tuned.diff || true
removed=$(grep -c '^<' tuned.diff)
changed=$(grep '^>' tuned.diff | grep -vc '^> #\|^> $')
[ "$removed" -eq "$changed" ] || { echo "tuned.toml changed more than the tuned lines:"; cat tuned.diff; exit 1; }
grep -q '^> rho = .*# reaching.rho tuned in' tuned.diff
grep -q '^> delta = .*# smoothing.delta tuned in' tuned.diff
SMC_PLUGIN_PATH=$PWD/my_plant/build "$PWD/smc-prefix/bin/smc" plugins | grep -q '^my_plant '

# The template itself, out of tree, against the same prefix.
cp -r "$src/plugins/template" template
cmake -S template -B template/build -DCMAKE_PREFIX_PATH="$PWD/smc-prefix" > /dev/null
cmake --build template/build > /dev/null
ctest --test-dir template/build --output-on-failure
SMC_PLUGIN_PATH=$PWD/template/build "$PWD/smc-prefix/bin/smc" simulate template/example.toml \
  --out template/run > /dev/null
grep -q '"settled": true' template/run/summary.json
echo "tutorial and template: OK"
