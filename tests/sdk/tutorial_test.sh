#!/usr/bin/env bash
# Runs the README's "Writing a plant plugin" tutorial exactly as written (the shell block between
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
sed -n '/<!-- tutorial:begin -->/,/<!-- tutorial:end -->/p' "$src/README.md" |
  sed -n '/^```sh$/,/^```$/p' | sed '/^```/d' > tutorial.sh
[ -s tutorial.sh ] || { echo "no tutorial block found in README.md"; exit 1; }
echo "--- running the README tutorial:"; cat tutorial.sh
bash -euo pipefail tutorial.sh

# What the tutorial promised.
grep -q '"settled": true' my_plant/run/summary.json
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
