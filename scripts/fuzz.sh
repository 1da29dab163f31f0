#!/usr/bin/env bash
# Runs the libFuzzer harnesses of the loaders (tests/fuzz) for a fixed time each.
#   bash scripts/fuzz.sh [SECONDS_PER_HARNESS] [HARNESS ...]     (default: 20 s, all)
#   FUZZ_RUNS=N bash scripts/fuzz.sh                  (N inputs per harness from seed 1)
# With FUZZ_RUNS (what CI runs) the run is reproducible: a fixed random seed and a fixed
# number of inputs, from the committed corpus, so that the same commit passes or fails the
# same way on every machine of a kind; a time budget explores further and differs per run.
# Needs the fuzz build (scripts/sanitize.sh builds it into build-san/). Each harness starts
# from the seed corpus and the kept regressions (tests/fuzz/{corpus,regressions}/NAME, never
# written) plus a scratch corpus in build-san/fuzz-work/NAME that grows between runs. Limits:
# 10 s per input (a hang), 1 GiB per allocation and 2 GiB resident (unbounded memory).
# A finding is written to build-san/fuzz-findings/NAME/ and the script fails; copy it into
# tests/fuzz/regressions/NAME/ once fixed, so that the replay tests keep it.
set -uo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-20}
shift || true
HARNESSES=("$@")
[ ${#HARNESSES[@]} -gt 0 ] || HARNESSES=(pcd ply mesh depth camera_info hand config)
BIN=build-san/bin
if [ -n "${FUZZ_RUNS:-}" ]; then BUDGET=(-runs="$FUZZ_RUNS" -seed=1); else BUDGET=(-max_total_time="$SECONDS_EACH"); fi
status=0
for name in "${HARNESSES[@]}"; do
  if [ ! -x "$BIN/fuzz_$name" ]; then
    echo "fuzz: $BIN/fuzz_$name not built (run scripts/sanitize.sh first)" >&2
    exit 2
  fi
  work=build-san/fuzz-work/$name
  findings=build-san/fuzz-findings/$name
  mkdir -p "$work" "$findings"
  dirs=("$work" "tests/fuzz/corpus/$name")
  [ -d "tests/fuzz/regressions/$name" ] && dirs+=("tests/fuzz/regressions/$name")
  echo "fuzz: $name for ${BUDGET[*]}"
  if ! ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$BIN/fuzz_$name" "${BUDGET[@]}" -timeout=10 -malloc_limit_mb=1024 -rss_limit_mb=2048 \
    -max_len=32768 -print_final_stats=1 -artifact_prefix="$findings/" "${dirs[@]}" \
    > "build-san/fuzz-$name.log" 2>&1; then
    echo "fuzz: $name FOUND A PROBLEM (build-san/fuzz-$name.log, inputs in $findings/):" >&2
    grep -E "ERROR|SUMMARY|==[0-9]+==|Test unit written" "build-san/fuzz-$name.log" | head -8 >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov: " "build-san/fuzz-$name.log" | tail -2 | sed "s/^/fuzz: $name: /"
  fi
done
exit $status
