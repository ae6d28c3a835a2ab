#!/usr/bin/env bash
# Installs everything huecap needs to build and test on Debian 12: the Debian packages, and the
# npm packages the tests use (Khronos glTF validator). Quick when all is already there.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"

packages=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libopencv-dev libassimp-dev libtinygltf-dev libosmesa6-dev libglm-dev
  libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev
  ffmpeg blender
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev  # capture decodes video in-process
  zlib1g-dev  # compressed arrays in the FBX writer
  godot3 xvfb xauth  # the game-engine import tests (Godot 3 imports GLB and FBX headless)
  clang libclang-rt-14-dev  # libFuzzer and the sanitizer runtimes (scripts/fuzz.sh, CI's fuzz smoke)
  python3-numpy  # Blender's glTF exporter imports numpy
  slurm-wlm munge  # the Slurm job-array test starts a single-node cluster (scripts/slurm/local_cluster.sh)
  assimp-utils   # `assimp info`, the start-up benchmark's reference (bench/startup.sh)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm run the glTF validator; machines that already have them (from Debian or
# elsewhere) keep theirs, since Debian's npm package conflicts with other installs.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if [ ${#missing[@]} -gt 0 ]; then
  echo "huecap setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -d "$here/node_modules/gltf-validator" ]; then
  echo "huecap setup: installing the glTF validator (npm)"
  (cd "$here" && npm ci --no-audit --no-fund --silent)
fi
echo "huecap setup: all dependencies present"
