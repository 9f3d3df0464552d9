#!/usr/bin/env bash
# Trains the paper's Table 5 ablations and the unablated reference at one equal budget: the shipped
# usolver-cmu41 configuration (d_model 32, 4 heads, L = 2, T = 32, batch 32, seed 1, one LibTorch
# thread each), STEPS optimiser steps of 32 windows. Two queues run side by side, each pinned to one
# core; joint-2d (attention over all T x N tokens) costs as much as the other seven together, so it
# has a queue of its own. Writes OUT_DIR/<name>.safetensors and OUT_DIR/<name>.curves.csv; a run that was
# stopped resumes from OUT_DIR/ckpt-<name>. Usage: scripts/train-ablations.sh OUT_DIR [STEPS=1000]
set -euo pipefail
cd "$(dirname "$0")/.."
out_dir=${1:?usage: scripts/train-ablations.sh OUT_DIR [STEPS]}
steps=${2:-1000}
mkdir -p "$out_dir"
scripts/build.sh > /dev/null

# name -> the flags that make it (reference: U-Solver itself at this budget)
flags_of() {
  case $1 in
    reference) echo "" ;;
    no-acc) echo "--acc-weight 0" ;;
    *) echo "--ablation $1" ;;
  esac
}

train() {  # core name
  local core=$1 name=$2
  local pin=()
  if command -v taskset > /dev/null && (( $(nproc) > core )); then pin=(taskset -c "$core"); fi
  # $(flags_of ...) unquoted on purpose: the flags split into words
  "${pin[@]}" build/bin/usolver-train -o "$out_dir/$name.safetensors" \
    --checkpoint "$out_dir/ckpt-$name" --resume --checkpoint-every 100 \
    --d-model 32 --frames 32 --heads 4 --stages 2 --batch 32 --steps "$steps" \
    --val-every 100 --val-windows 128 --threads 1 --seed 1 \
    --csv "$out_dir/$name.curves.csv" $(flags_of "$name") > "$out_dir/$name.log" 2>&1
  echo "$(date +%T) $name done"
}

queue() {  # core names...
  local core=$1
  shift
  for name in "$@"; do train "$core" "$name"; done
}

queue 0 joint-2d &
queue 1 reference no-man no-spatial no-temporal tcn-man quaternion no-acc &
wait
