#!/usr/bin/env bash
# Builds the engine tests with a sanitizer and runs them.
#   scripts/sanitize.sh thread              ThreadSanitizer        (build-tsan/)
#   scripts/sanitize.sh address,undefined   AddressSanitizer+UBSan (build-asan/)
# The 100,000-frame memory test is left out: a sanitizer's shadow memory and quarantine make RSS
# meaningless, and the normal build runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:?usage: scripts/sanitize.sh thread|address,undefined}
dir=build-$([ "$kind" = thread ] && echo tsan || echo asan)
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDFLOW_SANITIZE="$kind" \
  -DHANDFLOW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$dir" -j"${HANDFLOW_JOBS:-2}" --target core_tests plugin_loader_tests example_plugin_tests \
  nodes_generic_tests nodes_io_tests
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for t in core_tests plugin_loader_tests nodes_generic_tests nodes_io_tests; do
  bin=$(find "$dir" -name "$t" -type f -executable | head -1)
  echo "== $kind: $t"
  "$bin" --gtest_filter='-Memory.*' --gtest_brief=1
done
bin=$(find "$dir" -name example_plugin_tests -type f -executable | head -1)
echo "== $kind: example_plugin_tests"
"$bin" --gtest_brief=1
