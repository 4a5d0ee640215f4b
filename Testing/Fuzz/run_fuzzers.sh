#!/usr/bin/env bash
# Builds and runs the libFuzzer targets of the scene layer (README.md in this folder).
#
#   Testing/Fuzz/run_fuzzers.sh [--seconds N] [--build DIR] [--out DIR] [--coverage] [TARGET...]
#
#   --seconds N   fuzzing time per target (default 60)
#   --build DIR   the fuzz build folder (default: build-fuzz at the top of the tree); configured
#                 with clang-14 and -DHYBRIDVR_BUILD_FUZZERS=ON when it has no build yet
#   --out DIR     where the grown corpora, the logs and any crash inputs go (default DIR/runs)
#   --seed N      libFuzzer's -seed (default: random; the suite's short run uses 1)
#   --runs N      at most N inputs per target (libFuzzer's -runs; with --seed and a fresh --out
#                 the run is the same on every machine: the suite's short run)
#   --timeout S   libFuzzer's -timeout per input (default 30; a loaded machine may want more)
#   --coverage    afterwards, replay each corpus through the *Coverage twin and print
#                 llvm-cov's report of the fuzzed sources
#   --replay      with --coverage: no fuzzing, only the coverage of the corpora as they are
#   TARGET        hybridvrFuzzSceneParser and/or hybridvrFuzzVolumeReader (default both)
#
# Exit status: 0 when no target crashed, 1 when one did (its input is OUT/crash-*), 125 (with a
# "SKIP:" line) when clang-14's libFuzzer is not installed. Everything runs under nice -n 19.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SECONDS_PER_TARGET=60
BUILD="$ROOT/build-fuzz"
OUT=""
COVERAGE=0
REPLAY=0
SEED=()
RUNS=()
TIMEOUT=30
TARGETS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) SECONDS_PER_TARGET="$2"; shift 2 ;;
    --build) BUILD="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --coverage) COVERAGE=1; shift ;;
    --replay) REPLAY=1; shift ;;
    --seed) SEED=(-seed="$2"); shift 2 ;;
    --runs) RUNS=(-runs="$2"); shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    hybridvrFuzz*) TARGETS+=("$1"); shift ;;
    *) echo "run_fuzzers.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(hybridvrFuzzSceneParser hybridvrFuzzVolumeReader)
OUT="${OUT:-$BUILD/runs}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)" # absolute: the reader target may work in a folder of its own

CXX=clang++-14
CC=clang-14
if ! command -v "$CXX" >/dev/null || ! command -v "$CC" >/dev/null; then
  echo "SKIP: $CXX is not installed (Debian: apt-get install clang-14 libclang-rt-14-dev)"
  exit 125
fi
if ! "$CXX" -print-file-name=libclang_rt.fuzzer-x86_64.a | grep -q /; then
  echo "SKIP: clang-14's libFuzzer runtime is not installed (Debian: libclang-rt-14-dev)"
  exit 125
fi
FUZZER_LIB="$("$CXX" -print-runtime-dir 2>/dev/null)/libclang_rt.fuzzer-x86_64.a"
if [ ! -f "$FUZZER_LIB" ]; then
  echo "SKIP: clang-14's libFuzzer runtime is not installed (Debian: libclang-rt-14-dev)"
  exit 125
fi

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  nice -n 19 cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" -DHYBRIDVR_BUILD_FUZZERS=ON \
    -DHYBRIDVR_FUZZ_COVERAGE=ON -DHYBRIDVR_WRAP_PYTHON=OFF -DBUILD_TESTING=OFF >/dev/null
fi
BUILT=("${TARGETS[@]}")
if [ "$COVERAGE" = 1 ]; then
  for t in "${TARGETS[@]}"; do BUILT+=("${t}Coverage"); done
fi
nice -n 19 cmake --build "$BUILD" --target "${BUILT[@]}" >/dev/null

mkdir -p "$OUT"
# Leaks inside VTK's libraries that are not ours to fix, each explained in the file.
# (Last: of two suppressions= options the last one counts, and the sanitizer suite's environment
# brings one of its own; this file holds every entry the fuzz targets need.)
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$ROOT/Testing/Fuzz/lsan.supp"
status=0
for target in "${TARGETS[@]}"; do
  case "$target" in
    hybridvrFuzzSceneParser)
      seeds=("$ROOT/Testing/Fuzz/corpus/scene" "$ROOT"/Testing/Benchmark/scenes/*.json
        "$ROOT"/Examples/Scenes/*.json)
      extra=(-dict="$ROOT/Testing/Fuzz/scene.dict" -max_len=4096) ;;
    hybridvrFuzzVolumeReader)
      seeds=("$ROOT/Testing/Fuzz/corpus/volume")
      extra=(-max_len=4096) ;;
    *) echo "run_fuzzers.sh: unknown target $target" >&2; exit 2 ;;
  esac
  corpus="$OUT/corpus-$target"
  mkdir -p "$corpus"
  for s in "${seeds[@]}"; do
    if [ -d "$s" ]; then cp -n "$s"/* "$corpus"/ 2>/dev/null || true; else cp -n "$s" "$corpus"/; fi
  done
  log="$OUT/$target.log"
  [ "$REPLAY" = 0 ] || continue
  echo "run_fuzzers.sh: $target for ${SECONDS_PER_TARGET} s (corpus $corpus, log $log)"
  files=()
  if [ ${#RUNS[@]} -gt 0 ]; then
    # The same run on every machine: the volume files under the same relative names.
    rm -rf "$OUT/files-$target" && mkdir -p "$OUT/files-$target"
    files=(env HYBRIDVR_FUZZ_FOLDER="$OUT/files-$target")
    # and at the same addresses (pointers reach comparisons and hashes too), where setarch can.
    if setarch "$(uname -m)" -R true 2>/dev/null; then files+=(setarch "$(uname -m)" -R); fi
  fi
  set +e
  "${files[@]}" nice -n 19 "$BUILD/Testing/Fuzz/$target" "$corpus" "${extra[@]}" "${SEED[@]}" "${RUNS[@]}" \
    -max_total_time="$SECONDS_PER_TARGET" -timeout="$TIMEOUT" -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$OUT/crash-$target-" >"$log" 2>&1
  rc=$?
  set -e
  grep -E "^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)" "$log" \
    | sed "s/^/  /" || true
  grep -E "^#[0-9]+ +DONE" "$log" | tail -1 | sed "s/^/  /" || true
  if [ $rc -ne 0 ]; then
    echo "run_fuzzers.sh: $target FAILED (exit $rc); the end of $log:"
    grep -E "ERROR|SUMMARY|broken promise|Test unit written" "$log" | head -5 | sed "s/^/  /"
    status=1
  fi
done

if [ "$COVERAGE" = 1 ]; then
  for target in "${TARGETS[@]}"; do
    profile="$OUT/$target.profraw"
    rm -f "$profile"
    LLVM_PROFILE_FILE="$profile" nice -n 19 "$BUILD/Testing/Fuzz/${target}Coverage" \
      "$OUT/corpus-$target" -runs=0 >"$OUT/$target.coverage.log" 2>&1 || true
    llvm-profdata-14 merge -sparse "$profile" -o "$OUT/$target.profdata"
    echo "run_fuzzers.sh: coverage of $target's corpus ($(ls "$OUT/corpus-$target" | wc -l) inputs):"
    llvm-cov-14 report "$BUILD/Testing/Fuzz/${target}Coverage" \
      -instr-profile="$OUT/$target.profdata" "$ROOT/Rendering/Scene" | sed "s/^/  /"
  done
fi
exit $status
