#!/usr/bin/env bash
# The one command after a deliberate model, firmware or trace change (docs/regression.md):
# runs every shipped trace (traces/*/scenario.yaml) and stores its report.json, without the
# "host" section (wall-clock figures, the only part that differs between two runs), as
# traces/<name>/baseline.json. `dm642tb compare` and the system test system_baselines compare
# new runs against these files.
#
# usage: tb/scripts/update-baselines.sh [DM642TB_BINARY]   (default build/release/bin/dm642tb)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/release/bin/dm642tb}
if [ ! -x "$bin" ]; then
    echo "update-baselines: no dm642tb at $bin (build it: cmake --workflow --preset release," \
        "or pass the binary)" >&2
    exit 2
fi
command -v jq >/dev/null || { echo "update-baselines: needs jq (tb/scripts/setup.sh)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scenario in traces/*/scenario.yaml; do
    dir=$(dirname "$scenario")
    name=$(basename "$dir")
    # Relative paths, run from the repository root, so the baseline names the trace's files as
    # a checkout does (compare matches them against absolute paths too).
    rc=0
    "$bin" run "$scenario" --out "$tmp/$name" >"$tmp/$name.out" 2>"$tmp/$name.err" || rc=$?
    # Exit 1 is a verdict (a check failed; traces/overload is built to fail), not an error.
    if [ "$rc" -gt 1 ] || [ ! -f "$tmp/$name/report.json" ]; then
        cat "$tmp/$name.err" >&2
        echo "update-baselines: $scenario: dm642tb run exited $rc; $dir/baseline.json kept" >&2
        exit 2
    fi
    # Written next to the target and renamed, so an interrupted update leaves the old file.
    jq --indent 2 'del(.host)' "$tmp/$name/report.json" >"$dir/baseline.json.tmp.$$"
    mv "$dir/baseline.json.tmp.$$" "$dir/baseline.json"
    echo "update-baselines: $dir/baseline.json (run exit code $rc," \
        "$(jq -r '.summary | "\(.frames) frames, mean \(.frame_time_ms.mean) ms"' "$dir/baseline.json"))"
done
