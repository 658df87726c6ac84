#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (separate build dir, -DDM642_FUZZ=ON) and fuzzes
# each for a share of a total time budget. Usage: tb/scripts/fuzz.sh [TOTAL_SECONDS] [TARGET...]
#   TOTAL_SECONDS  default 60 (CI): fuzzing time in all, TOTAL_SECONDS / targets for each;
#                  docs/reliability.md gives the longer run.
#   TARGET         calibration_yaml middlebury_calib scenario traffic_csv bt656 (default: all)
# libFuzzer runs one process per target on one core, so DM642_FUZZ_JOBS targets (default: the
# number of cores) fuzz at once: on 2 cores the 60 s of CI take ~36 s of wall time.
# The corpus grows in build/fuzz/corpus/<target> (seeded from tests/unit/fuzz/corpus/<target>);
# a finding is written to build/fuzz/artifacts/<target>/ and the script exits 1. A finding
# becomes a regression input: copy it to tests/unit/fuzz/regressions/<target>/, fix the code.
set -euo pipefail
cd "$(dirname "$0")/../.."
total=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(calibration_yaml middlebury_calib scenario traffic_csv bt656)
build=${DM642_FUZZ_BUILD:-build/fuzz}
command -v clang++-14 >/dev/null || { echo "fuzz: clang++-14 missing (tb/scripts/setup.sh)" >&2; exit 2; }

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_COMPILER=clang++-14 -DDM642_FUZZ=ON -DDM642_BUILD_BENCHMARKS=OFF \
        "${launcher[@]}" >/dev/null
fi
if ! ninja -C "$build" -j2 "${targets[@]/#/fuzz_}" >"$build/build.log" 2>&1; then
    grep -E 'error|FAILED' "$build/build.log" | head -20 >&2
    echo "fuzz: build failed (log $build/build.log)" >&2
    exit 3
fi

per=$(( total / ${#targets[@]} ))
[ "$per" -lt 1 ] && per=1
jobs=${DM642_FUZZ_JOBS:-$(nproc)}
[ "$jobs" -ge 1 ] 2>/dev/null || { echo "fuzz: DM642_FUZZ_JOBS must be a positive integer, got '$jobs'" >&2; exit 2; }

# One target: fuzz, then write its one-line summary to $build/fuzz_<target>.result (printed in
# target order once all are done, so parallel runs do not interleave their output).
fuzz_one() {
    local t=$1
    local corpus="$build/corpus/$t"
    local artifacts="$build/artifacts/$t"
    local log="$build/fuzz_$t.log"
    local result="$build/fuzz_$t.result"
    mkdir -p "$corpus" "$artifacts"
    cp -n tests/unit/fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
    # Regression inputs are replayed first: libFuzzer runs every file of every corpus dir.
    local seeds=("$corpus")
    [ -d "tests/unit/fuzz/regressions/$t" ] && seeds+=("tests/unit/fuzz/regressions/$t")
    # A slow input (> 10 s) is a finding too: the CLI must never hang. Leaks are findings.
    local verdict=ok
    "$build/bin/fuzz_$t" -max_total_time="$per" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$artifacts/" "${seeds[@]}" >"$log" 2>&1 ||
        verdict=FINDING
    local runs speed cov
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
    speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
    {
        echo "fuzz $t: $verdict, ${per} s, $runs runs, $speed exec/s, coverage $cov (log $log)"
        [ "$verdict" = ok ] || grep -m3 -E 'ERROR|SUMMARY|Test unit written' "$log" || true
    } >"$result"
}

rm -f "$build"/fuzz_*.result
running=0
for t in "${targets[@]}"; do
    if [ "$running" -ge "$jobs" ]; then
        wait -n || true
        running=$((running - 1))
    fi
    fuzz_one "$t" &
    running=$((running + 1))
done
wait

status=0
for t in "${targets[@]}"; do
    result="$build/fuzz_$t.result"
    if [ ! -s "$result" ]; then
        echo "fuzz $t: no result (the fuzzing job died; log $build/fuzz_$t.log)" >&2
        status=1
        continue
    fi
    head -1 "$result"
    if ! head -1 "$result" | grep -q ": ok,"; then
        tail -n +2 "$result" >&2
        status=1
    fi
done
exit $status
