#!/usr/bin/env bash
# Installs the Debian packages of DESIGN.md section 7 that are missing. Idempotent, and silent
# when everything is present. Needs root (or sudo) on a fresh Debian 12 machine.
set -euo pipefail

packages=(
    build-essential cmake ninja-build pkg-config
    # lld: links ~4x faster than GNU ld (cmake/Dm642Linker.cmake)
    lld
    libsystemc-dev libopencv-dev libgtest-dev libgmock-dev libbenchmark-dev
    libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
    gnuplot-nox clang-14 libclang-rt-14-dev clang-format
    # compare: jq strips the host section in update-baselines.sh; libxml2 reads JUnit back in tests
    jq libxml2-dev
    # run: gtkwave views waves.vcd; its vcd2fst/fst2vcd read it back in tests/system/run
    gtkwave
    # speed guard: callgrind instruction counts (tests/bench/callgrind_guard.sh)
    valgrind
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: run as root or install sudo" >&2; exit 2; }
    sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
