#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build Release, run the main job (a water
# scene in a box of wall particles), print its figures and write surge_demo.png.
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target surge_cli
./build/tools/surge demo --picture surge_demo.png "$@"
