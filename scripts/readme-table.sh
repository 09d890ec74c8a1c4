#!/usr/bin/env bash
# Prints the README's case tables (markdown) from the sizes.csv that examples/cases/run-all.sh writes, and from the
# machining.csv beside it (the pocketing jobs beside thesis Table 5-7) when it has rows.
# Usage: scripts/readme-table.sh out/sizes.csv   (the README's tables are this output; tests/cases/readme_figures.sh checks them)
set -euo pipefail
[ $# -eq 1 ] && [ -r "$1" ] || { echo "usage: $0 SIZES_CSV (written by examples/cases/run-all.sh)" >&2; exit 2; }
awk -F, '
  function group(n,   s) { s = sprintf("%d", n); while (s ~ /[0-9][0-9][0-9][0-9]/) sub(/[0-9][0-9][0-9](,|$)/, ",&", s); return s }
  NR == 1 { next }
  { k = NR - 1; name[k] = $1; base[k] = $2; dy[k] = $4; sp[k] = $5; raw[k] = $6; img[k] = $7; zs[k] = $8; n = k }
  END {
    row("", name, 0); print "|---" dashes()
    row("commands in base curves", base, 1); row("ΔY10 base curves (bytes)", dy, 1)
    row("setpoints in the tool trajectory", sp, 1); row("raw int32 stream (bytes)", raw, 1)
    row("zstd -19 of the stream (bytes)", zs, 1); row("VEPRO image (bytes)", img, 1)
    line = "| image / stream"; for (k = 1; k <= n; ++k) line = line sprintf(" | %.3f %%", 100 * img[k] / raw[k]); print line " |"
  }
  function dashes(   s, k) { s = ""; for (k = 1; k <= n; ++k) s = s "|---:"; return s "|" }
  function row(label, v, numeric,   line, k) {
    line = "| " label; for (k = 1; k <= n; ++k) line = line " | " (numeric ? group(v[k]) : v[k]); print line " |"
  }' "$1"
machining="$(dirname "$1")/machining.csv"
[ -r "$machining" ] && [ "$(wc -l <"$machining")" -gt 1 ] || exit 0
echo
# Thesis Table 5-7: the jobs as the thesis machined them (HSM Express' NC files on the Sinumerik 802D).
awk -F, '
  function group(n,   s) { s = sprintf("%d", n); while (s ~ /[0-9][0-9][0-9][0-9]/) sub(/[0-9][0-9][0-9](,|$)/, ",&", s); return s }
  BEGIN {
    thesis["rabbit", "changes"] = 3; thesis["rabbit", "g0"] = 125; thesis["rabbit", "lines"] = 117123; thesis["rabbit", "minutes"] = 320
    thesis["flower", "changes"] = 5; thesis["flower", "g0"] = 324; thesis["flower", "lines"] = 191626; thesis["flower", "minutes"] = 420
  }
  NR == 1 { next }
  { k = NR - 1; name[k] = $1; changes[k] = $2; g0[k] = $3; lines[k] = $4; minutes[k] = $5; n = k }
  END {
    line = "| (thesis Table 5-7 in brackets)"; dashes = "|---"
    for (k = 1; k <= n; ++k) { line = line " | " name[k]; dashes = dashes "|---:" }
    print line " |"; print dashes "|"
    row("tool changes (T n M6)", changes, "changes", "%d"); row("G0 moves", g0, "g0", "%d")
    row("NC lines", lines, "lines", "%d"); row("estimated machining time (min)", minutes, "minutes", "%.1f")
  }
  function row(label, v, key, format,   line, k, t) {
    line = "| " label
    for (k = 1; k <= n; ++k) {
      t = ((name[k], key) in thesis) ? " (" group(thesis[name[k], key]) ")" : ""
      line = line " | " (format == "%d" ? group(v[k]) : sprintf(format, v[k])) t
    }
    print line " |"
  }' "$machining"
