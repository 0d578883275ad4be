#!/usr/bin/env bash
# Shared set-up for the two README commands: install the Debian packages that are
# missing, configure once, build incrementally. Safe to run again: with nothing to do
# it installs nothing and rebuilds nothing.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${MAGNAV_BUILD_DIR:-"$repo_root/build"}

# OpenCV as component packages only: Debian's libopencv-dev meta package pulls in Qt.
packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libzstd-dev liblz4-dev libsqlite3-dev libdeflate-dev libbz2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libegl-dev libgl-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libfreetype-dev fonts-dejavu-core
  libxml2-utils
  libmujoco-dev
  pybind11-dev python3-dev python3-numpy
  munge slurmctld slurmd slurm-client
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
)
# Extra packages a caller needs (scripts/bench.sh: pandas and numpy for its peer;
# scripts/test.sh: chromium and chromium-driver for the report's browser tests).
read -r -a extra <<<"${MAGNAV_SETUP_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S "$repo_root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
# Two cores on the reference machine; ninja's default would oversubscribe memory-heavy TUs.
cmake --build "$build_dir" --parallel "${MAGNAV_JOBS:-2}"
