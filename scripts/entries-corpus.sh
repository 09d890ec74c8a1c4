#!/usr/bin/env bash
# Measures entries on drawings the tests never see: `vepro pocket` (default --entry ramp) on icons of the fetched corpus's
# packages other than mdi (the job tests' package), one tool and a two-tool sequence, and prints each job's plunges into
# material and ramp travel above the material left as a share of its feed path (`vepro check`'s counts), then the worst
# and the totals.
# Usage: scripts/entries-corpus.sh [--vepro PATH] [--corpus DIR] [--out DIR] [--per-package N]
#   defaults: build/release/cli/vepro, build/corpus (scripts/fetch-corpus.sh), build/entries-corpus, 12 icons a package
set -euo pipefail
cd "$(dirname "$0")/.."
vepro=build/release/cli/vepro corpus=build/corpus out=build/entries-corpus per=12
while [ $# -gt 0 ]; do
  case "$1" in
    --vepro) vepro=$2; shift 2 ;;
    --corpus) corpus=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --per-package) per=$2; shift 2 ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) echo "entries-corpus: error: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$vepro" ] || { echo "entries-corpus: error: $vepro is not an executable (build target vepro, or --vepro PATH)" >&2; exit 2; }
[[ "$per" =~ ^[1-9][0-9]*$ ]] || { echo "entries-corpus: error: --per-package wants a positive whole number, not '$per'" >&2; exit 2; }
# Filled icon sets (a stroke-only set pockets its strokes' outlines, slivers a 3 mm tool mostly cannot enter).
folders=(bootstrap-icons/icons fortawesome_fontawesome-free/svgs/solid simple-icons/icons primer_octicons/build/svg
         heroicons/24/solid tabler_icons/icons/filled)
for f in "${folders[@]}"; do
  [ -d "$corpus/$f" ] || { echo "entries-corpus: error: $corpus/$f is missing: run scripts/fetch-corpus.sh $corpus" >&2; exit 2; }
done
mkdir -p "$out"
results="$out/entries.csv"
rm -f "$out/refused.txt"
echo "drawing,tools,entries,plunges,air_mm,feed_mm,air_percent" >"$results"
for f in "${folders[@]}"; do
  mapfile -t files < <(find "$corpus/$f" -maxdepth 1 -name '*.svg' | LC_ALL=C sort)
  [ "$f" = primer_octicons/build/svg ] && mapfile -t files < <(printf '%s\n' "${files[@]}" | grep -- '-24\.svg$')
  [ "$f" = bootstrap-icons/icons ] && mapfile -t files < <(printf '%s\n' "${files[@]}" | grep -- '-fill\.svg$')
  n=${#files[@]} stride=$(( ${#files[@]} / per ))
  [ "$stride" -ge 1 ] || stride=1
  for ((i = stride / 2; i < n && i / stride < per; i += stride)); do
    svg=${files[$i]} name="${f%%/*}/$(basename "${files[$i]}" .svg)"
    for tools in 3 6,3; do
      dir="$out/$(echo "$name" | tr '/' '_')-$tools"
      if ! "$vepro" pocket "$svg" -o "$dir" --size 100 --tool-diameter "$tools" --depth 3 --step-down 1.5 >"$dir.log" 2>&1; then
        echo "$name,${tools//,/+},refused: $(grep -m1 error "$dir.log" || tail -1 "$dir.log")" >>"$out/refused.txt"
        continue
      fi
      # "N setpoints: cutting C mm, rapid R mm, ... E entries, P plunges, entries in air A mm"
      line=$(grep -m1 ' setpoints: cutting ' "$dir.log") || { echo "entries-corpus: error: no check line in $dir.log" >&2; exit 1; }
      feed=$(sed -E 's/.*cutting ([0-9.]+) mm.*/\1/' <<<"$line")
      entries=$(sed -E 's/.* ([0-9]+) entr(y|ies),.*/\1/' <<<"$line")
      plunges=$(sed -E 's/.* ([0-9]+) plunges?,.*/\1/' <<<"$line")
      air=$(sed -E 's/.*entries in air ([0-9.]+) mm.*/\1/' <<<"$line")
      echo "$name,${tools//,/+},$entries,$plunges,$air,$feed,$(awk -v a="$air" -v f="$feed" 'BEGIN { printf "%.2f", (f > 0 ? 100 * a / f : 0) }')" >>"$results"
    done
  done
done
awk -F, 'NR > 1 { jobs++; e += $3; p += $4; a += $5; f += $6; if ($4 > 0) pj++; if ($7 > worst) { worst = $7; wn = $1 " (" $2 ")" } }
  END { printf "%d jobs: %d entries, %d plunges (in %d jobs), entries in air %.1f of %.1f mm feed path (%.2f %%); worst %s %.2f %%\n",
        jobs, e, p, pj, a, f, (f > 0 ? 100 * a / f : 0), wn, worst }' "$results"
[ -f "$out/refused.txt" ] && echo "refused: $(wc -l <"$out/refused.txt") (see $out/refused.txt)"
exit 0
