#!/usr/bin/env bash
# Sets up, builds and runs every test: the Release suite, then the parser tests again under
# AddressSanitizer and UndefinedBehaviorSanitizer, then a short libFuzzer run of each file reader.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
"$top/scripts/setup.sh"
"$top/scripts/build.sh"
(cd "$top/build" && ctest --output-on-failure --parallel "$(nproc)" --timeout 600)

echo "huecap tests: parser tests under AddressSanitizer + UndefinedBehaviorSanitizer"
asan="$top/build-asan"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$top" -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHUECAP_SANITIZE=ON \
  -DHUECAP_BUILD_RENDER=OFF -DHUECAP_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build "$asan" --parallel "$(nproc)" --target huecap_parser_tests
(cd "$asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure --parallel "$(nproc)" -L '^(core|io)$')

echo "huecap tests: fuzz smoke, each file reader under libFuzzer for 10 s"
"$top/scripts/fuzz.sh" --readers 10
