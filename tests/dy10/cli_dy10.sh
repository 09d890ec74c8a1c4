#!/usr/bin/env bash
# `vepro dy10`: CSV round trips through a bare image and a container, feeds, info, and refusals with exit codes.
set -euo pipefail
vepro=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }

printf 'X,Z\n' > two.csv
for k in $(seq 0 199); do echo "$((k * k / 3)),$((500 - 7 * k))" >> two.csv; done
"$vepro" dy10 encode two.csv -o two.dy10
"$vepro" dy10 decode two.dy10 -o back.csv
cmp two.csv back.csv || fail "container round trip"
[ "$(head -c 8 two.dy10)" = "DY10AXES" ] || fail "container magic"

"$vepro" dy10 encode two.csv -o x.dy10 --axis X --order 2
"$vepro" dy10 decode x.dy10 -o x.csv
{ echo y; cut -d, -f1 two.csv | tail -n +2; } | cmp - x.csv || fail "bare image round trip"
# A bare image starts with w0 = 2 << 28 | 200 = 0x200000C8.
[ "$(od -An -tx4 -N4 x.dy10 | tr -d ' ')" = "200000c8" ] || fail "bare image header"

"$vepro" dy10 info x.dy10 > info.txt
grep -q "order n = 2, samples L = 200" info.txt || fail "info header"
grep -q "order-0 entropy of D" info.txt || fail "info entropy"

# Full feed reproduces the samples; half feed doubles the rows minus one.
"$vepro" dy10 decode two.dy10 -o full.csv --feed-const 100
cmp two.csv full.csv || fail "feed at f_max"
"$vepro" dy10 decode two.dy10 -o half.csv --feed-const 50
[ "$(wc -l < half.csv)" = 400 ] || fail "half feed rows"
"$vepro" dy10 decode two.dy10 -o back.csv --feed-const -100
[ "$(sed -n 2p back.csv)" = "$(tail -n 1 two.csv)" ] || fail "reverse feed starts at the end"
printf 'f\n100\n100\n-100\n-100\n-100\n' > feed.csv
"$vepro" dy10 decode two.dy10 -o fed.csv --feed feed.csv
[ "$(tail -n 1 fed.csv)" = "0,500" ] || fail "profile stops cleanly at the start"

expect() {  # expect CODE MESSAGE command...
  local code=$1 message=$2
  shift 2
  set +e
  "$@" 2> err.txt
  local rc=$?
  set -e
  [ "$rc" = "$code" ] || fail "exit $rc, expected $code: $*"
  grep -qF -- "$message" err.txt || fail "message '$message' missing: $(cat err.txt)"
}
printf 'X\n1\n2x\n' > bad.csv
expect 1 "vepro dy10 encode: error: bad.csv:3: column 1 ('X'): '2x' is not a 64-bit integer" \
  "$vepro" dy10 encode bad.csv -o out.dy10
expect 2 "vepro dy10 encode: error: --order 16: must be in 0..15, or auto" "$vepro" dy10 encode two.csv -o out.dy10 --order 16
head -c 20 x.dy10 > cut.dy10
expect 1 "vepro dy10 decode: error: cut.dy10: word 1:" "$vepro" dy10 decode cut.dy10 -o out.csv
expect 1 "vepro dy10 info: error: two.csv:" "$vepro" dy10 info two.csv
expect 2 "vepro dy10 decode: error: --feed-const 0: never reaches the end" "$vepro" dy10 decode two.dy10 -o out.csv --feed-const 0
echo "cli_dy10: ok"
