#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/) with clang-14 + ASan + UBSan into build-fuzz/ and runs each one
# for a bounded time, starting from its seed corpus fuzz/corpus/<name>/ (never modified: new inputs go to
# build-fuzz/corpus/<name>/, crashes to build-fuzz/crashes/<name>/).
#   scripts/fuzz.sh [seconds-per-fuzzer (default 45)] [fuzzer names... (default: all built)]
# The fuzzers run side by side (one per core). SPANSHADE_FUZZ_ISAS picks the SIMD units to build (default: every
# ISA of the target; CI builds avx2 only: scalar against 8 lanes, at a third of the compile time; the Release suite checks
# every ISA against scalar). -O1 with line tables, as libFuzzer's documentation builds: a quarter less compile
# time than -O2 -g, and the same code paths.
# Exit status is non-zero if any fuzzer found a failing input; replay one with
#   build-fuzz/bin/<name> build-fuzz/crashes/<name>/crash-...
# and turn it into a regression test in tests/ (see tests/kernel/test_fuzz_regressions.cpp and
# tests/raster/test_mesh_fuzz_regressions.cpp; an unfixed one can wait in fuzz/regressions/, kept out of the corpus).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
seconds=${1:-45}
shift || true
build=build-fuzz

isas=(-USPANSHADE_ISAS)  # the build's default: every ISA of the target
[ -z "${SPANSHADE_FUZZ_ISAS+set}" ] || isas=(-DSPANSHADE_ISAS="$SPANSHADE_FUZZ_ISAS")
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  "${isas[@]}" -DSPANSHADE_FUZZ=ON \
  -DSPANSHADE_WERROR=ON -DSPANSHADE_BUILD_TESTS=OFF -DSPANSHADE_BUILD_BENCH=OFF -DSPANSHADE_INSTALL=OFF >/dev/null
fuzzers=("$@")
if [ ${#fuzzers[@]} -eq 0 ]; then
  targets=$(ninja -C "$build" -t targets all)  # not piped into grep -q: SIGPIPE + pipefail would hide a match
  for f in fuzz/fuzz_*.cpp; do
    name=$(basename "$f" .cpp)
    # fuzz_mesh exists only when the rasterizer library is in the build.
    if grep -q "^$name: phony" <<<"$targets"; then fuzzers+=("$name"); fi
  done
fi
[ ${#fuzzers[@]} -gt 0 ] || { echo "fuzz.sh: no fuzz targets in $build" >&2; exit 1; }
cmake --build "$build" -j2 --target "${fuzzers[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
# SPANSHADE_FUZZ_RUNS=N: a fixed seed and at most N inputs per fuzzer, so a run is a prefix of the same input
# sequence on every machine (CI replays what passed here; exploring for new failures is a longer local run).
repeatable=()
[ -z "${SPANSHADE_FUZZ_RUNS:-}" ] || repeatable=(-seed=1 -runs="$SPANSHADE_FUZZ_RUNS")
# One fuzzer: its run, then its summary in one block (the runs go side by side, their outputs do not interleave).
fuzz_one() {
  local name=$1 corpus=$build/corpus/$1 crashes=$build/crashes/$1 start=$SECONDS rc=0
  mkdir -p "$corpus" "$crashes"
  "$build/bin/$name" -max_total_time="$seconds" "${repeatable[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 -artifact_prefix="$crashes/" "$corpus" "fuzz/corpus/$name" >"$build/$name.log" 2>&1 || rc=1
  {
    echo "== $name: ${seconds}s =="
    if [ $rc -ne 0 ]; then
      echo "$name: FAILED, see $build/$name.log and $crashes/"
      grep -E "check failed|ERROR: |SUMMARY|runtime error" "$build/$name.log" | head -n 5 || true
      grep -A 8 -E "^setup: " "$build/$name.log" | head -n 12 || true  # the failing case, %a floats
    fi
    grep -E "^stat::(number_of_executed_units|peak_rss_mb)|cov: .*ft:" "$build/$name.log" | tail -n 3 || true
    echo "$name: $((SECONDS - start)) s, corpus $(ls "$corpus" | wc -l) inputs"
  } >"$build/$name.summary"
  return $rc
}
pids=()
for name in "${fuzzers[@]}"; do
  fuzz_one "$name" &
  pids+=($!)
done
for k in "${!pids[@]}"; do
  wait "${pids[$k]}" || status=1
  cat "$build/${fuzzers[$k]}.summary"
done
exit $status
