#!/usr/bin/env bash
# The sanitizer checks, run by the README's test command after the plain suite
# (scripts/test.sh), bounded in time:
#  1. build-san/: clang, AddressSanitizer + UndefinedBehaviorSanitizer (every UB report is
#     an error), with libFuzzer's coverage instrumentation; the whole test suite runs there
#     (the bad-input corpus and the fuzz replays of the seeds and kept crashes included),
#     then each libFuzzer harness for FUZZ_RUNS inputs (default 10000) from a fixed seed:
#     reproducible, so that a commit passes or fails alike on every run (exploring further is
#     scripts/fuzz.sh SECONDS, by hand).
#  2. build-tsan/: gcc, ThreadSanitizer, only the planner's tests (the only threaded code:
#     the evaluation pool), filtered to the tests that plan with several threads.
# Debian's PCL needs -DEIGEN_MALLOC_ALREADY_ALIGNED=1 under ASan: else Eigen's aligned
# allocator and PCL's free() disagree and ASan reports a false alarm in ~PointCloud.
#   bash scripts/sanitize.sh            (both)
#   bash scripts/sanitize.sh asan|tsan  (one)
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc 2>/dev/null || echo 2)
WHICH=${1:-all}
FUZZ_RUNS=${FUZZ_RUNS:-10000}
t0=$(date +%s)
# clang and its sanitizer and libFuzzer runtimes (Debian 12: clang 14).
bash scripts/apt-install.sh clang libclang-rt-14-dev
stamp() { echo "sanitize: $1 ($(($(date +%s) - t0)) s)"; }

if [ "$WHICH" = all ] || [ "$WHICH" = asan ]; then
  SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  cmake -S . -B build-san -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_CXX_FLAGS="$SAN -DEIGEN_MALLOC_ALREADY_ALIGNED=1" -DCMAKE_EXE_LINKER_FLAGS="$SAN" \
    -DGRASPGA_FUZZ=ON -DGRASPGA_BUILD_BENCH=OFF -DGRASPGA_PYTHON=OFF > /dev/null
  cmake --build build-san -j"$JOBS"
  stamp "ASan+UBSan build done"
  # The real PCL clouds that scripts/test.sh fetched into build/ serve this tree's tests too.
  [ -d build/external ] && ln -sfn ../build/external build-san/external
  # detect_leaks=0: PCL, VTK and OpenCV keep static allocations to exit; leaks are not
  # what this run looks for. The suppressions file says why each entry is there.
  export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$PWD/scripts/ubsan.supp
  # Left out here, not in the plain run: the whole-pipeline plans and benchmarks that take
  # 100 to over 300 s each under ASan (29 min for the suite with them, measured); the same
  # code runs under ASan in the smaller plan tests, the bad-input corpus and the CLI tests.
  HEAVY='Plan\.RealKinectFrame|Plan\.DefaultsRankExecuted|Plan\.DepthImageAndItsPcd|Plan\.TheBundledSample'
  HEAVY+='|Optimizers\.GaBeatsTheRandom|Plan\.OverlayLandsTheHand|Evaluate\.RunsOnASmallSceneSet'
  HEAVY+='|Plan\.PaperPresetAndOtherObjectives|Plan\.WarningsArePrintedAndWritten|Plan\.RealMugRecording'
  HEAVY+='|Outputs\.AFullDisk|Plan\.SaysWhenNoGraspHoldsOrTheBestIsWeak|Benchmark\.TheDefaultPlannerHoldsFarMore'
  HEAVY+='|Benchmark\.OnTheTruthTheGlassHolds'
  # The browser tests (label browser) check the page, not memory: the page writer runs under
  # ASan in every plan and segment test.
  ctest --test-dir build-san --output-on-failure -j"$JOBS" --timeout 900 -E "$HEAVY" -LE browser
  stamp "ASan+UBSan test suite passed"
  FUZZ_RUNS=$FUZZ_RUNS bash scripts/fuzz.sh
  stamp "fuzzing ${FUZZ_RUNS} inputs per harness (seed 1) found nothing"
fi

if [ "$WHICH" = all ] || [ "$WHICH" = tsan ]; then
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
    -DGRASPGA_BUILD_BENCH=OFF -DGRASPGA_PYTHON=OFF > /dev/null
  # Set for the build too: gtest's test discovery runs the binary after linking it.
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp"
  cmake --build build-tsan -j"$JOBS" --target test_planner
  stamp "TSan build done"
  # The tests that run the evaluation pool with several threads (plans with threads = 2,
  # optimisers compared across thread counts); the real-recording plans add only PCL.
  build-tsan/bin/test_planner \
    --gtest_filter='*ThreadCount*:Refinement.*Threads:Plan.Defaults*:Plan.ThePaperPreset*:Plan.SaysWhen*:Plan.OneFriction*'
  stamp "TSan planner tests passed"
fi
