#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz/ with clang-14 (ASan + UBSan) in build-fuzz/ and
# runs each for SECONDS (default 60), one after another, starting from its committed corpus
# (tests/fuzz/corpus/<harness>/). New inputs go to build-fuzz/corpus/<harness>/ (not committed);
# a crash leaves its reproducer in build-fuzz/findings/<harness>/ and the script exits 1.
#   scripts/fuzz.sh [SECONDS] [HARNESS...]
# Needs clang-14 and libclang-rt-14-dev (scripts/install_deps.sh installs them).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(graph_fuzz graph_args_fuzz calibration_fuzz dataset_fuzz
  frame_pattern_fuzz tflite_fuzz)
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHANDFLOW_FUZZ=ON >/dev/null
cmake --build build-fuzz -j"${HANDFLOW_JOBS:-2}" --target "${harnesses[@]}"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for h in "${harnesses[@]}"; do
  work=build-fuzz/corpus/$h findings=build-fuzz/findings/$h
  mkdir -p "$work" "$findings"
  echo "== $h: ${seconds} s"
  # -rss_limit_mb: a graph or model that makes the reader allocate without bound is a finding.
  if ! build-fuzz/tests/fuzz/"$h" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$findings/" -print_final_stats=1 "$work" tests/fuzz/corpus/"$h" \
    2>build-fuzz/"$h".log; then
    status=1
    echo "$h: FOUND a crash; reproducer in $findings/, log build-fuzz/$h.log"
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" build-fuzz/"$h".log || true
done
exit $status
