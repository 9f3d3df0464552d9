#!/usr/bin/env bash
# The demo: set-up if needed, build, start usolver-live, replay the bundled real CMU capture at
# real-time rate, show usolver-listen's live status, and stop by itself at the end of the take.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
bin=build/bin
run_dir=$(mktemp -d)
in="ipc://$run_dir/markers.ipc"
out="ipc://$run_dir/poses.ipc"
cleanup() {
  [ -n "${live_pid:-}" ] && kill -INT "$live_pid" 2>/dev/null && wait "$live_pid" 2>/dev/null || true
  rm -rf "$run_dir"
}
trap cleanup EXIT
"$bin/usolver-live" --in "$in" --out "$out" "$@" &
live_pid=$!
"$bin/usolver-listen" --from "$out" --idle 2 &
listen_pid=$!
sleep 1
"$bin/usolver-replay" replay/data/cmu_01_01.c3d --to "$in"
wait "$listen_pid"
