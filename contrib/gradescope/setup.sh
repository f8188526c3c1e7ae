#!/usr/bin/env bash
# Gradescope's setup.sh: runs once, as root, when Gradescope builds the autograder's image.
# Installs what shadecheck builds with and builds it from the copy in the autograder zip
# (/autograder/source/shadecheck; contrib/gradescope/make-zip.sh puts it there).
# Needs a base image with CMake >= 3.25: Ubuntu 24.04 (22.04 ships CMake 3.22).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends build-essential cmake pkg-config libosmesa6-dev libegl-dev \
  libegl1-mesa-dev libgles-dev libgl-dev libgl1-mesa-dri libopenimageio-dev libglm-dev libtomlplusplus-dev \
  nlohmann-json3-dev libcli11-dev libfmt-dev libtinyobjloader-dev libpugixml-dev libsqlite3-dev libmpfr-dev libhwy-dev
cd /autograder/source/shadecheck
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSHADECHECK_BUILD_TESTS=OFF
cmake --build build -j "$(nproc)" --target shadecheck
