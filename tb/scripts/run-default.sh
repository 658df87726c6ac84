#!/usr/bin/env bash
# The main job from a fresh clone: set-up, build, then the host ranging pipeline on the shipped
# Tsukuba pair, printing where the outputs are.
set -euo pipefail
cd "$(dirname "$0")/../.."
tb/scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
out=out/default
build/release/bin/dm642tb range --left tests/data/middlebury2001/tsukuba/imL.png \
    --right tests/data/middlebury2001/tsukuba/imR.png --out "$out"
echo "outputs: $out/range.json $out/disparity.png"
