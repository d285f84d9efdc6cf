#!/usr/bin/env bash
# Reproduces models/classifier/lenet_15ch.onnx from scratch: training data from simulation, then
# training. Seeds 100000.. are training seeds, disjoint from development (< 1000) and evaluation
# (1000..99999) seeds. Prints the held-out metrics that models/classifier/README.md records.
# About 20 min (data, 2 worker processes) + 15 min per label type on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/build.sh release >/dev/null
mkdir -p out/training
./build/release/tools/vgrasp training-data --rounds 180 --per-round 50 --seed 100000 --jobs 2 \
  --out out/training/train.h5
for label in physics geometric; do
  /usr/bin/python3 tools/train_classifier.py --data out/training/train.h5 --label "$label" \
    --epochs 10 --augment --seed 0 --out "out/training/lenet_15ch_$label.onnx"
done
cp out/training/lenet_15ch_physics.onnx models/classifier/lenet_15ch.onnx
