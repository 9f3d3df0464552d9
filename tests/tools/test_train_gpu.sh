#!/usr/bin/env bash
# Dry run of scripts/train-gpu.sh on the CPU (issue 19): the one command an accelerator machine
# runs builds the trainer (here: the already configured build folder), trains a tiny network for
# a few steps and leaves the model, curves, log, checkpoint and card.json in one folder.
#   test_train_gpu.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
data="$src/../shared/data"
if [ ! -d "$data/motion" ]; then
  echo "SKIPPED: $data/motion is absent (the shared training data)"
  exit 77
fi
out="$build/train-gpu-dry-run"
rm -rf "$out"
"$src/scripts/train-gpu.sh" --device cpu --minutes 1 --build-dir "$build" --out "$out" --data "$data" -- \
  --d-model 8 --frames 8 --heads 2 --stages 1 --steps 4 --batch 4 --val-every 2 --val-windows 8 --checkpoint-every 2 --threads 2 --seed 3
for f in model.safetensors curves.csv train.log card.json checkpoint/state.json; do
  [ -s "$out/$f" ] || { echo "FAILED: $out/$f is missing or empty"; exit 1; }
done
grep -q '"steps": 4' "$out/card.json" || { echo "FAILED: card.json does not record the 4 steps:"; cat "$out/card.json"; exit 1; }
grep -q '"device": "cpu"' "$out/card.json" || { echo "FAILED: card.json has no device"; exit 1; }
grep -q -- '--fast' "$out/card.json" || { echo "FAILED: the CPU run did not use the fast trainer"; exit 1; }
"$build/bin/usolver-solve" "$src/replay/data/cmu_01_01.c3d" --model "$out/model.safetensors" -o "$out/solved.csv" 2> "$out/solve.log" ||
  { cat "$out/solve.log"; exit 1; }
[ -s "$out/solved.csv" ] || { echo "FAILED: the trained model does not solve a take"; exit 1; }
echo "train-gpu dry run: $(cat "$out/card.json" | tr -d '\n' | cut -c1-300)"
