#!/usr/bin/env bash
# The recipe of the shipped classifier (models/classifier/README.md): training data from
# simulation with the fast physics label (sim/physics_label.h: only what the hand can reach
# simulated), the hand pre-shaped as the arm approaches, step IV's clearance tests on
# (--clearance: the candidates the detectors score under `vgrasp experiment --clearance`) and
# 17-channel grasp images (core/grasp_image.h: the paper's 15 and the approach corridor); then
# the LeNet trained on all 17 channels and, on the same examples, on the paper's 15, and a
# PointNet on the same examples' point lists (--channels 4: the same seeds give the same
# candidates and labels), all evaluated on the held-out scenes. `--install` copies the 17-channel model over
# models/classifier/lenet_17ch.onnx.
# Seeds 100000.. are training seeds, disjoint from development (< 1000) and evaluation (1000..99999):
#   100000..100023  held-out scenes (50 random candidates per round) — never trained on
#   100100..100219  training scenes (100 random candidates per round)
# Examples aimed at the six held-out objects never train; they are reported apart.
# About 30 min of data per input with 2 worker processes (1,605 s for the training block) + ~12 min
# of training (the LeNets side by side, one thread each) + the PointNet's.
set -euo pipefail
cd "$(dirname "$0")/.."
install=0
[ "${1:-}" = "--install" ] && install=1
./tools/build.sh release >/dev/null
V=./build/release/tools/vgrasp
D=out/training30
mkdir -p "$D"
# Each block is written atomically; a block already there is reused (delete it to regenerate).
[ -f "$D/test.h5" ] || $V training-data --rounds 24 --per-round 50 --seed 100000 --jobs 2 --clearance --channels 17 --out "$D/test.h5"
[ -f "$D/train_a.h5" ] || $V training-data --rounds 120 --per-round 100 --seed 100100 --jobs 2 --clearance --channels 17 --out "$D/train_a.h5"
[ -f "$D/test_points.h5" ] || $V training-data --rounds 24 --per-round 50 --seed 100000 --jobs 2 --clearance --channels 4 --out "$D/test_points.h5"
[ -f "$D/train_points.h5" ] || $V training-data --rounds 120 --per-round 100 --seed 100100 --jobs 2 --clearance --channels 4 --out "$D/train_points.h5"
HELD_OUT_OBJECTS="box_long cylinder_thin ball_soft capsule_fat ellipsoid_flat spool"
for ch in 15 17; do
  /usr/bin/python3 tools/train_classifier.py --data "$D/train_a.h5" \
    --test-data "$D/test.h5" --label physics --holdout-objects $HELD_OUT_OBJECTS --augment \
    --epochs 4 --seed 0 --channels $ch --threads 1 --out "$D/lenet_${ch}ch.onnx" > "$D/train_${ch}.log" 2>&1 &
done
wait
/usr/bin/python3 tools/train_classifier.py --data "$D/train_points.h5" \
  --test-data "$D/test_points.h5" --label physics --holdout-objects $HELD_OUT_OBJECTS --augment \
  --epochs 30 --seed 0 --channels 4 --threads 2 --out "$D/pointnet_4ch.onnx" > "$D/train_points.log" 2>&1
tail -n 5 "$D/train_15.log" "$D/train_17.log" "$D/train_points.log"
/usr/bin/python3 tools/evaluate_classifier.py --data "$D/test.h5" \
  --model models/classifier/lenet_15ch.onnx "$D/lenet_15ch.onnx" "$D/lenet_17ch.onnx"
/usr/bin/python3 tools/evaluate_classifier.py --data "$D/test_points.h5" --model "$D/pointnet_4ch.onnx"
if [ "$install" = 1 ]; then cp "$D/lenet_17ch.onnx" models/classifier/lenet_17ch.onnx; fi
