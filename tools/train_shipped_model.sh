#!/usr/bin/env bash
# The classifier recipe of issue 13 (models/classifier/README.md, "Issue 13"): training data from
# simulation with the attempt-like physics label, the hand pre-shaped as the arm approaches
# (sim/hand_frame.h) and step IV's clearance tests on (--clearance: the candidates the detectors
# score under `vgrasp experiment --clearance`), then training; prints the held-out figures the
# model card records. `--install` copies the model over models/classifier/lenet_15ch.onnx.
# Seeds 100000.. are training seeds, disjoint from development (< 1000) and evaluation (1000..99999):
#   100000..100023  held-out scenes (every sample, 50 per round) — never trained on
#   100100..100249  training scenes (80 random samples per round)
# Physics labels throughout (the geometric label agrees with them too poorly to train on).
# Examples aimed at the six held-out objects never train; they are reported apart.
# About 65 min of data with 2 worker processes (3,514 s for the training block) + ~12 min of
# training on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
install=0
[ "${1:-}" = "--install" ] && install=1
./tools/build.sh release >/dev/null
V=./build/release/tools/vgrasp
D=out/training13
mkdir -p "$D"
# Each block is written atomically; a block already there is reused (delete it to regenerate).
[ -f "$D/test.h5" ] || $V training-data --rounds 24 --per-round 50 --seed 100000 --jobs 2 --clearance --out "$D/test.h5"
[ -f "$D/train_a.h5" ] || $V training-data --rounds 150 --per-round 80 --seed 100100 --jobs 2 --clearance --out "$D/train_a.h5"
HELD_OUT_OBJECTS="box_long cylinder_thin ball_soft capsule_fat ellipsoid_flat spool"
/usr/bin/python3 tools/train_classifier.py --data "$D/train_a.h5" \
  --test-data "$D/test.h5" --label physics --holdout-objects $HELD_OUT_OBJECTS --augment \
  --epochs 4 --seed 0 --out "$D/lenet_15ch.onnx"
/usr/bin/python3 tools/evaluate_classifier.py --data "$D/test.h5" --model "$D/lenet_15ch.onnx"
if [ "$install" = 1 ]; then cp "$D/lenet_15ch.onnx" models/classifier/lenet_15ch.onnx; fi
