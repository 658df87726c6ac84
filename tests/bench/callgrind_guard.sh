#!/usr/bin/env bash
# Speed guard: callgrind's instruction count of one fixed run against the committed reference
# in tests/bench/guard_reference.txt. Instructions, not time: the same binary and inputs give
# the same count on a loaded or an idle machine, so the guard does not flake. It fails when the
# count moves more than the tolerance either way: up is a slowdown; down means the reference is
# stale and would hide the next slowdown, so it is updated with the command printed below
# (docs/performance.md "Speed guard").
#
# Usage: callgrind_guard.sh REFERENCE_FILE KEY COLLECT CLASS_BINARY EXIT -- COMMAND [ARGS...]
#   KEY           the reference line's first field (with the CPU class as the second)
#   COLLECT       callgrind --toggle-collect pattern: only these functions are counted
#   CLASS_BINARY  prints the CPU class with --cpu-class (guard_pipeline)
#   EXIT          the exit code COMMAND must return (a verdict FAIL of dm642tb run is 1)
#   COMMAND       the run; an argument @WORK@ is replaced by a scratch directory
# Exit 0 pass, 1 fail, 77 skip.
set -euo pipefail
if [[ $# -lt 7 || $6 != -- ]]; then
    echo "usage: callgrind_guard.sh REFERENCE_FILE KEY COLLECT CLASS_BINARY EXIT -- COMMAND..." >&2
    exit 2
fi
reference=$1
name=$2
collect=$3
class_binary=$4
expected_exit=$5
shift 6
if ! command -v valgrind >/dev/null 2>&1; then
    echo "callgrind_guard: valgrind not installed: skipped"
    exit 77
fi
# glibc (memcpy, memset) and OpenCV pick their vector routines from the CPU at run time, so the
# count belongs to a CPU class: each class has its own reference line.
cpu=$("$class_binary" --cpu-class)
key="$name $cpu"
line=$(grep -E "^$key [0-9]+ [0-9.]+$" "$reference" || true)
if [[ -z $line ]]; then
    echo "callgrind_guard: no reference for '$key' in $reference: skipped"
    exit 77
fi
read -r _ _ ref tol <<<"$line"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
command=()
for arg in "$@"; do
    command+=("${arg//@WORK@/$work/out}")
done
status=0
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" --toggle-collect="$collect" \
    "${command[@]}" >"$work/stdout" 2>"$work/log" || status=$?
if [[ $status -ne $expected_exit ]]; then
    echo "callgrind_guard: the run exited $status, expected $expected_exit:" >&2
    tail -n 20 "$work/log" >&2
    exit 1
fi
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
