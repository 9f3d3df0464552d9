#!/usr/bin/env bash
# Online calibration's share of a saturated machine (issue 29 item 5): the demo (the bundled real
# take at real-time rate into usolver-live: the default solve, each subject's actor calibrated
# online) beside BUSY processes that each want a whole core, once per calibration nice value.
# Prints one row per value: usolver-listen's pipeline latency p50 / p99 / max, poses received,
# frames skipped, the seconds from the stream's first frame to the first actor published, and the
# actors published over the take (a first after 3 s, refits every 10 s).
# Usage: scripts/calibration-share.sh [BUSY=2] [NICE...=19 10 0]
set -euo pipefail
cd "$(dirname "$0")/.."
busy=${1:-2}
shift $(( $# > 0 ? 1 : 0 ))
nices=("$@")
[ ${#nices[@]} -gt 0 ] || nices=(19 10 0)
scripts/build.sh > /dev/null
bin=build/bin
run_dir=$(mktemp -d)
busy_pids=()
cleanup() {
  for pid in "${busy_pids[@]}" ${live_pid:-}; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$run_dir"
}
trap cleanup EXIT
seconds_of_day() { awk -F'[:.]' '{ printf "%.3f\n", $1 * 3600 + $2 * 60 + $3 + ("0." $4) }'; }
echo "$busy busy processes beside the demo, $(nproc) cores; usolver-live --calibration-nice N"
echo
echo "| nice | pipeline p50 / p99 / max (ms) | poses | skipped | first actor after (s) | actors published |"
echo "|---:|---|---:|---:|---:|---:|"
for nice in "${nices[@]}"; do
  busy_pids=()
  for _ in $(seq "$busy"); do
    timeout 120 sh -c 'while :; do :; done' &  # bounded: gone after 2 minutes whatever happens
    busy_pids+=($!)
  done
  in="ipc://$run_dir/markers-$nice.ipc" out="ipc://$run_dir/poses-$nice.ipc"
  "$bin/usolver-live" --in "$in" --out "$out" --calibration-nice "$nice" > /dev/null 2> "$run_dir/live.log" &
  live_pid=$!
  "$bin/usolver-listen" --from "$out" --json --idle 2 > "$run_dir/listen.json" 2> /dev/null &
  listen_pid=$!
  sleep 1
  start=$(date +%H:%M:%S.%N | cut -c1-12 | seconds_of_day)
  "$bin/usolver-replay" replay/data/cmu_01_01.c3d --to "$in" 2> /dev/null
  wait "$listen_pid"
  kill -INT "$live_pid"
  wait "$live_pid" 2> /dev/null || true
  live_pid=""
  for pid in "${busy_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  first=$(grep -m1 "actor calibrated" "$run_dir/live.log" | sed 's/^\[\([0-9:.]*\)\].*/\1/' | seconds_of_day || true)
  after=$([ -n "$first" ] && awk -v a="$first" -v b="$start" 'BEGIN { printf "%.1f", a - b }' || echo "none")
  actors=$(grep -c "actor calibrated" "$run_dir/live.log" || true)
  python3 - "$run_dir/listen.json" "$nice" "$after" "$actors" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
l = s["pipeline_latency_ms"]
print(f"| {sys.argv[2]} | {l['p50']:.2f} / {l['p99']:.2f} / {l['max']:.1f} | {s['frames']} | {s['publisher_skipped']} | {sys.argv[3]} | {sys.argv[4]} |")
EOF
done
