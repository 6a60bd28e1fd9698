#!/usr/bin/env bash
# The fuzz smoke of CI (issue 10): builds the libFuzzer targets of fuzz/ with clang 14 (ASan +
# UBSan, twin_core instrumented for coverage) into ./build-fuzz-clang (or $TWIN_FUZZ_BUILD_DIR) and
# runs each reader's target for a bounded time, starting from its corpus in fuzz/corpus/<reader>.
# Any finding (crash, sanitizer report, leak, timeout, out-of-memory) fails the job; libFuzzer
# writes the input that found it to $build/fuzz-findings/<reader>-*, which becomes a corpus file
# once fixed. The long runs (ten minutes a target) are in the README's "Reliability" section.
#
#   scripts/fuzz-smoke.sh                       # 30 s a target
#   TWIN_FUZZ_SECONDS=600 scripts/fuzz-smoke.sh  # the long run
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

build_dir=${TWIN_FUZZ_BUILD_DIR:-build-fuzz-clang}
seconds=${TWIN_FUZZ_SECONDS:-30}
jobs=${TWIN_JOBS:-$(nproc)}
readers=(ply pcd ptx xyz urdf cell_yaml program trajectory_csv mesh)
start=$(date +%s)

CC=clang-14 CXX=clang++-14 cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTWIN_FUZZ=ON \
  -DTWIN_BUILD_BENCHMARKS=OFF -DTWIN_BUILD_TESTS=OFF > /dev/null
targets=()
for r in "${readers[@]}"; do targets+=("${r}_fuzz"); done
cmake --build "$build_dir" --parallel "$jobs" --target "${targets[@]}"
built=$(date +%s)

if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/scripts/sanitizers/ubsan.supp"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizers/lsan.supp:print_suppressions=0"
findings="$PWD/$build_dir/fuzz-findings"
work="$PWD/$build_dir/fuzz-work"
rm -rf "$findings" "$work"
mkdir -p "$findings" "$work"

# One target per core at a time; each writes new inputs into a scratch copy, never into fuzz/corpus.
status=0
run_one() {
  local r=$1
  mkdir -p "$work/$r"
  if "$build_dir/fuzz/${r}_fuzz" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$findings/$r-" "$work/$r" "fuzz/corpus/$r" > "$work/$r.log" 2>&1; then
    echo "fuzz-smoke: $r: $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$work/$r.log" | grep -o '[0-9]*$') runs in ${seconds} s, no finding"
  else
    echo "fuzz-smoke: $r: FINDING"
    tail -n 60 "$work/$r.log"
    return 1
  fi
}
pids=()
names=()
for r in "${readers[@]}"; do
  run_one "$r" &
  pids+=($!)
  names+=("$r")
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
    names=("${names[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
finished=$(date +%s)
echo "== fuzz smoke: ${#readers[@]} targets x ${seconds} s, build $((built - start)) s, runs $((finished - built)) s, status $status"
exit "$status"
