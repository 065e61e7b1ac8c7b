#!/usr/bin/env bash
# Builds the engine tests with a sanitizer and runs them.
#   scripts/sanitize.sh thread              ThreadSanitizer        (build-tsan/)
#   scripts/sanitize.sh address,undefined   AddressSanitizer+UBSan (build-asan/)
# The 100,000-frame memory test is left out: a sanitizer's shadow memory and quarantine make RSS
# meaningless, and the normal build runs it.
# ThreadSanitizer needs oneTBB itself instrumented (otherwise every task hand-off inside the
# library looks like a race): the first run fetches Debian's oneTBB 2021.8 source package and
# builds it with TBB_SANITIZE=thread into build-tsan/tbb-tsan (about 3 minutes).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:?usage: scripts/sanitize.sh thread|address,undefined}
dir=build-$([ "$kind" = thread ] && echo tsan || echo asan)
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDFLOW_SANITIZE="$kind" \
  -DHANDFLOW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$dir" -j"${HANDFLOW_JOBS:-2}" --target core_tests plugin_loader_tests example_plugin_tests \
  nodes_generic_tests nodes_io_tests
if [ "$kind" = thread ]; then
  tbb="$PWD/$dir/tbb-tsan"
  if [ ! -f "$tbb/lib/libtbb.so.12" ]; then
    src="$PWD/$dir/tbb-src"
    mkdir -p "$src/sources" "$src/lists/partial"
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
      >"$src/sources/debian-src.sources"
    apt_src=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$src/sources" -o Dir::State::Lists="$src/lists")
    apt-get "${apt_src[@]}" update -qq
    (cd "$src" && apt-get "${apt_src[@]}" source --download-only onetbb=2021.8.0-2+deb12u1 >/dev/null)
    tar -C "$src" -xf "$src"/onetbb_2021.8.0.orig.tar.xz
    cmake -S "$src/oneTBB-2021.8.0" -B "$src/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_TEST=OFF \
      -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_SANITIZE=thread -DTBB_STRICT=OFF \
      -DCMAKE_CXX_FLAGS="-Wno-tsan" -DCMAKE_INSTALL_PREFIX="$tbb" >/dev/null
    cmake --build "$src/build" -j"${HANDFLOW_JOBS:-2}" >/dev/null
    cmake --install "$src/build" >/dev/null
  fi
  export LD_LIBRARY_PATH="$tbb/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/scripts/ubsan.supp"
for t in core_tests plugin_loader_tests nodes_generic_tests nodes_io_tests; do
  bin=$(find "$dir" -name "$t" -type f -executable | head -1)
  echo "== $kind: $t"
  "$bin" --gtest_filter='-Memory.*' --gtest_brief=1
done
bin=$(find "$dir" -name example_plugin_tests -type f -executable | head -1)
echo "== $kind: example_plugin_tests"
"$bin" --gtest_brief=1
