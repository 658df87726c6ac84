#!/usr/bin/env bash
# The asan preset (ASan + UBSan, RelWithDebInfo, build/asan): configure, build, ctest.
# Usage: tb/scripts/asan.sh [full|ci]
#   full  every test of the suite (soak excluded, as in the release preset)
#   ci    (default) the subset CI runs, to keep the whole CI under 30 minutes on 2 cores:
#         the unit tier (tests/unit: kernels, parsers, scenario loader, fuzz replays, cost
#         model, compare, sweep design, trace writers) and the model tier (tests/models: every
#         SystemC model and the firmware on the assembled board), built alone (targets
#         unit_tests, model_tests) and run by label. The system tier (dm642tb end to end)
#         needs the whole build, which does not fit beside the release build in CI's budget,
#         so it runs under ASan with `full` (docs/reliability.md has the times).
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
        cmake --build --preset asan --target unit_tests model_tests
        ctest --preset asan -L "^(unit|models)$"
        ;;
    *) echo "asan.sh: expected full or ci, got '$mode'" >&2; exit 2 ;;
esac
