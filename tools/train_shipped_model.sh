#!/usr/bin/env bash
# Reproduces models/classifier/lenet_15ch.onnx from scratch (issue 13's recipe; the model card,
# models/classifier/README.md, gives the figures it prints). Seeds 100000.. are training seeds,
# disjoint from development (< 1000) and evaluation (1000..99999) seeds:
#   100000..100023  held-out scenes (every sample, physics and geometric labels) — never trained on
#   100100..100499  training scenes (samples on the background skipped, as --skip-background does)
# Physics labels (sim/physics_label.h) throughout: the geometric label agrees with them too poorly
# to train on (model card, "Labels"). Examples aimed at the six held-out objects never train.
# About 40 min of data with 2 worker processes + ~20 min of training on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/build.sh release >/dev/null
V=./build/release/tools/vgrasp
D=out/training
mkdir -p "$D"
[ -f "$D/test.h5" ] || $V training-data --rounds 24 --per-round 50 --seed 100000 --jobs 2 --out "$D/test.h5"
# Two blocks of 200 rounds (shards a researcher can generate on two machines and pass together).
[ -f "$D/train_a.h5" ] || $V training-data --rounds 200 --per-round 50 --seed 100100 --jobs 2 \
  --skip-background --out "$D/train_a.h5"
[ -f "$D/train_b.h5" ] || $V training-data --rounds 200 --per-round 50 --seed 100300 --jobs 2 \
  --skip-background --out "$D/train_b.h5"
HELD_OUT_OBJECTS="box_long cylinder_thin ball_soft capsule_fat ellipsoid_flat spool"
/usr/bin/python3 tools/train_classifier.py --data "$D/train_a.h5" "$D/train_b.h5" \
  --test-data "$D/test.h5" --label physics --exclude-background \
  --holdout-objects $HELD_OUT_OBJECTS --augment --epochs 6 --seed 0 --out "$D/lenet_15ch.onnx"
cp "$D/lenet_15ch.onnx" models/classifier/lenet_15ch.onnx
