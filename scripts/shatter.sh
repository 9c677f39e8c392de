#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine:
#   bash scripts/shatter.sh run  [scene.prm] : install what is missing, build, run a scene
#   bash scripts/shatter.sh test             : install what is missing, build, run ctest
#   bash scripts/shatter.sh build            : install what is missing and build only
# Environment: BUILD_DIR (default build), JOBS (default: all cores),
#              SHATTER_WITH_RENDER (default ON).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
mode="${1:-test}"
build="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"
render="${SHATTER_WITH_RENDER:-ON}"

packages=(cmake g++ make perl pkg-config numdiff zlib1g-dev libjsoncpp-dev libdeal.ii-dev)
if [ "$render" = "ON" ]; then
  # povray: tests/render/povray_cube ray-traces the scene file it writes;
  # ffmpeg: shatter-render's movie.mp4 (the frames are written without it).
  packages+=(libcgal-dev libeigen3-dev libosmesa6-dev libvtk9-dev povray ffmpeg)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "shatter: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSHATTER_WITH_RENDER="$render" >/dev/null
cmake --build "$build" -j "$jobs" --target shatter_exe
# The renderer too, so that a scene with 'Render after run' ends in images/
# and movie.mp4 (the README's main command).
if [ "$render" = "ON" ]; then
  cmake --build "$build" -j "$jobs" --target shatter_render_exe
fi

case "$mode" in
  build) ;;
  test)
    cmake --build "$build" -j "$jobs"
    cd "$build" && ctest -j "$jobs" --output-on-failure --timeout 900
    ;;
  run)
    scene="${2:-prm/vase_drop.prm}"
    "$build/shatter" "$scene" "${@:3}"
    ;;
  *) echo "usage: $0 run [scene.prm] | test | build" >&2; exit 2 ;;
esac
