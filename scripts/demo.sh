#!/usr/bin/env bash
# Sets up, builds and runs huecap's end-to-end demo on the built-in walk: synthetic stereo
# capture -> marker detection -> triangulation and tracking -> skeleton solve -> BVH, GLB and a
# preview video in out/. Extra arguments go to `huecap demo`.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
"$top/scripts/setup.sh"
"$top/scripts/build.sh"
"$top/build/huecap" demo -o "$top/out" "$@"
