#!/usr/bin/env bash
# The sanitizer job (issue 10): builds HarnessTwin with clang 14 under AddressSanitizer and
# UndefinedBehaviorSanitizer (-O2 -g, -fno-sanitize-recover=all: the first finding aborts) into
# ./build-asan (or $TWIN_ASAN_BUILD_DIR) and runs the tests with it. The `twin` processes that the
# end-to-end tests start are instrumented too; every sanitizer report, also one from a process whose
# exit status a test does not look at, is written below the build folder and fails the job.
# Third-party findings that are not ours to fix are suppressed in scripts/sanitizers/*.supp, each
# with the library and the reason. -O2 rather than -O1: the fit and check tests run 4-7 times
# slower than in Release instead of about 11 times, which keeps the whole suite within CI's time.
#
# Which tests (TWIN_SANITIZER_TESTS):
#   all (default, CI): the whole ctest suite but the repeats below.
#   readers: only the tests that feed our readers bad and good input, for a quick local run: every
#     twin/core test (labels core), the fuzz corpus replays (fuzz), and the end-to-end bad-input
#     tests of the `twin` command (the bad-input table, cli and synth bad input). Only their targets
#     are built.
#
#   scripts/test-sanitizers.sh
#   TWIN_SANITIZER_TESTS=readers scripts/test-sanitizers.sh
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

build_dir=${TWIN_ASAN_BUILD_DIR:-build-asan}
jobs=${TWIN_JOBS:-$(nproc)}
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
start=$(date +%s)

# NDEBUG as in Release: the same code paths as the shipped build (CGAL and Eigen debug checks
# would change them and make the suite several times slower). Benchmarks are not tests.
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG" \
  -DCMAKE_C_FLAGS="$sanitize" -DCMAKE_CXX_FLAGS="$sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DTWIN_BUILD_BENCHMARKS=OFF
scope=${TWIN_SANITIZER_TESTS:-all}
if [ "$scope" = all ]; then
  cmake --build "$build_dir" --parallel "$jobs"
elif [ "$scope" = readers ]; then
  targets=(twin bad_input_table_test cli_bad_input_test synth_test)
  for f in tests/core/*_test.cpp; do targets+=("$(basename "$f" .cpp)"); done
  for f in fuzz/*_fuzz.cpp; do targets+=("$(basename "$f" _fuzz.cpp)_replay"); done
  cmake --build "$build_dir" --parallel "$jobs" --target "${targets[@]}"
else
  echo "test-sanitizers: TWIN_SANITIZER_TESTS must be readers or all, not '$scope'" >&2
  exit 2
fi
built=$(date +%s)

supp="$PWD/scripts/sanitizers"
logs="$PWD/$build_dir/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
# Reports go to files (log_path adds the pid), so that none is lost in a test's /dev/null.
export ASAN_OPTIONS="log_path=$logs/asan:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=0:abort_on_error=0"
export UBSAN_OPTIONS="log_path=$logs/ubsan:print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
# Repeats, left out of the sanitizer run (they still run in every Release `scripts/test.sh`): each
# runs, at full scan size, only code that another test runs under the sanitizers, and together they
# took 20 of the 62 CPU minutes of the sanitizer suite (CI at 8d9677a), which put CI at 77 of its
# 90 minutes. The byte comparison with 1 and 2 threads (build and check twice each) is about output
# bytes, not memory: `BuildCommand.SmallDemoCellGivesACompleteTwin` and the check tests run the same
# build and check once. Two demo-robot fits from other rough poses and states run the code of
# `FitCommand.DemoBehindAFenceFromOneStationFindsBaseYawAndWrist` (which adds the occlusion and the
# yaw and wrist resolution) with other numbers, and two FANUC fits run that of
# `FitCommand.KukaKr210FromItsRoughPose` on another real robot (the FANUC on a track stays: no
# other test sweeps and refines a prismatic joint).
repeats='^(PipelineDeterminism\.BuildAndCheckSameBytesWithOneAndTwoThreads|FitCommand\.AnotherStateAndTheOppositeOffset|FitCommand\.DemoRobotFromRoughPoseOffByPointThreeMetresAndThirtyDegrees|FitCommand\.FanucM10iaFromItsRoughPose|FitCommand\.FanucSquareFootStaysWithinTheYawBoxOfItsRoughPose)$'
status=0
run_ctest() { ctest --test-dir "$build_dir" --output-on-failure --parallel "$jobs" --timeout 1800 "$@" || status=$?; }
if [ "$scope" = all ]; then
  run_ctest -E "$repeats"
else
  run_ctest -L '^(core|fuzz)$'
  run_ctest -R '^(Cases/BadInputTable\.|BadInputCompanions\.|BadInputTableSize\.|DegenerateClouds\.|CliBadInput\.|SynthBadInput\.)'
fi
finished=$(date +%s)

if compgen -G "$logs/*" > /dev/null; then
  echo "== sanitizer reports:"
  for f in "$logs"/*; do
    echo "--- $f"
    cat "$f"
  done
  status=1
fi
echo "== sanitizer job ($scope): build $((built - start)) s, tests $((finished - built)) s, status $status"
exit "$status"
