#!/usr/bin/env bash
# Batch driver for the five thesis cases: `vepro pocket` for the Rabbit and Flower drawings; for the Sphere, Bottle and Handset the generated XZ base curves -> ΔY10 -> layout -> asm -> run; every stream checked (`vepro check`), G-code, plots, the 3D viewer page, size table.
# Usage: run-all.sh --vepro PATH [--gen-cases PATH] [--out DIR] [--step UM] [case ...]   (cases: rabbit flower sphere bottle handset; default all)
#   --gen-cases: the vepro_gen_cases binary (default: build/release/cases/vepro_gen_cases next to --vepro's build, else on PATH)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
vepro="" gen="" out=out step=100
cases=()
while [ $# -gt 0 ]; do
  case "$1" in
    --vepro) vepro=$2; shift 2 ;;
    --gen-cases) gen=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --step) step=$2; shift 2 ;;
    -h|--help) sed -n 2,4p "$0"; exit 0 ;;
    -*) echo "run-all.sh: error: unknown option $1" >&2; exit 2 ;;
    *) cases+=("$1"); shift ;;
  esac
done
[ -n "$vepro" ] && [ -x "$vepro" ] || { echo "run-all.sh: error: --vepro PATH to the vepro binary is required" >&2; exit 2; }
vepro="$(cd "$(dirname "$vepro")" && pwd)/$(basename "$vepro")"   # the finishing jobs assemble inside their folder
[ ${#cases[@]} -gt 0 ] || cases=(rabbit flower sphere bottle handset)
for name in "${cases[@]}"; do
  case "$name" in
    rabbit|flower|sphere|bottle|handset) ;;
    *) echo "run-all.sh: error: '$name' is not a case (rabbit, flower, sphere, bottle, handset)" >&2; exit 2 ;;
  esac
done
if [ -z "$gen" ]; then
  gen="$(dirname "$vepro")/../cases/vepro_gen_cases"
  [ -x "$gen" ] || gen=$(command -v vepro_gen_cases || true)
fi
[ -n "$gen" ] && [ -x "$gen" ] || { echo "run-all.sh: error: vepro_gen_cases not found next to $vepro or on PATH: give --gen-cases PATH (build target vepro_gen_cases)" >&2; exit 2; }
command -v zstd >/dev/null || { echo "run-all.sh: error: zstd not found (scripts/setup.sh installs it)" >&2; exit 2; }

mkdir -p "$out"
"$gen" -o "$out/data" >/dev/null   # the finishing cases' base curves, offset tables and start positions (docs/design/cases.md)
sizes="$out/sizes.csv"
echo "case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,image_bytes,zstd_bytes" >"$sizes"
machining="$out/machining.csv"   # the pocketing jobs as a machine runs them (scripts/readme-table.sh)
echo "case,tool_changes,g0,nc_lines,minutes" >"$machining"

# Pocketing: `vepro pocket` on the drawing, as a user would on their own (docs/reference/jobs.md): the thesis's tool
# sequences (Table 5-8; each entry DIAMETER:DEPTH cuts to its depth what the earlier ones left, T1 6 mm, T2 4 mm,
# T3 2 mm) at Table 5-7's feed (350 mm/min, which the thesis gives for all moves, so the descents too) and spindle
# (2000 rpm), stock top at Z 20 (Table 5-7's workpiece), climb, ramped entries. Its job folder holds the layout,
# the program, the stream, G-code and plots.
pocket_job() {
  local name=$1 dir=$2 size sequence
  case "$name" in
    rabbit) size=244.1 sequence=6:2.5,4:2.5,2:2.5,2:3.5 ;;
    flower) size=189.4 sequence=6:2,4:2,2:1,2:2.5,4:3.5,2:3.5 ;;
  esac
  "$vepro" pocket "$here/$name/$name.svg" --size "$size" --step "$step" -o "$dir" \
    --sequence "$sequence" --tool 1,2,3 --stock-top 20 --clearance 2 \
    --feed 350 --plunge-feed 350 --spindle 2000
  for view in top iso front; do for ext in svg png; do mv "$dir/job-$view.$ext" "$dir/$name-$view.$ext"; done; done
  mv "$dir/job.vbin" "$dir/$name.vbin"
  mv "$dir/job.lst" "$dir/$name.lst"
  "$vepro" check "$dir/stream.csv" --stock-top 20 --clearance 2 --safe-z 25 --base "$dir/base.csv" --tools 1:6,2:4,3:2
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
  local rtab=64 bcurx=$((64 + 4 * n_pass)) bcurz=$((64 + 4 * n_pass + bx)) code=$((64 + 4 * n_pass + bx + bz))
  # The part's top: the highest base point plus the largest offset; rapids stay 2 mm above it (SCZ).
  top=$(awk -F, 'NR > 1 && (t == "" || $3 > t) { t = $3 } END { print t }' "$dir/base.csv")
  top=$((top + $(awk -F, 'NR > 1 && (m == "" || $2 > m) { m = $2 } END { print (m > 0 ? m : 0) }' "$dir/offsets.csv")))
  clear=$((top + 2000))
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
ZClear          EQU 0x18
LinkMax         EQU 0x1C
Spindle         EQU 0x20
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
        DATA     ZClear, $clear
        DATA     LinkMax, 5000
        DATA     Spindle, 0
        DATAFILE Rtab, "offsets.csv", 1
        DY10FILE BcurX, "bcur-x.dy10"
        DY10FILE BcurZ, "bcur-z.dy10"
