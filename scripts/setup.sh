#!/usr/bin/env bash
# Installs the Debian packages herd needs (only the missing ones), then configures and builds.
#   scripts/setup.sh [--build-dir DIR] [--no-build] [-- extra cmake -D options]
# Runs apt-get update only when a package is missing and the package lists cannot provide it.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build"
do_build=1
cmake_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --) shift; cmake_args=("$@"); break ;;
    -h|--help) sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake pkg-config
  libglm-dev libglfw3-dev libtinygltf-dev libopenimageio-dev openimageio-tools libpng-dev
  libegl-dev libegl1 libegl-mesa0 libgl1-mesa-dri libepoxy-dev
  nlohmann-json3-dev libmeshoptimizer-dev libgtest-dev libgmock-dev libbenchmark-dev libsquish-dev
  libimgui-dev  # herd studio's panels (Dear ImGui with its GLFW and OpenGL 3 backends)
  xvfb xauth xdotool  # the windowed parades and the mouse camera under a virtual display
  clang libclang-rt-14-dev  # the fuzz targets (-DHERD_FUZZ=ON) and CI's fuzz phase
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done

if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  echo "setup: installing ${missing[*]}"
  if ! $sudo apt-get install -y --no-install-recommends "${missing[@]}"; then
    $sudo apt-get update
    $sudo apt-get install -y --no-install-recommends "${missing[@]}"
  fi
fi

# The Khronos glTF validator checks the built-in horse; a test runs it when node is present.
if command -v npm >/dev/null 2>&1 && [ -f "$here/tools/gltf-validator/package.json" ] &&
   [ ! -d "$here/tools/gltf-validator/node_modules/gltf-validator" ]; then
  echo "setup: installing the glTF validator"
  (cd "$here/tools/gltf-validator" && npm install --no-audit --no-fund --silent) ||
    echo "setup: could not install the glTF validator; its test will report that" >&2
fi

if [ "$do_build" -eq 1 ]; then
  cmake -S "$here" -B "$build_dir" "${cmake_args[@]}"
  cmake --build "$build_dir" -j"$(nproc)"
fi
