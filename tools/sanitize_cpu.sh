#!/usr/bin/env bash
# The CPU tests (readers, scene parsing, generators, BVH, image I/O: everything that takes input from
# files) under AddressSanitizer + UndefinedBehaviorSanitizer + LeakSanitizer, in their own build
# folder. Any report fails. No suppressions: the CPU tests do not load the Vulkan driver.
#   bash tools/sanitize_cpu.sh [BUILD_DIR]   (default build-asan; about 8 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build-asan}"
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
mkdir -p "$dir"
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > "$dir/configure.log" 2>&1 || {
  cat "$dir/configure.log"; exit 1; }
cmake --build "$dir" --target test_cpu
ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$dir/tests/test_cpu" --gtest_brief=1
