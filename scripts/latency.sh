#!/usr/bin/env bash
# End-to-end latency: replays the bundled real capture (120 Hz) in a loop at RATE_HZ into
# usolver-live for SECONDS, and prints usolver-listen's JSON summary (poses, dropped, pipeline and
# end-to-end latency p50/p99/max), usolver-live's own --json summary (counters, receive->publish
# p50/p99/p99.9/max) and its resident memory at the start, the end, and its range from the first
# minute on (sampled every 10 s).
# Usage: scripts/latency.sh [RATE_HZ=240] [SECONDS=60] [usolver-live options...]
#   scripts/latency.sh 240 600                    # the shipped streaming model, 10 minutes at 240 Hz
#   scripts/latency.sh 120 60 --solver cluster    # the classical solver at the capture's rate
set -euo pipefail
cd "$(dirname "$0")/.."
rate_hz=${1:-240}
seconds=${2:-60}
shift $(( $# > 2 ? 2 : $# ))
scripts/build.sh > /dev/null
bin=build/bin
run_dir=$(mktemp -d)
in="ipc://$run_dir/markers.ipc"
out="ipc://$run_dir/poses.ipc"
cleanup() {
  for pid in ${replay_pid:-} ${live_pid:-}; do kill -INT "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$run_dir"
}
trap cleanup EXIT
rss_kb() { awk '/VmRSS/ { print $2 }' "/proc/$1/status"; }
"$bin/usolver-live" --in "$in" --out "$out" --json "$@" > "$run_dir/live.json" 2> "$run_dir/live.log" &
live_pid=$!
"$bin/usolver-listen" --from "$out" --json --duration "$seconds" > "$run_dir/summary.json" &
listen_pid=$!
sleep 1
rss_start=$(rss_kb "$live_pid")
"$bin/usolver-replay" replay/data/cmu_01_01.c3d --to "$in" --loop --rate "$(awk -v r="$rate_hz" 'BEGIN { print r / 120 }')" 2> /dev/null &
replay_pid=$!
# Resident memory every 10 s, to show whether it is flat after the first minute.
( while kill -0 "$listen_pid" 2>/dev/null; do sleep 10; rss_kb "$live_pid" >> "$run_dir/rss.txt" 2>/dev/null || true; done ) &
sampler_pid=$!
wait "$listen_pid"
rss_end=$(rss_kb "$live_pid")
kill "$sampler_pid" 2>/dev/null || true
kill -INT "$replay_pid" "$live_pid"
wait "$replay_pid" "$live_pid" 2>/dev/null || true
replay_pid="" live_pid=""
echo "input: replay/data/cmu_01_01.c3d looped at $rate_hz Hz for $seconds s; usolver-live $*"
cat "$run_dir/summary.json"
echo "usolver-live's own summary:"
cat "$run_dir/live.json"
{ grep -h "not keeping up" "$run_dir/live.log" || true; } | tail -1 | sed "s/.*\] //"
echo "usolver-live resident memory: ${rss_start} kB after start-up, ${rss_end} kB at the end"
if [ -f "$run_dir/rss.txt" ]; then
  awk 'NR >= 6 { if (lo == "" || $1 < lo) lo = $1; if ($1 > hi) hi = $1 }
       END { if (NR >= 6) printf "  from 60 s to the end (every 10 s): %d to %d kB\n", lo, hi }' "$run_dir/rss.txt"
fi
