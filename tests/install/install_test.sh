#!/usr/bin/env bash
# The install and the SDK, end to end: `cmake --install` of this build into a fresh prefix; the
# installed handflow runs from there (its library by RPATH, the installed graphs, the installed
# plugins loaded by default); plugins/example builds alone against that prefix with
# find_package(handflow) and its plugin loads into the installed handflow.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/handflow-install-XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
for f in bin/handflow lib/libhandflow_core.so include/handflow/core/node.hpp \
         include/handflow/core/plugin.hpp lib/cmake/handflow/handflowConfig.cmake \
         lib/cmake/handflow/handflowTargets.cmake share/handflow/graphs/lack2014_hand_pose.yaml \
         lib/handflow/plugins/example_plugin.so; do
  [ -e "$prefix/$f" ] || { echo "install_test: $f was not installed"; exit 1; }
done

# The installed binary finds its own library (not the build's): run it with nothing else around.
(cd "$work" && env -u LD_LIBRARY_PATH -u HANDFLOW_PLUGIN_PATH "$prefix/bin/handflow" --version) |
  grep -q "plugin ABI"
ldd "$prefix/bin/handflow" | grep -E "libhandflow_core.so => $prefix/(bin/\.\./)?lib/libhandflow_core" >/dev/null ||
  { echo "install_test: the installed handflow does not use the installed library"; ldd "$prefix/bin/handflow"; exit 1; }
# Installed plugins load by default: example_invert is known without --plugin.
(cd "$work" && env -u HANDFLOW_PLUGIN_PATH "$prefix/bin/handflow" nodes example_invert) | grep -q "example_invert"
# An installed graph validates and runs from the installed share folder.
(cd "$work" && env -u HANDFLOW_PLUGIN_PATH "$prefix/bin/handflow" run \
  "$prefix/share/handflow/graphs/synthetic_preview.yaml" --frames 3 --out "$work/run") >/dev/null 2>&1
[ -s "$work/run/truth.jsonl" ] || { echo "install_test: the installed graph wrote no truth.jsonl"; exit 1; }

# The SDK: the example plugin alone, against the prefix.
cmake -S "$src/plugins/example" -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$work/example-configure.log" ||
  { cat "$work/example-configure.log"; exit 1; }
cmake --build "$work/example" -j2 >"$work/example-build.log" || { cat "$work/example-build.log"; exit 1; }
[ -f "$work/example/example_plugin.so" ] || { echo "install_test: no example_plugin.so built"; exit 1; }
out=$(cd "$work" && HANDFLOW_PLUGIN_PATH=/nonexistent "$prefix/bin/handflow" nodes example_invert \
  --plugin "$work/example/example_plugin.so")
echo "$out" | grep -q "example_invert" || { echo "install_test: the out-of-tree plugin does not load: $out"; exit 1; }
# ... and it runs in a graph.
cat >"$work/g.yaml" <<YAML
graph: sdk_plugin
plugins: ["$work/example/example_plugin.so"]
nodes:
  - id: src
    type: test_source
    params: { frames: 4, width: 32, height: 24 }
  - id: inv
    type: example_invert
    inputs: { image: src.image }
  - id: log
    type: jsonl_writer
    inputs: { in: inv.image }
YAML
(cd "$work" && HANDFLOW_PLUGIN_PATH=/nonexistent "$prefix/bin/handflow" run g.yaml --out "$work/o") >/dev/null 2>&1
[ "$(wc -l <"$work/o/output.jsonl")" -eq 4 ] || { echo "install_test: the plugin graph did not write 4 lines"; exit 1; }
echo "install_test: installed into $prefix, ran it, built and loaded the example plugin out of tree"
