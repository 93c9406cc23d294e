#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, FF_FUZZ=ON, clang + ASan + UBSan), replays every regression input
# (tests/fuzz/regressions/<target>/: each must give a clean error), then fuzzes each target for a bounded time
# from its seed corpus (plus ../shared/data files when present). Fails on any crash, sanitizer report, leak,
# timeout, out-of-memory, or a target that ran fewer than FF_FUZZ_MIN_RUNS (10,000) inputs; a failing input is
# printed (path, hex, base64) and kept under BUILD_DIR/fuzz-artifacts/<target>/.
#   bash tools/fuzz.sh [BUILD_DIR] [SECONDS_PER_TARGET]     (defaults build-fuzz, 45)
# Environment: FF_FUZZ_PARALLEL (targets fuzzed at once, default 2: one core each), FF_FUZZ_MIN_RUNS,
# FF_FUZZ_TARGETS (e.g. "hair scene"), FF_FUZZ_CXX / FF_FUZZ_CC (compiler for a fresh BUILD_DIR; by default the
# top-level CMakeLists picks clang++-19). Needs clang-19 and libclang-rt-19-dev (third_party/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build="${1:-build-fuzz}"
seconds="${2:-45}"
parallel="${FF_FUZZ_PARALLEL:-2}"
min_runs="${FF_FUZZ_MIN_RUNS:-10000}"
read -r -a targets <<< "${FF_FUZZ_TARGETS:-hair tfx scene gltf options}"
data_dir="$root/../shared/data"
start=$SECONDS

# Largest input per target: headers plus a few thousand points for the binary formats, a few pages of JSON.
declare -A max_len=([hair]=262144 [tfx]=262144 [scene]=65536 [gltf]=65536 [options]=4096)
# Real files used as extra seeds (whole when they fit max_len, else their first 16 KiB).
declare -A data_ext=([hair]="hair" [tfx]="tfx" [scene]="" [gltf]="glb gltf" [options]="")
# Limits for every run: memory (a single malloc over malloc_limit is reported too), seconds per input.
limits=(-rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:allocator_may_return_null=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
# Symbolized stack traces in reports: clang-19's own llvm-symbolizer when installed, else any on PATH.
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ]; then
  for s in /usr/lib/llvm-19/bin/llvm-symbolizer "$(command -v llvm-symbolizer-19 || true)" \
           "$(command -v llvm-symbolizer || true)" "$(command -v llvm-symbolizer-14 || true)"; do
    if [ -n "$s" ] && [ -x "$s" ]; then export ASAN_SYMBOLIZER_PATH=$s; break; fi
  done
fi
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

# ---- build ----
mkdir -p "$build"
configure=(-S . -B "$build" -G Ninja -DFF_FUZZ=ON)
if [ ! -f "$build/CMakeCache.txt" ]; then
  [ -n "${FF_FUZZ_CXX:-}" ] && configure+=("-DCMAKE_CXX_COMPILER=$FF_FUZZ_CXX")
  [ -n "${FF_FUZZ_CC:-}" ] && configure+=("-DCMAKE_C_COMPILER=$FF_FUZZ_CC")
fi
if ! cmake "${configure[@]}" > "$build/configure.log" 2>&1; then
  cat "$build/configure.log"; exit 1
fi
build_start=$SECONDS
if ! cmake --build "$build" -j2 > "$build/build.log" 2>&1; then
  tail -n 60 "$build/build.log"; exit 1
