#!/usr/bin/env bash
# The asan preset (ASan + UBSan, RelWithDebInfo, build/asan): configure, build, ctest.
# Usage: tb/scripts/asan.sh [full|ci]
#   full  every test of the suite (soak excluded, as in the release preset)
#   ci    (default) the subset CI runs, to keep the whole CI under 30 minutes on 2 cores:
#         the unit tier (tests/unit: kernels, parsers, scenario loader, fuzz replays, cost
#         model, compare, sweep design, trace writers), built alone (target unit_tests) and run
#         by label. The whole asan build alone took over 20 minutes on 2 cores, so the model
#         and system tiers run under ASan only with `full` (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=${1:-ci}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cmake --preset asan >/dev/null
case "$mode" in
    full)
        cmake --build --preset asan
        ctest --preset asan
        ;;
    ci)
        cmake --build --preset asan --target unit_tests
        ctest --preset asan -L unit
        ;;
    *) echo "asan.sh: expected full or ci, got '$mode'" >&2; exit 2 ;;
esac
