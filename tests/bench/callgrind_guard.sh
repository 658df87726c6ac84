#!/usr/bin/env bash
# Speed guard: callgrind's instruction count of one fixed pipeline run (guard_pipeline PAIR)
# against the committed reference in tests/bench/guard_reference.txt. Instructions, not time:
# the same binary and inputs give the same count on a loaded or an idle machine, so the guard
# does not flake. It fails when the count moves more than the tolerance either way: up is a
# slowdown; down means the reference is stale and would hide the next slowdown, so it is
# updated with the command printed below (docs/performance.md "Speed guard").
# Usage: callgrind_guard.sh GUARD_BINARY REFERENCE_FILE [PAIR [MODE]] (MODE pipeline or
# portable, see guard_pipeline.cpp). Exit 0 pass, 1 fail, 77 skip.
set -euo pipefail
guard=$1
reference=$2
pair=${3:-tsukuba}
mode=${4:-pipeline}
if ! command -v valgrind >/dev/null 2>&1; then
    echo "callgrind_guard: valgrind not installed: skipped"
    exit 77
fi
# glibc (memcpy, memset) and OpenCV pick their vector routines from the CPU at run time, so the
# count belongs to a CPU class: each class has its own reference line.
cpu=$("$guard" --cpu-class)
key="$pair"
[[ $mode == pipeline ]] || key="$pair-$mode"
key="$key $cpu"
line=$(grep -E "^$key [0-9]+ [0-9.]+$" "$reference" || true)
if [[ -z $line ]]; then
    echo "callgrind_guard: no reference for '$key' in $reference: skipped"
    exit 77
fi
read -r _ _ ref tol <<<"$line"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" --toggle-collect='*measured_run*' \
    "$guard" "$pair" "$mode" >"$work/stdout" 2>"$work/log"
count=$(sed -n 's/^==[0-9]*== Collected : \([0-9]*\)$/\1/p' "$work/log")
if [[ -z $count ]]; then
    echo "callgrind_guard: no instruction count in valgrind's output:" >&2
    cat "$work/log" >&2
    exit 1
fi
delta=$(awk -v c="$count" -v r="$ref" 'BEGIN { printf "%+.2f", 100 * (c - r) / r }')
echo "callgrind_guard: $key: $count instructions, reference $ref ($delta%, tolerance $tol%)"
if awk -v d="$delta" -v t="$tol" 'BEGIN { exit !(d > t || d < -t) }'; then
    echo "callgrind_guard: FAIL: outside the tolerance. If the change is intended, set the" \
        "reference: sed -i 's/^$key [0-9]*/$key $count/' $reference" >&2
    exit 1
fi
