#!/usr/bin/env bash
# The preview a user waits for, whole processes: `huecap render` of the CMU take (994 frames)
# to an MP4 at 640x480 and 1280x720, against ffmpeg encoding the same frames alone (decoded
# from huecap's MP4 to raw BGR first, then encoded with the settings huecap passes to ffmpeg).
# Prints wall and CPU seconds (CPU: user + system of the process and its children) and the
# ratio to encoding alone.
#   bench/render_video.sh [EXTRA huecap render OPTIONS]   (HUECAP_EXE: default build/huecap)
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
huecap="${HUECAP_EXE:-$top/build/huecap}"
data="${HUECAP_DATA:-$top/../shared/data}"
bvh="$data/bvh/cmu_131_01.bvh"
[ -x "$huecap" ] || { echo "render_video: no huecap at $huecap (build first, or set HUECAP_EXE)" >&2; exit 1; }
[ -f "$bvh" ] || { echo "render_video: $bvh not found (set HUECAP_DATA)" >&2; exit 1; }
command -v ffmpeg >/dev/null || { echo "render_video: ffmpeg not installed" >&2; exit 1; }

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

# "wall cpu" seconds of one command (its output discarded, its failure fatal).
timed() {
    /usr/bin/time -f "%e %U %S" -o "$scratch/time" "$@" >/dev/null 2>&1 || { echo "render_video: failed: $*" >&2; exit 1; }
    awk '{ printf "%.2f %.2f\n", $1, $2 + $3 }' "$scratch/time"
}

printf "%-34s %10s %10s %14s\n" "huecap render cmu_131_01.bvh" "wall s" "cpu s" "x encoding"
for size in 640x480 1280x720; do
    read -r wall cpu < <(timed "$huecap" render "$bvh" --video "$scratch/take.mp4" --size "$size" "$@")
    frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$scratch/take.mp4")
    rate=$(ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of csv=p=0 "$scratch/take.mp4")
    ffmpeg -nostdin -loglevel error -y -i "$scratch/take.mp4" -f rawvideo -pix_fmt bgr24 "$scratch/take.raw"
    cat "$scratch/take.raw" >/dev/null  # in the page cache, as huecap's frames are in memory
    read -r ewall ecpu < <(timed ffmpeg -nostdin -y -loglevel error -f rawvideo -pix_fmt bgr24 -s "$size" -r "$rate" \
        -i "$scratch/take.raw" -an -c:v libx264 -preset veryfast -crf 18 -pix_fmt yuv420p -movflags +faststart \
        -f mp4 "$scratch/encoded.mp4")
    rm -f "$scratch/take.raw"
    printf "%-34s %10s %10s %14s\n" "$size, $frames frames, to MP4" "$wall" "$cpu" \
        "$(awk -v a="$wall" -v b="$ewall" -v c="$cpu" -v d="$ecpu" 'BEGIN { printf "%.2f / %.2f", a / b, c / d }')"
    printf "%-34s %10s %10s\n" "  ffmpeg encoding the frames alone" "$ewall" "$ecpu"
done
echo "(x encoding: wall / wall, cpu / cpu; load average $(cut -d' ' -f1 /proc/loadavg))"
