#!/usr/bin/env bash
# Configures and builds handflow (Release, with tests and benchmarks) in build/.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${HANDFLOW_JOBS:-2}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$jobs"
