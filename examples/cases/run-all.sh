#!/usr/bin/env bash
# Batch driver for the five thesis cases: case data -> ΔY10 base curves -> memory layout -> asm -> run -> plots + size table.
# Usage: run-all.sh --vepro PATH [--out DIR] [--step UM] [case ...]   (cases: rabbit flower sphere bottle handset; default all)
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
[ ${#cases[@]} -gt 0 ] || cases=(rabbit flower sphere bottle handset)
for name in "${cases[@]}"; do
  case "$name" in
    rabbit|flower|sphere|bottle|handset) ;;
    *) echo "run-all.sh: error: '$name' is not a case (rabbit, flower, sphere, bottle, handset)" >&2; exit 2 ;;
  esac
done
gen="$(dirname "$vepro")/../cases/vepro_gen_cases"
[ -x "$gen" ] || { echo "run-all.sh: error: $gen not found (build target vepro_gen_cases)" >&2; exit 2; }
command -v zstd >/dev/null || { echo "run-all.sh: error: zstd not found (scripts/setup.sh installs it)" >&2; exit 2; }

mkdir -p "$out"
"$gen" -o "$out/data" >/dev/null   # offset and level tables, start positions, finishing base curves (docs/cases.md)
sizes="$out/sizes.csv"
echo "case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,image_bytes,zstd_bytes" >"$sizes"

# Pocketing (thesis Table 5-9): the drawing imported at --step, all base sets in one curve register.
pocketing_layout() {
  local name=$1 dir=$2 data=$3 size
  case "$name" in rabbit) size=244.1 ;; flower) size=189.4 ;; esac
  "$vepro" import "$here/$name/$name.svg" --size "$size" --cpm 1000 --step "$step" -o "$dir/base.csv"
  # The curve-register layout the VM loads (docs/vm.md): a row of separator words (INT32_MIN) between
  # sets. `vepro import` already ends each closed set with its first point, which makes GCO treat it
  # as closed.
  awk -F, 'NR == 1 { print "x,y"; next }
           started && $1 != set { print "-2147483648,-2147483648" }
           { started = 1; set = $1; print $2 "," $3 }' "$dir/base.csv" >"$dir/bcur.csv"
  "$vepro" dy10 encode "$dir/bcur.csv" --axis x --order auto -o "$dir/bcur-x.dy10"
  "$vepro" dy10 encode "$dir/bcur.csv" --axis y --order auto -o "$dir/bcur-y.dy10"
  cp "$data/offsets.csv" "$data/levels.csv" "$data/initial.csv" "$dir/"

  local n_off=$(($(wc -l <"$dir/offsets.csv") - 1)) n_lev=$(($(wc -l <"$dir/levels.csv") - 1))
  local bx=$(stat -c %s "$dir/bcur-x.dy10") by=$(stat -c %s "$dir/bcur-y.dy10")
  local rtab=64 levels=$((64 + 4 * n_off)) index=$((64 + 4 * n_off + 4 * n_lev))
  local bcurx=$((index + 4 * n_lev)) bcury=$((index + 4 * n_lev + bx)) code=$((index + 4 * n_lev + bx + by))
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
  program="$here/../pocketing/pocketing.vasm"
}

# Finishing (thesis Table 5-3): the generated XZ base curves, 1000 points each, one after the other in
# one curve register; the first rapid move comes from the start height z0 (5 mm above the part), the
# ones between passes rise to zup.
finishing_layout() {
  local name=$1 dir=$2 data=$3
  cp "$data/base.csv" "$data/offsets.csv" "$data/initial.csv" "$dir/"
  cut -d, -f2,3 "$dir/base.csv" >"$dir/bcur.csv"
  "$vepro" dy10 encode "$dir/bcur.csv" --axis x --order auto -o "$dir/bcur-x.dy10"
  "$vepro" dy10 encode "$dir/bcur.csv" --axis z --order auto -o "$dir/bcur-z.dy10"

  local n_pass=$(($(wc -l <"$dir/offsets.csv") - 1)) n_base=$(($(wc -l <"$dir/base.csv") - 1))
  local bx=$(stat -c %s "$dir/bcur-x.dy10") bz=$(stat -c %s "$dir/bcur-z.dy10")
  local rtab=32 bcurx=$((32 + 4 * n_pass)) bcurz=$((32 + 4 * n_pass + bx)) code=$((32 + 4 * n_pass + bx + bz))
  cat >"$dir/layout.vasm" <<LAYOUT
; Memory layout of the $name case, written by examples/cases/run-all.sh.
CurvePoints     EQU 1000
BaseCurvePoints EQU $n_base
X0              EQU 0x0
Y0              EQU 0x4
Z0              EQU 0x8
DeltaY          EQU 0xC
ZLink           EQU 0x10
NPass           EQU 0x14
Rtab            EQU $rtab
RtabLast        EQU $((4 * n_pass - 1))
BcurX           EQU $bcurx
BcurZ           EQU $bcurz
CodeOrigin      EQU $code
        DATAFILE X0, "initial.csv", 0
        DATAFILE Y0, "initial.csv", 1
        DATAFILE Z0, "initial.csv", 2
        DATAFILE DeltaY, "initial.csv", 3
        DATAFILE ZLink, "initial.csv", 4
        DATA     NPass, $n_pass
        DATAFILE Rtab, "offsets.csv", 1
        DY10FILE BcurX, "bcur-x.dy10"
        DY10FILE BcurZ, "bcur-z.dy10"
LAYOUT
  program="$here/../finishing/finishing.vasm"
}

for name in "${cases[@]}"; do
  dir="$out/$name" data="$out/data/$name"
  mkdir -p "$dir"
  echo "== $name: base curves, compress, assemble, run, plot"
  case "$name" in
    rabbit|flower) pocketing_layout "$name" "$dir" "$data" ;;
    *) finishing_layout "$name" "$dir" "$data" ;;
  esac
  "$vepro" asm "$program" -I "$dir" -o "$dir/$name.vbin" -l "$dir/$name.lst"
  "$vepro" run "$dir/$name.vbin" -o "$dir/stream.csv" --kernels 1
  "$vepro" plot "$dir/stream.csv" -o "$dir/$name" --png

  # The raw stream the image is measured against: every setpoint as three little-endian int32 (x, y, z).
  echo "   zstd -19 of the raw int32 stream"
  zstd_bytes=$(perl -F, -ane 'print pack("l<3", @F[1 .. 3]) if $. > 1' "$dir/stream.csv" | zstd -19 -q -c | wc -c)
  base_points=$(($(wc -l <"$dir/base.csv") - 1)) stream_points=$(($(wc -l <"$dir/stream.csv") - 1))
  compressed=$(($(stat -c %s "$dir"/bcur-?.dy10 | paste -sd+)))
  echo "$name,$base_points,$((base_points * 8)),$compressed,$stream_points,$((stream_points * 12)),$(stat -c %s "$dir/$name.vbin"),$zstd_bytes" >>"$sizes"
done
echo
"$vepro" plot --table "$sizes" | tee "$out/table.txt"
echo
echo "outputs in $out/: <case>/stream.csv (setpoints), <case>/<case>-{top,iso,front}.{svg,png} (plots), table.txt (sizes)"
