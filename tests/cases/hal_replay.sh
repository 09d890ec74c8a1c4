#!/bin/bash
# Replays the `vepro run --format hal` stream of tests/cases/hal_replay.vasm through LinuxCNC HAL (streamer -> sampler
# on a 1 kHz thread under halrun) and checks that every sample comes back once, in order, unchanged.
# Usage: hal_replay.sh VEPRO_EXECUTABLE WORK_DIR   (exit 0 pass, 1 fail, 77 skip)
set -euo pipefail

(( $# == 2 )) || { echo "usage: hal_replay.sh VEPRO_EXECUTABLE WORK_DIR" >&2; exit 2; }
readonly vepro=$1 work_root=$2
readonly source_dir=$(cd "$(dirname "$0")" && pwd)
readonly skip=77

fail() { echo "hal_replay: FAIL: $*" >&2; exit 1; }
skip_test() { echo "hal_replay: SKIP: $*" >&2; exit $skip; }

command -v halrun >/dev/null || skip_test "halrun not found (install linuxcnc-uspace)"
# uspace rtapi_app refuses root: as root, run HAL as nobody.
as_hal_user=()
if [[ $(id -u) == 0 ]]; then
  id nobody >/dev/null 2>&1 && command -v setpriv >/dev/null || skip_test "running as root without user nobody or setpriv"
  as_hal_user=(setpriv --reuid=nobody --regid="$(id -gn nobody)" --clear-groups)
fi

mkdir -p "$work_root"
work=$(mktemp -d "$work_root/hal_replay.XXXXXX")
chmod 0777 "$work"  # the HAL user writes the sampled rows and rtapi_app's FIFO (in HOME) here
# Every HAL command runs as the HAL user with HOME in the work dir, where rtapi_app binds $HOME/.rtapi_fifo.
as_hal_user+=(env HOME="$work")
hal_started=false
# halrun -U stops rtapi_app and frees HAL's shared memory, which a killed halrun leaves behind; only after our own
# halrun, never someone else's session.
cleanup() {
  if $hal_started; then timeout -k 5 30 "${as_hal_user[@]}" halrun -U >/dev/null 2>&1 || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# HAL keeps one instance per machine (fixed shared-memory keys): a live rtapi_app of someone else is not ours to stop.
others=$( (ps -C rtapi_app -o pid=,stat= || true) | awk '$2 !~ /^Z/ { printf "%s ", $1 }')  # zombies hold nothing
[[ -z $others ]] || skip_test "another LinuxCNC HAL session is running (rtapi_app pid $others; a leftover one is stopped by halrun -U as its user)"

"$vepro" asm "$source_dir/hal_replay.vasm" -o "$work/replay.vbin" || fail "vepro asm failed"
"$vepro" run "$work/replay.vbin" -o "$work/input.txt" --format hal 2>"$work/run.log" || fail "vepro run failed: $(cat "$work/run.log")"
rows=$(wc -l <"$work/input.txt")
(( rows > 1000 )) || fail "the program wrote only $rows setpoints"
# One `f` per axis, then the PLC word (u), rapid (b) and the event (s): periph::hal_config, docs/reference/formats.md.
axes=$(( $(head -n 1 "$work/input.txt" | wc -w) - 3 ))
cfg="$(printf 'f%.0s' $(seq "$axes"))ubs"
columns=$(( axes + 3 ))

# The sampler records only on periods where the streamer delivered a fresh sample (enable = not empty); threads
# run their functions in addf order, so the sampler sees the streamer's output of the same period.
{
  echo "loadrt threads name1=replay period1=1000000"
  echo "loadrt streamer depth=4096 cfg=$cfg"
  echo "loadrt sampler depth=4096 cfg=$cfg"
  echo "loadrt not"
  echo "addf streamer.0 replay"
  echo "addf not.0 replay"
  echo "addf sampler.0 replay"
  for ((k = 0; k < columns; ++k)); do echo "net column$k streamer.0.pin.$k sampler.0.pin.$k"; done
  echo "net streamer-empty streamer.0.empty not.0.in"
  echo "net fresh-sample not.0.out sampler.0.enable"
  echo "start"
  # halrun tears HAL down when this file ends, so the feeding and collecting happen inside it.
  echo "loadusr -w bash $work/feed.sh"
} >"$work/replay.hal"

# The collector starts before the feeder so that no sample waits in the sampler FIFO unread; both read/write files,
# never the test's stdin (closed or shared under ctest). halsampler -n exits after exactly N rows.
cat >"$work/feed.sh" <<EOF
halsampler -n $rows >"$work/sampled.txt" 2>"$work/sampler.log" </dev/null &
collector=\$!
halstreamer <"$work/input.txt" >"$work/streamer.log" 2>&1
wait \$collector
EOF

# The stream plays at 1 kHz (rows/1000 s) on a loaded machine; the margin covers startup and slow periods.
limit=$(( rows / 1000 * 4 + 60 ))
start_time=$SECONDS
status=0
hal_started=true
timeout -k 10 "$limit" "${as_hal_user[@]}" halrun -f "$work/replay.hal" \
  </dev/null >"$work/halrun.log" 2>&1 || status=$?
elapsed=$(( SECONDS - start_time ))
if grep -q "Realtime already running" "$work/halrun.log"; then
  hal_started=false  # someone else's session started between the check above and ours: leave it alone
  skip_test "another LinuxCNC HAL session is running: $(cat "$work/halrun.log")"
fi
if (( status == 124 || status == 137 )); then
  fail "no complete replay within $limit s: $(wc -l <"$work/sampled.txt" 2>/dev/null || echo 0) of $rows rows sampled; halrun log:
$(cat "$work/halrun.log")"
fi
(( status == 0 )) || fail "halrun exited with $status: $(cat "$work/halrun.log" "$work/sampler.log" "$work/streamer.log" 2>/dev/null)"

# halsampler prints floats as %f; both sides are compared as numbers, column by column.
normalize() { awk -v n="$columns" '{ if (NF != n) { print "bad row " NR ": " $0; next } line = $1 + 0;
  for (i = 2; i <= NF; ++i) line = line " " ($i + 0); print line }' "$1"; }
normalize "$work/input.txt" >"$work/expected.norm"
normalize "$work/sampled.txt" >"$work/sampled.norm"
sampled=$(wc -l <"$work/sampled.txt")
if ! cmp -s "$work/expected.norm" "$work/sampled.norm"; then
  fail "$sampled of $rows rows sampled, differing from the input; first differences (< input, > sampled):
$(diff "$work/expected.norm" "$work/sampled.norm" | head -n 10)"
fi
echo "hal_replay: PASS: $rows samples (cfg=$cfg) replayed at 1 kHz came back identical in $elapsed s"
