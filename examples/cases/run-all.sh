#!/usr/bin/env bash
# Batch driver for the pocketing cases: drawing -> base curves -> ΔY10 images -> memory layout -> asm -> run -> plots + size table.
# Usage: run-all.sh --vepro PATH [--out DIR] [--step UM] [case ...]   (cases: rabbit flower; default both)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
vepro="" out=out step=100
cases=()
while [ $# -gt 0 ]; do
  case "$1" in
    --vepro) vepro=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --step) step=$2; shift 2 ;;
    -h|--help) sed -n 2,3p "$0"; exit 0 ;;
    -*) echo "run-all.sh: error: unknown option $1" >&2; exit 2 ;;
    *) cases+=("$1"); shift ;;
  esac
done
[ -n "$vepro" ] && [ -x "$vepro" ] || { echo "run-all.sh: error: --vepro PATH to the vepro binary is required" >&2; exit 2; }
[ ${#cases[@]} -gt 0 ] || cases=(rabbit flower)
gen="$(dirname "$vepro")/../cases/vepro_gen_cases"
[ -x "$gen" ] || { echo "run-all.sh: error: $gen not found (build target vepro_gen_cases)" >&2; exit 2; }

mkdir -p "$out"
"$gen" -o "$out/data" >/dev/null   # offset and level tables, start position (docs/cases.md)
sizes="$out/sizes.csv"
echo "case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,image_bytes" >"$sizes"

for name in "${cases[@]}"; do
  case "$name" in
    rabbit) size=244.1 ;;
    flower) size=189.4 ;;
    *) echo "run-all.sh: error: '$name' is not a pocketing case (rabbit, flower)" >&2; exit 2 ;;
  esac
  dir="$out/$name" data="$out/data/$name"
  mkdir -p "$dir"
  echo "== $name: import at ${step} µm, compress, assemble, run, plot"
  "$vepro" import "$here/$name/$name.svg" --size "$size" --cpm 1000 --step "$step" -o "$dir/base.csv"
  # The curve-register layout the VM loads (docs/vm.md): each closed set repeats its first point, and a
  # row of separator words (INT32_MIN) lies between sets.
  awk -F, 'NR == 1 { print "x,y"; next }
           !started || $1 != set { if (started) { print fx "," fy; print "-2147483648,-2147483648" }
                                   started = 1; set = $1; fx = $2; fy = $3 }
           { print $2 "," $3 }
           END { if (NR > 1) print fx "," fy }' "$dir/base.csv" >"$dir/bcur.csv"
  "$vepro" dy10 encode "$dir/bcur.csv" --axis x --order auto -o "$dir/bcur-x.dy10"
  "$vepro" dy10 encode "$dir/bcur.csv" --axis y --order auto -o "$dir/bcur-y.dy10"
  cp "$data/offsets.csv" "$data/levels.csv" "$data/initial.csv" "$dir/"

  n_off=$(($(wc -l <"$dir/offsets.csv") - 1)) n_lev=$(($(wc -l <"$dir/levels.csv") - 1))
  bx=$(stat -c %s "$dir/bcur-x.dy10") by=$(stat -c %s "$dir/bcur-y.dy10")
  rtab=64 levels=$((64 + 4 * n_off)) index=$((64 + 4 * n_off + 4 * n_lev))
  bcurx=$((index + 4 * n_lev)) bcury=$((index + 4 * n_lev + bx)) code=$((index + 4 * n_lev + bx + by))
  cat >"$dir/layout.vasm" <<LAYOUT
; Memory layout of the $name case, written by examples/cases/run-all.sh.
X0          EQU 0x0
Y0          EQU 0x4
Z0          EQU 0x8
Z0up        EQU 0xC
NLev        EQU 0x10
Rtab        EQU $rtab
RtabLast    EQU $((4 * n_off - 1))
Levels      EQU $levels
LevelsLast  EQU $((4 * n_lev - 1))
OffsetIndex EQU $index
BcurX       EQU $bcurx
BcurY       EQU $bcury
CodeOrigin  EQU $code
        DATAFILE X0, "initial.csv", 0
        DATAFILE Y0, "initial.csv", 1
        DATAFILE Z0, "initial.csv", 2
        DATAFILE Z0up, "initial.csv", 3
        DATA     NLev, $n_lev
        DATAFILE Rtab, "offsets.csv", 1
        DATAFILE Levels, "levels.csv", 1
        DATAFILE OffsetIndex, "levels.csv", 2
        DY10FILE BcurX, "bcur-x.dy10"
        DY10FILE BcurY, "bcur-y.dy10"
LAYOUT
  "$vepro" asm "$here/../pocketing/pocketing.vasm" -I "$dir" -o "$dir/$name.vbin" -l "$dir/$name.lst"
  "$vepro" run "$dir/$name.vbin" -o "$dir/stream.csv" --safe-z Zup --kernels 1
  "$vepro" plot "$dir/stream.csv" -o "$dir/$name" --png

  base_points=$(($(wc -l <"$dir/base.csv") - 1)) stream_points=$(($(wc -l <"$dir/stream.csv") - 1))
  echo "$name,$base_points,$((base_points * 8)),$((bx + by)),$stream_points,$((stream_points * 12)),$(stat -c %s "$dir/$name.vbin")" >>"$sizes"
done
echo
"$vepro" plot --table "$sizes" | tee "$out/table.txt"
echo
echo "outputs in $out/: <case>/stream.csv (setpoints), <case>/<case>-{top,iso,front}.{svg,png} (plots), table.txt (sizes)"
