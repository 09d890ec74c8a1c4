#!/usr/bin/env bash
# The README's quick start runs as written: the ```sh block between the quick-start markers, in a fresh folder
# laid out as a clone after ./scripts/main.sh (examples/ of the source tree, the vepro under test at
# build/release/cli/vepro). Every line must succeed, and `vepro check` must say "passed".
# Usage: readme_quick_start.sh VEPRO SOURCE_DIR WORK_DIR
set -euo pipefail
vepro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/build/release/cli"
ln -s "$src/examples" "$work/examples"
ln -s "$vepro" "$work/build/release/cli/vepro"
sed -n '/^<!-- quick-start -->/,/^<!-- \/quick-start -->/p' "$src/README.md" | sed '/^<!--/d;/^```/d' >"$work/quick-start.sh"
[ -s "$work/quick-start.sh" ] || { echo "README.md has no quick-start block"; exit 1; }
(cd "$work" && bash -euo pipefail quick-start.sh) >"$work/log" 2>&1 ||
  { tail -20 "$work/log"; echo "README.md's quick start fails as written"; exit 1; }
grep -q ': passed$' "$work/log" || { tail -20 "$work/log"; echo "the quick start's vepro check did not pass"; exit 1; }
echo "README quick start: runs as written ($(wc -l <"$work/quick-start.sh") commands)"
