#!/usr/bin/env bash
# Builds huecap and runs every benchmark in bench/, printing their figures. Needs the real
# recordings in ../shared/data (or $HUECAP_DATA) for the file-format and solver figures.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
"$top/scripts/setup.sh"
"$top/scripts/build.sh"
export HUECAP_DATA="${HUECAP_DATA:-$top/../shared/data}"
for b in "$top"/build/bench/huecap_bench_*; do
  [ -x "$b" ] || continue
  echo "=== $(basename "$b")"
  "$b"
done
echo "=== startup"
"$top/bench/startup.sh"
echo "=== render_video"
"$top/bench/render_video.sh"
