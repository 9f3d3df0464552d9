#!/usr/bin/env bash
# Scale-out load test (issue 21): SUBJECTS copies of the bundled real capture at 240 Hz (the
# 120 Hz take replayed at twice real time), solved live by 1, 2, ... usolver-live workers sharded
# by subject name behind usolver-proxy, received by one usolver-listen. Prints one markdown row per
# worker count: frames sent, poses received, skipped, receive->publish latency in the workers,
# pipeline latency at the listener, the workers' CPU, and the actors online calibration published.
# Usage: scripts/load-test.sh [subjects=8] ["worker counts"="1 2 4"] [--model M or other usolver-live flags...]
set -euo pipefail
cd "$(dirname "$0")/.."
subjects=${1:-8}
counts=${2:-1 2 4}
shift $(( $# < 2 ? $# : 2 ))
bin=build/bin
capture=replay/data/cmu_01_01.c3d
run_dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$run_dir"' EXIT
echo "| workers | frames sent | poses received | skipped | worker p99 (ms) | listener p50 / p99 (ms) | worker CPU (s each) | wall (s) | actors published |"
echo "|---|---|---|---|---|---|---|---|---|"
for workers in $counts; do
  d="$run_dir/$workers"
  mkdir -p "$d"
  in="ipc://$d/in.ipc" mid="ipc://$d/workers.ipc" out="ipc://$d/out.ipc"
  "$bin/usolver-proxy" --workers "$mid" --out "$out" 2>"$d/proxy.err" &
  proxy=$!
  live=()
  for ((i = 0; i < workers; i++)); do
    "$bin/usolver-live" --in "$in" --out "$mid" --out-connect --shard "$i/$workers" --json "$@" >"$d/live$i.json" 2>"$d/live$i.err" &
    live+=($!)
  done
  "$bin/usolver-listen" --from "$out" --json --idle 3 >"$d/listen.json" 2>"$d/listen.err" &
  listen=$!
  sleep 3  # models loaded, sockets connected
  start=$(date +%s.%N)
  "$bin/usolver-replay" "$capture" --to "$in" --rate 2 --subjects "$subjects" 2>"$d/replay.err"
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  wait "$listen"
  kill -INT "${live[@]}"
  wait "${live[@]}"
  kill -INT "$proxy"
  wait "$proxy"
  sent=$(grep -o 'sent [0-9]*' "$d/replay.err" | grep -o '[0-9]*')
  actors=$(cat "$d"/live*.err | grep -c "actor calibrated" || true)  # online calibration's, over every subject
  jq -s --arg w "$workers" --arg sent "$sent" --arg wall "$wall" --arg actors "$actors" --slurpfile l "$d/listen.json" -r '
    "| \($w) | \($sent) | \($l[0].frames) | \(map(.skipped) | add) | \(map(.latency_ms.p99 * 100 | round / 100) | join(" / ")) | " +
    "\($l[0].pipeline_latency_ms.p50 * 100 | round / 100) / \($l[0].pipeline_latency_ms.p99 * 100 | round / 100) | " +
    "\(map(.cpu_s * 10 | round / 10) | join(" / ")) | \($wall | tonumber * 10 | round / 10) | \($actors) |"' "$d"/live*.json
done
