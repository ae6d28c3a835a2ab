#!/usr/bin/env bash
# Prints the label test matrix (scheme x motion x frame rate x facing on rendered takes) and
# fails when a cell misses its bounds. Needs a build with tests (scripts/build.sh) and the shared
# data (HUECAP_DATA, default ../shared/data). 72 cells, about 10-20 minutes on 2 shared cores.
# HUECAP_LABEL_CELLS='limbs16 walk 30 fps side-on|paper15 cmu' runs only the cells whose names
# contain one of the parts; HUECAP_LABEL_DETAIL=1 prints each cell's markers (seen, labelled,
# wrong and the frames they go wrong, lost before the tracker), each lost sample as frame:stage
# (1/2 no blob in the left/right view, 3/4 merged there, 5-7 dropped by the size or radius
# test, 8 not linked, 9 linked > 10 cm off, 10 labelled as another marker, 11 unlabelled but nearer
# another marker; tests/render/marker_loss.hpp).
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
build="${HUECAP_BUILD:-$top/build}"
cmake --build "$build" --target test_render_label_matrix >/dev/null
HUECAP_LABEL_MATRIX=full "$build/tests/test_render_label_matrix" --gtest_filter=LabelMatrix.Full
