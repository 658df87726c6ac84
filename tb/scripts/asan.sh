#!/usr/bin/env bash
# The asan preset (ASan + UBSan, RelWithDebInfo, build/asan): configure, build, ctest.
# Usage: tb/scripts/asan.sh [full|models]
#   full  (default; what CI runs) every test of the suite, soak excluded as in the release preset
#   models the unit tier (tests/unit) and the model tier (tests/models) only, built alone
#          (targets unit_tests, model_tests) and run by label: a quicker check of the models
#          without the dm642tb build (docs/reliability.md has the times of both).
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=${1:-full}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cmake --preset asan >/dev/null
case "$mode" in
    full)
        cmake --build --preset asan
        ctest --preset asan
        ;;
    models)
        cmake --build --preset asan --target unit_tests model_tests
        ctest --preset asan -L "^(unit|models)$"
        ;;
    *) echo "asan.sh: expected full or models, got '$mode'" >&2; exit 2 ;;
esac
