#!/usr/bin/env bash
# Installs what sloshsph needs from Debian 12 (root or sudo), then configures and builds it in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(g++ cmake make libtomlplusplus-dev libcli11-dev libhdf5-dev libhdf5-openmpi-dev libeigen3-dev libfmt-dev
          nlohmann-json3-dev libpugixml-dev libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev libptscotch-dev libscotch-dev
          libgtest-dev libgmock-dev libbenchmark-dev python3-numpy python3-matplotlib python3-h5py)
bash tools/install_packages.sh "${packages[@]}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
