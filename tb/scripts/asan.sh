#!/usr/bin/env bash
# The asan preset (ASan + UBSan, RelWithDebInfo, build/asan): configure, build, ctest.
# Usage: tb/scripts/asan.sh [full|ci]
#   full  every test of the suite (soak excluded, as in the release preset)
#   ci    (default) the subset CI runs, to keep the whole CI under 30 minutes on 2 cores:
#         everything except the long dm642tb-run system tests and the scenario trace runs,
#         which exercise the same code the model and unit tests already cover
#         (docs/reliability.md gives the measured times and the list).
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=${1:-ci}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cmake --preset asan >/dev/null
cmake --build --preset asan
case "$mode" in
    full) ctest --preset asan ;;
    ci) ctest --preset asan -E '^(RunCli|RunReport|RunFaults|SweepCli|CompareCli|.*TraceBaseline|SimpleTraceAccuracy)\.' ;;
    *) echo "asan.sh: expected full or ci, got '$mode'" >&2; exit 2 ;;
esac
