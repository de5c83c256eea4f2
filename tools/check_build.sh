#!/usr/bin/env bash
# The checks of CI beside the README's release build: the C++ sources formatted as .clang-format
# says; a second compiler (clang) with AddressSanitizer, UndefinedBehaviorSanitizer and libstdc++'s
# assertions, in build-check/; clang-tidy's checks of .clang-tidy on src/; the fast tests (labels
# unit, io, tank) of that build. -O1 keeps them within minutes; any report fails the job.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(clang clang-format clang-tidy libomp-dev)
bash tools/install_packages.sh "${packages[@]}"
git ls-files -z 'src/*.cpp' 'src/*.hpp' 'src/*.ipp' 'tests/*.cpp' 'tests/*.hpp' | xargs -0 clang-format --dry-run --Werror
CC=clang CXX=clang++ cmake -S . -B build-check -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DSLOSHSPH_SANITIZE=ON
cmake --build build-check -j"$(nproc)"
# .clang-tidy's short list of bug-finding checks on src/, with the compile commands of this build.
git ls-files -z 'src/*.cpp' | xargs -0 -P"$(nproc)" -n4 clang-tidy -p build-check --quiet
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-check -L '^(unit|io|tank)$' -j"$(nproc)" --output-on-failure
