#!/usr/bin/env bash
# The main job from a fresh clone: set-up, build, then the testbench on the default scenario
# (traces/default: the paper's complex scene at its parameters on the simulated DM642), and
# where its report is. Exit 1 from dm642tb is a verdict (a check failed), not a script error.
set -euo pipefail
cd "$(dirname "$0")/../.."
tb/scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
out=out/default
rc=0
build/release/bin/dm642tb run traces/default/scenario.yaml --out "$out" || rc=$?
echo "report: $out/report.md ($out/report.json, $out/frames.csv); dm642tb exit code $rc"
[ "$rc" -le 1 ]
