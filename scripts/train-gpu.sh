#!/usr/bin/env bash
# One command on an accelerator machine: build the trainer against the PyTorch found there (its
# bundled LibTorch and CMake config; nothing downloaded), train for a number of minutes with
# checkpoints, and leave everything to bring back in one folder (the model, its curves, the log,
# the checkpoint and card.json with the model card's fields). Rerunning it resumes.
#
#   scripts/train-gpu.sh --out DIR [--minutes M] [--device cuda|cpu] [--build-dir B] [--headers H]
#                        [--data D] [-- usolver-train flags: --d-model 32 --causal ...]
#
# The machine needs CMake, a C++ compiler and PyTorch. Header-only dependencies come from the
# system, or from H: a folder made on a Debian machine by scripts/trainer_headers.sh (default:
# build-trainer-headers when it exists). The training data is --data (default ../shared/data).
# A build folder that is already configured (e.g. build/ here) is built as it is, which is how
# the test suite dry-runs this script on the CPU (--device cpu, under a minute).
set -euo pipefail
cd "$(dirname "$0")/.."
out="" minutes=10 device=cuda build_dir=build-trainer headers="" data=../shared/data
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --minutes) minutes=$2; shift 2 ;;
    --device) device=$2; shift 2 ;;
    --build-dir) build_dir=$2; shift 2 ;;
    --headers) headers=$2; shift 2 ;;
    --data) data=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "train-gpu: unknown argument '$1' (usolver-train's own flags go after --)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { echo "train-gpu: --out DIR is required" >&2; exit 2; }
[ -d "$data/motion" ] || { echo "train-gpu: no training data at $data/motion (--data)" >&2; exit 3; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
log="$out/train.log"

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  prefix=""
  if [ "$device" = cuda ] || python3 -c 'import torch' 2>/dev/null; then
    prefix=$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)') ||
      { echo "train-gpu: no PyTorch here (python3 -c 'import torch' failed)" >&2; exit 3; }
  fi
  [ -z "$headers" ] && [ -d build-trainer-headers ] && headers=$PWD/build-trainer-headers
  echo "train-gpu: configuring $build_dir (trainer only${prefix:+, LibTorch from $prefix}${headers:+, headers from $headers})"
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DUSOLVER_TRAINER_ONLY=ON \
    ${headers:+-DUSOLVER_HEADER_DIR="$headers"} ${prefix:+-DCMAKE_PREFIX_PATH="$prefix"} > "$out/configure.log" ||
    { tail -20 "$out/configure.log"; exit 1; }
fi
echo "train-gpu: building usolver-train in $build_dir"
cmake --build "$build_dir" -j"$(nproc)" --target usolver-train > "$out/build.log" 2>&1 || { tail -30 "$out/build.log"; exit 1; }
trainer="$build_dir/bin/usolver-train"

fast=()
[ "$device" = cpu ] && fast=(--fast)  # the CPU's fast trainer; give --threads after --
command=("$trainer" -o "$out/model.safetensors" --data "$data" --device "$device" --minutes "$minutes"
         --checkpoint "$out/checkpoint" --resume --csv "$out/curves.csv" "${fast[@]}" "$@")
echo "train-gpu: ${command[*]}"
start=$(date +%s)
"${command[@]}" 2>&1 | tee "$log"
seconds=$(( $(date +%s) - start ))

# The model card's fields: what ran, where, for how long, and where the curves ended.
gpu=$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1 || true)
last_val=$(awk -F, 'NR > 1 && $8 != "" { line = $0 } END { print line }' "$out/curves.csv")
IFS=, read -r step windows epoch lr loss l1 lacc val_mpjpe val_mpjre elapsed <<< "${last_val:-,,,,,,,,,}"
cat > "$out/card.json" <<EOF
{
  "command": "$(printf '%s ' "${command[@]}" | sed 's/"/\\"/g; s/ $//')",
  "device": "$device",
  "machine": "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores${gpu:+, $gpu}",
  "minutes_asked": $minutes,
  "seconds_this_run": $seconds,
  "steps": ${step:-0},
  "windows": ${windows:-0},
  "val_mpjpe_mm": ${val_mpjpe:-null},
  "val_mpjre_deg": ${val_mpjre:-null},
  "files": ["model.safetensors", "curves.csv", "train.log", "checkpoint/"]
}
EOF
echo "train-gpu: done in ${seconds} s; bring back $out (model.safetensors, curves.csv, card.json, train.log)"
