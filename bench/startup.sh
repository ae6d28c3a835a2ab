#!/usr/bin/env bash
# Start-up figures, whole processes as a user runs them: `huecap info` against `assimp info` on
# the same CMU BVH (alternately, in one run, so both see the same machine load), the peak memory
# of `huecap --version`, and a one-frame stereo capture with a cold and a warm colour-table
# cache. Prints medians and the ratio.
#   bench/startup.sh [ROUNDS]    (HUECAP_EXE: the huecap to measure, default build/huecap)
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
huecap="${HUECAP_EXE:-$top/build/huecap}"
data="${HUECAP_DATA:-$top/../shared/data}"
rounds="${1:-20}"
bvh="$data/bvh/cmu_131_01.bvh"
[ -x "$huecap" ] || { echo "startup: no huecap at $huecap (build first, or set HUECAP_EXE)" >&2; exit 1; }

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
export XDG_CACHE_HOME="$scratch/cache"  # never the user's own colour-table cache

# Wall time of one run in microseconds; the run's output is discarded, its failure is fatal.
micros() {
    local start=${EPOCHREALTIME/./}
    "$@" >/dev/null 2>&1 || { echo "startup: failed: $*" >&2; exit 1; }
    local end=${EPOCHREALTIME/./}
    echo $((end - start))
}
# CPU time (user + system) of one run in microseconds, the mean of N runs: steadier than wall
# time on a machine others are using.
cpu_micros() {
    local n=$1
    shift
    (
        for ((k = 0; k < n; ++k)); do "$@" >/dev/null 2>&1; done
        times
    ) | awk -v n="$n" 'NR == 2 {
        split($1, u, /[ms]/); split($2, s, /[ms]/)
        printf "%d", ((u[1] * 60 + u[2]) + (s[1] * 60 + s[2])) * 1e6 / n }'
}
# Median of the numbers in a file, one a line.
median() { sort -n "$1" | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
ms() { awk -v us="$1" 'BEGIN {printf "%.1f ms", us / 1000}'; }

echo "huecap start-up ($huecap, $rounds rounds)"
kb="$(/usr/bin/time -f %M "$huecap" --version 2>&1 >/dev/null | tail -n 1)"
micros "$huecap" --version >/dev/null  # page cache warm for what follows
: >"$scratch/version"
for ((i = 0; i < rounds; ++i)); do micros "$huecap" --version >>"$scratch/version"; done
printf '  huecap --version             %s, peak %s KB (%.1f MB)\n' "$(ms "$(median "$scratch/version")")" \
    "$kb" "$(awk -v k="$kb" 'BEGIN {print k / 1024}')"

if [ -f "$bvh" ] && command -v assimp >/dev/null; then
    : >"$scratch/huecap_info"
    : >"$scratch/assimp_info"
    micros "$huecap" info "$bvh" >/dev/null
    micros assimp info "$bvh" >/dev/null
    for ((i = 0; i < rounds; ++i)); do
        micros "$huecap" info "$bvh" >>"$scratch/huecap_info"
        micros assimp info "$bvh" >>"$scratch/assimp_info"
    done
    h="$(median "$scratch/huecap_info")"
    a="$(median "$scratch/assimp_info")"
    hc="$(cpu_micros "$rounds" "$huecap" info "$bvh")"
    ac="$(cpu_micros "$rounds" assimp info "$bvh")"
    echo "  huecap info cmu_131_01.bvh   $(ms "$h") wall, $(ms "$hc") CPU"
    echo "  assimp info cmu_131_01.bvh   $(ms "$a") wall, $(ms "$ac") CPU"
    awk -v h="$h" -v a="$a" -v hc="$hc" -v ac="$ac" \
        'BEGIN {printf "  assimp / huecap              %.1fx wall, %.1fx CPU (huecap faster when above 1)\n", a / h, ac / hc}'
else
    echo "  info vs assimp: skipped (needs $bvh and assimp from assimp-utils)"
fi

# A short synthetic take; capture reads one frame of it.
take="$scratch/take"
if "$huecap" synth builtin:walk -o "$take" --seconds 0.2 >/dev/null 2>&1; then
    capture=("$huecap" capture --left "$take/left.mp4" --right "$take/right.mp4" --rig "$take/rig.json"
             --frames 1 -q -o "$scratch/markers.trc")
    XDG_CACHE_HOME="$scratch/warm" micros "${capture[@]}" >/dev/null  # fills the warm cache
    : >"$scratch/cold"
    : >"$scratch/warm_times"
    for ((i = 0; i < (rounds + 3) / 4; ++i)); do
        XDG_CACHE_HOME="$scratch/cold$i" micros "${capture[@]}" >>"$scratch/cold"
        XDG_CACHE_HOME="$scratch/warm" micros "${capture[@]}" >>"$scratch/warm_times"
        rm -rf "$scratch/cold$i"
    done
    # CPU time as well: on a loaded machine wall time shows the load as much as huecap.
    wc="$(XDG_CACHE_HOME="$scratch/warm" cpu_micros "$rounds" "${capture[@]}")"
    cc="$(XDG_CACHE_HOME="$scratch/cold_cpu" cpu_micros 1 "${capture[@]}")"
    echo "  one-frame capture, cold cache $(ms "$(median "$scratch/cold")") wall, $(ms "$cc") CPU"
    echo "  one-frame capture, warm cache $(ms "$(median "$scratch/warm_times")") wall, $(ms "$wc") CPU"
    echo "  (load average while measuring: $(cut -d ' ' -f 1-3 /proc/loadavg) on $(nproc) cores)"
else
    echo "  one-frame capture: skipped (huecap synth failed; built without the renderer?)"
fi
