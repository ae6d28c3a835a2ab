#!/usr/bin/env bash
# Prints the label test matrix (scheme x motion x frame rate x facing on rendered takes) and
# fails when a cell misses its bounds. Needs a build with tests (scripts/build.sh) and the shared
# data (HUECAP_DATA, default ../shared/data). 72 cells, about 20 minutes on 2 shared cores.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
build="${HUECAP_BUILD:-$top/build}"
cmake --build "$build" --target test_render_label_matrix >/dev/null
HUECAP_LABEL_MATRIX=full "$build/tests/test_render_label_matrix" --gtest_filter=LabelMatrix.Full
