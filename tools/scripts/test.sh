#!/usr/bin/env bash
# Quick start, step 2: build (Release, SIMD) and run the whole test suite with ctest.
# Extra arguments go to cmake's configure step, e.g. -DSURGE_SIMD=OFF.
set -euo pipefail
cd "$(dirname "$0")/../.."
build_dir=${SURGE_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" -j"$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)"
