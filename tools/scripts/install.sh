#!/usr/bin/env bash
# Installs Surge for use from other projects: the Debian packages it builds with, then a
# portable Release build (any x86-64 CPU, the widest kernels the CPU has) of libsurge.so,
# libsurge.a, libsurge_c.so, their headers, CMake package and pkg-config files, into PREFIX
# (default /usr/local). Run as root for a system prefix.
#   tools/scripts/install.sh [PREFIX]
set -euo pipefail
cd "$(dirname "$0")/../.."
prefix=${1:-/usr/local}
build_dir=${SURGE_BUILD_DIR:-build-install}
tools/scripts/install-deps.sh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DSURGE_PORTABLE=ON
cmake --build "$build_dir" -j"$(nproc)" --target surge_shared surge_static surge_c
cmake --install "$build_dir" --prefix "$prefix"
echo "installed into $prefix"
