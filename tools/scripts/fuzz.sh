#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang 14, AddressSanitizer + UBSan) and runs each
# for SECONDS (default 60) from its committed seed corpus. What a run adds goes to
# BUILD/corpus/TARGET, not into the repository; a finding is written to BUILD/findings/TARGET/
# and fails the script. SURGE_FUZZ_BUILD_DIR names the build (default build-fuzz).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
build=${SURGE_FUZZ_BUILD_DIR:-build-fuzz}
targets=(scene_file_fuzz expressions_fuzz api_sequence_fuzz)
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSURGE_FUZZ=ON \
  -DSURGE_SANITIZE=address
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
for target in "${targets[@]}"; do
  seeds=tests/fuzz/corpus/${target%_fuzz}
  mkdir -p "$build/corpus/$target" "$build/findings/$target"
  echo "== $target: ${seconds} s from $seeds"
  # -timeout: one input running longer than 20 s is a finding (a hang), as is one above 2 GiB.
  status=0
  "$build/tests/fuzz/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 \
    -artifact_prefix="$build/findings/$target/" -print_final_stats=1 "$build/corpus/$target" "$seeds" \
    > "$build/findings/$target.log" 2>&1 || status=$?
  grep -v -E '^#[0-9]+[[:space:]]+(NEW|REDUCE|pulse)' "$build/findings/$target.log" || true
  if [ "$status" -ne 0 ] || compgen -G "$build/findings/$target/*" > /dev/null; then
    echo "$target: finding(s) in $build/findings/$target/" >&2
    exit 1
  fi
done
