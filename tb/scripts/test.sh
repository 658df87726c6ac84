#!/usr/bin/env bash
# The whole test suite from a fresh clone: set-up, configure, build, ctest (release preset).
set -euo pipefail
cd "$(dirname "$0")/../.."
tb/scripts/setup.sh
cmake --workflow --preset release
