#!/usr/bin/env bash
# Installs what sloshsph needs from Debian 12 (root or sudo), then configures and builds it in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(g++ cmake make libtomlplusplus-dev libcli11-dev libhdf5-dev libeigen3-dev libfmt-dev
          nlohmann-json3-dev libpugixml-dev libgtest-dev libgmock-dev libbenchmark-dev python3-numpy python3-matplotlib python3-h5py)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
