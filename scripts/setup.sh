#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages), configures and builds into build/.
# Idempotent: a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake git pkg-config
  libpcl-dev liblzf-dev libopencv-dev libpng-dev libtiff-dev libjpeg-dev libopenexr-dev libeigen3-dev libfcl-dev libccd-dev
  nlohmann-json3-dev libcli11-dev libyaml-cpp-dev liburdfdom-dev libqhull-dev
  libgtest-dev libbenchmark-dev libjs-three
  pybind11-dev python3-dev python3-numpy python3-pytest python3-distributed)

bash scripts/apt-install.sh "${PACKAGES[@]}"

JOBS=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$JOBS"
