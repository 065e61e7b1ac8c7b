#!/usr/bin/env bash
# The second command of the README (and what CI runs): installs what is missing, builds, and runs
# every test. Real data is read from $HANDFLOW_DATA (default ../shared/data); with CI=true a
# missing data folder fails the tests instead of skipping them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/fetch_mediapipe_models.sh
scripts/build.sh
cd build
ctest -j"${HANDFLOW_JOBS:-2}" --output-on-failure --timeout 900
