#!/bin/bash
# Label-agreement measurement for issue 13: the same 24 rounds (seeds 100000..100023, 50 random
# candidates each) labelled two ways: the issue-13 label and the issue-4 one.
set -e
mkdir -p out/issue13
V=./build/release/tools/vgrasp
$V training-data --rounds 24 --per-round 50 --seed 100000 --jobs 2 --out out/issue13/m_v13.h5
$V training-data --rounds 24 --per-round 50 --seed 100000 --jobs 2 --label-v4 --out out/issue13/m_v4.h5
