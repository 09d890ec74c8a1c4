#!/usr/bin/env bash
# `vepro view` in a real browser: a pocketing job's view.html (written by `vepro pocket`) and the page of a
# 2,000,000-setpoint stream, each opened in headless Chromium by view_browser_test.mjs, and a job with a region no
# tool could enter; `vepro finish` writes one.
# Usage: view_browser.sh VEPRO WEB_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
vepro=$1 web=$2 src=$3 work=$4
command -v node >/dev/null || { echo "view_browser: FAILED: node not found (scripts/setup.sh installs nodejs)"; exit 1; }
[ -d "$web/node_modules/puppeteer-core" ] || { echo "view_browser: FAILED: $web/node_modules has no puppeteer-core: run scripts/fetch-web.sh"; exit 1; }
rm -rf "$work" && mkdir -p "$work"

# A finishing job's folder holds view.html too (the browser checks the pocketing job's below).
printf 'x,z\n0,0\n10,4\n20,5\n30,4\n40,0\n' >"$work/profile.csv"
"$vepro" finish "$work/profile.csv" -o "$work/finish" --tool-diameter 6 --length 20 --stepover 2 >"$work/finish.log" 2>&1 ||
  { cat "$work/finish.log"; exit 1; }
grep -q '"base":\["' "$work/finish/view.html" || { echo "view_browser: FAILED: vepro finish wrote no view.html with its profile"; exit 1; }

# A pocketing job: the job folder holds view.html.
"$vepro" pocket "$src/examples/cases/flower/flower.svg" --size 60 --step 200 -o "$work/job" --tool-diameter 4 --depth 2 \
  --step-down 1 --stock-top 10 >"$work/pocket.log" 2>&1 || { cat "$work/pocket.log"; exit 1; }
[ -s "$work/job/view.html" ] || { echo "view_browser: FAILED: vepro pocket wrote no view.html"; exit 1; }
node "$src/tests/export/view_browser_test.mjs" "$work/job/view.html" "$web"

# A part with a 3 mm square beside the pocket: the 6 mm tool fits nowhere in it, the page draws its outline.
printf '<svg xmlns="http://www.w3.org/2000/svg" width="60mm" height="30mm" viewBox="0 0 60 30"><path d="M2 2 H32 V28 H2 Z M35 10 H38 V13 H35 Z"/></svg>\n' >"$work/narrow.svg"
"$vepro" pocket "$work/narrow.svg" -o "$work/narrow" --tool-diameter 6 --depth 1 --stepover 1mm >"$work/narrow.log" 2>&1 || { cat "$work/narrow.log"; exit 1; }
node "$src/tests/export/view_browser_test.mjs" "$work/narrow/view.html" "$web" 1

# 2 M setpoints: a spiral descending in 20 levels with a rapid between them; the page draws a decimated path and
# stays small, the figures cover every setpoint.
awk 'BEGIN { print "t,x,y,z,plc,rapid,event"; n = 0
  for (l = 0; l < 20; ++l) for (i = 0; i < 100000; ++i) {
    a = i / 100000 * 6.283185307 * 10; r = 20000 + 60000 * i / 100000
    printf "%d,%d,%d,%d,0,%d,\n", n++, r * cos(a), r * sin(a), -500 * l, i == 0 } }' >"$work/big.csv"
"$vepro" view "$work/big.csv" -o "$work/big.html" --title spiral
size=$(stat -c %s "$work/big.html")
[ "$size" -lt 8000000 ] || { echo "view_browser: FAILED: the 2M-setpoint page is $size bytes"; exit 1; }
grep -q '"setpoints":2000000' "$work/big.html" || { echo "view_browser: FAILED: the page does not count 2,000,000 setpoints"; exit 1; }
node "$src/tests/export/view_browser_test.mjs" "$work/big.html" "$web"
echo "view_browser: ok (2M-setpoint page: $size bytes)"
