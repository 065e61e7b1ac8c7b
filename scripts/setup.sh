#!/usr/bin/env bash
# The first command of the README: installs what is missing, builds, and runs the main job, the
# Lack 2014 hand-pose graph on the built-in synthetic input, writing its outputs to
# out/lack2014_hand_pose/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/fetch_mediapipe_models.sh
scripts/build.sh
graph=graphs/lack2014_hand_pose.yaml
[ -f "$graph" ] || graph=graphs/synthetic_preview.yaml
echo "setup: running $graph"
build/handflow run "$graph"
echo "setup: done; outputs are in out/$(sed -n 's/^graph: *//p' "$graph" | head -1)/"