fi
echo "fuzz: build done in $((SECONDS - build_start)) s (configure + build $((SECONDS - start)) s)"
bin="$root/$build/tests/fuzz"
artifacts="$root/$build/fuzz-artifacts"
logs="$root/$build/fuzz-logs"
rm -rf "$artifacts" "$logs"
mkdir -p "$artifacts" "$logs"
work=$(mktemp -d "${TMPDIR:-/tmp}/ff_fuzz_run.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tmp"
export TMPDIR="$work/tmp"  # the targets' own temporary folders (fuzz_gltf, fuzz_scene) go with the rest

# Prints one reproducer: its path, a command to replay it, its bytes as hex (the start) and base64.
dump_input() {  # target file
  local t=$1 f=$2
  echo "---- fuzz_$t reproducer: $f ($(stat -c %s "$f") bytes)"
  echo "  replay: FF_FUZZ_VERBOSE=1 $bin/fuzz_$t $f"
  echo "  hex (first 1024 bytes):"
  head -c 1024 "$f" | od -A x -t x1z -v | sed 's/^/    /'
  echo "  base64 (first 192 KiB):"
  head -c 196608 "$f" | base64 -w 120 | sed 's/^/    /'
}

# Prints what a failed run left: its log's tail, then each reproducer libFuzzer wrote (crash-, leak-, timeout-,
# oom-, slow-unit-) and any further files given.
report_failure() {  # target log artifact_dir [file...]
  local t=$1 log=$2 dir=$3 f
  shift 3
  echo "---- fuzz_$t: last lines of $log"
  tail -n 60 "$log" | sed 's/^/  /'
  for f in "$dir"/crash-* "$dir"/leak-* "$dir"/timeout-* "$dir"/oom-* "$dir"/slow-unit-* "$@"; do
    [ -f "$f" ] && dump_input "$t" "$f"
  done
}

failed=0

# ---- regressions: each file once, and each must be refused with a clean error ----
for t in "${targets[@]}"; do
  files=("$root"/tests/fuzz/regressions/"$t"/*)
  [ -f "${files[0]}" ] || continue
  dir="$artifacts/$t/regressions"
  mkdir -p "$dir"
  log="$logs/regressions_$t.log"
  if FF_FUZZ_EXPECT_ERROR=1 "$bin/fuzz_$t" "${limits[@]}" -artifact_prefix="$dir/" "${files[@]}" > "$log" 2>&1; then
    echo "fuzz: fuzz_$t: ${#files[@]} regression inputs, each a clean error"
  else
    echo "fuzz: FAILED: fuzz_$t on its regression inputs (log $log)"
    # Files given as arguments are run without writing a crash file: the input is the last one started.
    last=$(sed -n 's/^Running: //p' "$log" | tail -n 1)
    report_failure "$t" "$log" "$dir" ${last:+"$last"}
    failed=1
  fi
done

# ---- fuzzing: `parallel` targets at a time, one process each ----
fuzz_one() {  # target: runs in the background, leaves $logs/fuzz_$t.log and $work/$t.rc
  local t=$1 corpus="$work/corpus_$t" dir="$artifacts/$t" f rc=0
  mkdir -p "$corpus" "$dir"
  cp "$root"/tests/fuzz/corpus/"$t"/* "$corpus"/
  if [ -d "$data_dir" ] && [ -n "${data_ext[$t]}" ]; then
    for f in "$data_dir"/*; do
      [ -f "$f" ] && [[ " ${data_ext[$t]} " == *" ${f##*.} "* ]] || continue
      if [ "$(stat -c %s "$f")" -le "${max_len[$t]}" ]; then cp "$f" "$corpus/data_$(basename "$f")"
      else head -c 16384 "$f" > "$corpus/data_prefix_$(basename "$f")"; fi
    done
  fi
  env -u FF_FUZZ_EXPECT_ERROR "$bin/fuzz_$t" "$corpus" -max_total_time="$seconds" -max_len="${max_len[$t]}" "${limits[@]}" \
    -dict="$root/tests/fuzz/fuzz_$t.dict" -fork=0 -report_slow_units=2 -print_final_stats=1 -artifact_prefix="$dir/" \
    > "$logs/fuzz_$t.log" 2>&1 || rc=$?
  echo "$rc" > "$work/$t.rc"
}

fuzz_start=$SECONDS
running=0
for t in "${targets[@]}"; do
  fuzz_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then wait -n || true; running=$((running - 1)); fi
done
wait
echo "fuzz: fuzzed ${#targets[@]} targets for $seconds s each, $parallel at a time, in $((SECONDS - fuzz_start)) s"

for t in "${targets[@]}"; do
  log="$logs/fuzz_$t.log"
  rc=$(cat "$work/$t.rc" 2>/dev/null || echo missing)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  runs=${runs:-0}
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n 1)
  corpus_files=$(find "$work/corpus_$t" -type f | wc -l)
  echo "fuzz: fuzz_$t: $runs executions (${rate:-?}/s), peak RSS ${rss:-?} MB, corpus $corpus_files files, exit $rc"
  if [ "$rc" != 0 ]; then
    echo "fuzz: FAILED: fuzz_$t stopped with status $rc (log $log)"
    report_failure "$t" "$log" "$artifacts/$t"
    failed=1
  elif [ "$runs" -lt "$min_runs" ]; then
    echo "fuzz: FAILED: fuzz_$t ran $runs inputs, fewer than $min_runs"
    failed=1
  fi
  for f in "$artifacts/$t"/slow-unit-*; do
    [ -f "$f" ] && echo "fuzz: note: fuzz_$t slow input kept at $f"
  done
done

echo "fuzz: total $((SECONDS - start)) s"
if [ "$failed" != 0 ]; then echo "fuzz: FAILED"; exit 1; fi
echo "fuzz: all targets passed"
