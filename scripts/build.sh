#!/usr/bin/env bash
# Configures and builds huecap (Release) into build/. Extra arguments go to CMake.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
build="${HUECAP_BUILD:-$top/build}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" --parallel "$(nproc)"
