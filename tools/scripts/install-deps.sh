#!/usr/bin/env bash
# Installs the Debian 12 packages Surge builds with, if any is missing (run as root).
set -euo pipefail
packages=(cmake gcc g++ make binutils pkg-config libtbb-dev libxsimd-dev libbox2d-dev libgtest-dev libbenchmark-dev
          nlohmann-json3-dev libcli11-dev libpng-dev libmuparser-dev libqhull-dev libxtensor-dev python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q "${missing[@]}"
fi