LAYOUT
  # Assembled inside the folder under the folder's own names, so the image (its line table names the files)
  # does not depend on where the repository or the output lie.
  cp "$here/../finishing/finishing.vasm" "$dir/job.vasm"
  (cd "$dir" && "$vepro" asm job.vasm -o "$name.vbin" -l "$name.lst")
  "$vepro" run "$dir/$name.vbin" -o "$dir/stream.csv" --kernels 1
  "$vepro" plot "$dir/stream.csv" -o "$dir/$name" --png --title "$name"
  "$vepro" view "$dir/stream.csv" -o "$dir/view.html" --base "$dir/base.csv" --title "$name"
  "$vepro" gcode "$dir/stream.csv" -o "$dir/job.ngc" --feed 1200 --plunge-feed 400 --clearance-z "$(awk "BEGIN { print $clear / 1000 }")"
  # Finishing passes begin with a straight descent onto the profile: the ball end mill cuts at its centre.
  "$vepro" check "$dir/stream.csv" --stock-top "$(awk "BEGIN { print $top / 1000 }")" --clearance 2 --allow-plunge
}

for name in "${cases[@]}"; do
  dir="$out/$name" data="$out/data/$name"
  mkdir -p "$dir"
  echo "== $name: base curves, compress, assemble, run, check, G-code, plot"
  case "$name" in
    rabbit|flower) pocket_job "$name" "$dir" ;;
    *) finishing_layout "$name" "$dir" "$data" ;;
  esac

  # The raw stream the image is measured against: every setpoint as three little-endian int32 (x, y, z).
  echo "   zstd -19 of the raw int32 stream"
  zstd_bytes=$(perl -F, -ane 'print pack("l<3", @F[1 .. 3]) if $. > 1' "$dir/stream.csv" | zstd -19 -q -c | wc -c)
  base_points=$(($(wc -l <"$dir/base.csv") - 1)) stream_points=$(($(wc -l <"$dir/stream.csv") - 1))
  compressed=$(($(stat -c %s "$dir"/bcur-?.dy10 | paste -sd+)))
  echo "$name,$base_points,$((base_points * 8)),$compressed,$stream_points,$((stream_points * 12)),$(stat -c %s "$dir/$name.vbin"),$zstd_bytes" >>"$sizes"
  if [ -f "$dir/summary.txt" ]; then
    # The pocketing job as a machine runs it: tool changes (T n M6), rapid moves and lines of its G-code, the estimated time.
    changes=$(grep -c ' M6' "$dir/job.ngc" || true) g0=$(grep -c '^G0' "$dir/job.ngc" || true) lines=$(wc -l <"$dir/job.ngc")
    minutes=$(sed -n 's/^estimated machining time: \([0-9.]*\) min.*/\1/p' "$dir/summary.txt")
    echo "$name,$changes,$g0,$lines,$minutes" >>"$machining"
  fi
done
echo
"$vepro" plot --table "$sizes" | tee "$out/table.txt"
echo
echo "outputs in $out/: <case>/stream.csv (setpoints), <case>/<case>-{top,iso,front}.{svg,png} (plots), <case>/view.html (3D viewer), table.txt (sizes)"
