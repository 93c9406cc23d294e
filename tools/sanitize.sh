#!/usr/bin/env bash
# The CPU tests (readers, scene parsing, generators, BVH, image I/O) and the command-line tests (the real
# filiform-render, filiform-export and filiform-view binaries on bad and good input, with the Vulkan driver
# and the validation layer loaded) under AddressSanitizer + UndefinedBehaviorSanitizer + LeakSanitizer, in
# their own build folder. Any report fails, from the test binaries or from any app they start: every
# sanitizer report is written to a log file (log_path), and the run fails if one appears.
# No suppressions are needed: Mesa 25's lavapipe, the Vulkan loader, the validation layer, GLFW and Xvfb's
# client libraries reported nothing here (checked 2026-12-16). If a driver ever does, suppress it by library
# name in a file named here, with the reason.
#   bash tools/sanitize.sh [BUILD_DIR]   (default build-asan; about 15 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build-asan}"
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
mkdir -p "$dir"
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > "$dir/configure.log" 2>&1 || {
  cat "$dir/configure.log"; exit 1; }
cmake --build "$dir" --target test_cpu test_cli filiform-render filiform-export filiform-view

logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:log_path=$logs/report"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/report"
export FF_VALIDATION=1 FF_BIN_DIR="$PWD/$dir" FF_SOURCE_DIR="$PWD" FF_DATA_DIR="$PWD/../shared/data"
status=0
"$dir/tests/test_cpu" --gtest_brief=1 || status=1
"$dir/tests/test_cli" --gtest_brief=1 || status=1
if compgen -G "$logs/report*" > /dev/null; then
  echo "sanitizer reports:"
  for f in "$logs"/report*; do echo "== $f"; cat "$f"; done
  status=1
fi
[ "$status" -eq 0 ] && echo "sanitizers: CPU and command-line tests clean"
exit "$status"
